"""The cart-pole of Sec. 5.1 (Figs. 6-12)."""
from ..task import Task

TASK = Task(
    name="cartpole", section="cartpole_sim", sections="dual_learner.tasks.cartpole.sections",
    sim="dual_learner.tasks.cartpole.sim:CartPoleSim", node="dual_learner.tasks.cartpole.node:CartPoleSimNode",
    batch="dual_learner.tasks.cartpole.batch", inputs="dual_learner.tasks.cartpole.sim:input_scales",
    experiments="dual_learner.tasks.cartpole.experiments", plots="dual_learner.tasks.cartpole.plots",
    weights=("rho_x", "rho_xd", "rho_th", "rho_thd", "w_x", "w_xd", "w_th", "w_thd"),
    chunk=200, runs=5, executable="cartpole_sim", add_bases=True, commands="dual_learner.tasks.cartpole.commands",
    env="dual_learner.tasks.cartpole.gym_env:CartPoleEnv", env_id="dual_learner/CartPole-v0")
