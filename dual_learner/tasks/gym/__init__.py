"""Any Gymnasium environment as the learners' plant (the section gym_sim says which, and how its
observation, reflex, action and success map onto the learners). Its runs go through the in-process
roles (no compiled kernel): `dual-learner gym_runs`, and `task_sim gym` as a node graph."""
from ..task import Task

TASK = Task(
    name="gym", section="gym_sim", sections="dual_learner.tasks.gym.sections", sim="dual_learner.tasks.gym.sim:GymSim",
    node="dual_learner.tasks.gym.node:GymSimNode", batch="dual_learner.tasks.gym.runs",
    inputs="dual_learner.tasks.gym.sim:input_scales", experiments="dual_learner.tasks.gym.runs",
    weights=(), chunk=2, runs=5, commands="dual_learner.tasks.gym.commands")
