"""The mobile robot of Sec. 5.2 (Figs. 13-20)."""
from ..task import Task

TASK = Task(
    name="robot", section="robot_sim", sections="dual_learner.tasks.robot.sections",
    sim="dual_learner.tasks.robot.sim:RobotSim", node="dual_learner.tasks.robot.node:make",
    batch="dual_learner.tasks.robot.batch", inputs="dual_learner.tasks.robot.sim:input_scales",
    experiments="dual_learner.tasks.robot.experiments", plots="dual_learner.tasks.robot.plots",
    weights=("rho_G", "rho_B", "w_G", "w_B"), chunk=5, runs=50, executable="robot_sim",
    nodes={"base_bridge": "dual_learner.tasks.robot.bridge_node:BaseBridgeNode"},
    env="dual_learner.tasks.robot.gym_env:MobileRobotEnv", env_id="dual_learner/MobileRobot-v0",
    commands="dual_learner.tasks.robot.commands")
