"""A third task that lives outside the package, to show that a new plant is one folder and one
registry line: a point mass on a line between two walls, pushed by the command, with a reflex that
pushes it back near a wall. Registered through the environment (DUAL_LEARNER_TASKS=point=test.point_task),
it runs on the batch engine, through the in-process roles, and as a graph of separate processes."""
from dual_learner.tasks.task import Task

TASK = Task(
    name="point", section="point_sim", sections="test.point_task.sections", sim="test.point_task.sim:PointSim",
    node="test.point_task.node:PointSimNode", batch="test.point_task.batch",
    inputs="test.point_task.sim:input_scales", experiments="test.point_task.batch",
    weights=("rho_x", "rho_v", "w_x", "w_v"), chunk=2, runs=3, commands="test.point_task.commands")
