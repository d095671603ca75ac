"""The double inverted pendulum on a cart, the paper's outlook ("the double-pendulum scenario")."""
from ..task import Task

TASK = Task(
    name="double_pole", section="double_pole_sim", sections="dual_learner.tasks.double_pole.sections",
    sim="dual_learner.tasks.double_pole.sim:DoublePoleSim", node="dual_learner.tasks.double_pole.node:DoublePoleSimNode",
    batch="dual_learner.tasks.double_pole.batch", inputs="dual_learner.tasks.double_pole.sim:input_scales",
    experiments="dual_learner.tasks.double_pole.experiments", plots="dual_learner.tasks.double_pole.plots",
    weights=("rho_x", "rho_xd", "rho_th1", "rho_thd1", "rho_th2", "rho_thd2",
             "w_x", "w_xd", "w_th1", "w_thd1", "w_th2", "w_thd2"),
    chunk=25, runs=5, executable="double_pole_sim", commands="dual_learner.tasks.double_pole.commands")
