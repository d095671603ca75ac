"""The paper's plants as Gymnasium environments, so that any Gymnasium agent (Stable-Baselines3,
CleanRL, a user's own) learns on the plant the learners here learn on:

    import gymnasium, dual_learner.gym
    env = gymnasium.make("dual_learner/CartPole-v0")              # Sec. 5.1, preset paper
    env = gymnasium.make("dual_learner/MobileRobot-v0")           # Sec. 5.2, preset robot_eq5_draw
    obs, info = env.reset(seed=3, options={"start": (1.0, -1.0)})  # Fig. 7's (x [m], theta [deg])

Each steps its task's own plant (tasks/cartpole/dynamics.step; the robot's tasks/robot/world.py
functions as its kernel composes them), with the paper's failure rule and reward; a trial of the
success length ends as truncated. `config` (a preset, a file, or a list of them) and `overrides`
({"section.name": value}) choose the plant's parameters as for any experiment. Each task names
its environment in its Task record (`env`, `env_id`); this module registers every task's.

The action is the command O_COM, one number, which the plant takes as the learners' sum would be
taken: the cart-pole's force F = force_gain * O_COM [N], the robot's steering u (clipped by its
drive to +-u_clip). The cart-pole's command is bounded by `max_command` (default 10: 100 N, beyond
the forces the paper's learners apply) because agents such as SAC need a bounded action.

Starts: reset(seed=r) makes run r of the file's seed, trial by trial, as the batch engine draws
it (the cart-pole's initial velocities, the robot's start heading: the paper's draw);
options={"start": ...} takes a chosen start instead: for the cart-pole (x [m], theta [deg]) with
the paper's velocity draw, or (x, x_dot, theta [deg], theta_dot) exactly; for the robot its
heading [deg] at the file's start point. A non-finite action is refused (ValueError)."""
import functools

import gymnasium

from . import config as config_mod
from . import tasks


def make(task, config=None, overrides=None, **kwargs):
    """A task's environment on the experiment `config` (default: the task's first subcommand's
    preset) with `overrides`; kwargs go to the environment's class."""
    from .presets import presets_paths
    t = tasks.get(task)
    if config is None:
        config = t.load("commands").COMMANDS[0].preset
    cfg = config_mod.load(presets_paths([config] if isinstance(config, str) else list(config)))
    if overrides:
        cfg = cfg.with_overrides(dict(overrides))
    if cfg["mixer"]["task"] != task:
        raise config_mod.ConfigError(f"{cfg.source}: /**.task is {cfg['mixer']['task']!r}, not {task!r}")
    return t.load("env")(cfg, **kwargs)


def register():
    """Every task's environment in Gymnasium's registry (done when this module is imported)."""
    out = {}
    for t in tasks.every():
        if t.env and t.env_id not in gymnasium.registry:
            gymnasium.register(id=t.env_id, entry_point=functools.partial(make, t.name))
        if t.env:
            out[t.name] = t.env_id
    return out


IDS = register()  # {task: its environment's id}
