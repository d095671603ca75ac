"""Any Gymnasium environment as the learners' plant: the simulator role that steps it, one step at
a time (the gym task's node wraps it, the in-process roles and the batch call it). The section
gym_sim says which components are the inputs, how the reflex is read, how the command becomes an
action and what a successful trial is."""
import importlib
import math

import numpy as np

from ...param_spec import ConfigError
from ..common import Observation, SimRole


def make_env(cfg):
    """gymnasium.make of the file's environment, its spaces checked against the mapping; every
    failure a ConfigError of one line."""
    import yaml
    g, where = cfg["gym_sim"], f"{cfg.source}: gym_sim"
    try:
        import gymnasium
    except ImportError:
        raise ConfigError(f"{where}: the gym task needs gymnasium (pip install 'dual_learner[gym]')") from None
    try:
        kwargs = yaml.safe_load(g["env_kwargs"]) if g["env_kwargs"].strip() else {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"{where}.env_kwargs: not YAML ({' '.join(str(exc).split())})") from None
    if not isinstance(kwargs, dict):
        raise ConfigError(f"{where}.env_kwargs: a mapping of keyword arguments, not {kwargs!r}")
    try:
        env = gymnasium.make(g["env_id"], disable_env_checker=True, **kwargs)
    except (gymnasium.error.DependencyNotInstalled, ImportError) as exc:
        raise ConfigError(f"{where}.env_id {g['env_id']}: a package is missing ({' '.join(str(exc).split())}; "
                          "MuJoCo's environments: pip install 'dual_learner[gym]')") from None
    except gymnasium.error.Error as exc:
        raise ConfigError(f"{where}.env_id {g['env_id']!r}: {' '.join(str(exc).split())}") from None
    except TypeError as exc:
        raise ConfigError(f"{where}.env_kwargs: {' '.join(str(exc).split())}") from None
    _check_spaces(env, g, where)
    return env


def _check_spaces(env, g, where):
    from gymnasium import spaces
    obs, act = env.observation_space, env.action_space
    if not (isinstance(obs, spaces.Box) and len(obs.shape) == 1):
        raise ConfigError(f"{where}.env_id {g['env_id']}: its observation space {obs} is not a flat Box")
    used = list(g["inputs"]) + ([] if g["reflex_function"] else list(g["reflex_components"]))
    bad = [i for i in used if not 0 <= i < obs.shape[0]]
    if bad:
        raise ConfigError(f"{where}.inputs / reflex_components: component {bad[0]} is not in {g['env_id']}'s "
                          f"observation of {obs.shape[0]}")
    if isinstance(act, spaces.Discrete):
        if act.n != 2:
            raise ConfigError(f"{where}: {g['env_id']}'s action space {act}: a command maps onto Discrete(2) only")
    elif not (isinstance(act, spaces.Box) and act.shape == (1,)):
        raise ConfigError(f"{where}: {g['env_id']}'s action space {act}: a command maps onto a Box of one "
                          "dimension or Discrete(2)")
    own = getattr(env.unwrapped, "dt", None) or getattr(env.unwrapped, "tau", None)
    if own is not None and abs(own - g["dt"]) > 1e-9 * max(1.0, own):
        raise ConfigError(f"{where}.dt is {g['dt']:g}; {g['env_id']} steps {own:g} s")
    if g["success"] == "truncated" and env.spec.max_episode_steps is None and not g["max_trial_steps"]:
        raise ConfigError(f"{where}.success truncated: {g['env_id']} has no time limit; set max_trial_steps")


def _function(ref, where):
    module, _, name = ref.partition(":")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError, ValueError) as exc:
        raise ConfigError(f"{where}.reflex_function {ref!r}: {exc}") from None


def trial_seed(seed, run, trial):
    """The seed of one trial's reset: the file's seed, the run and the trial, as one draw."""
    return int(np.random.SeedSequence([seed, run, trial]).generate_state(1)[0])


class GymSim(SimRole):
    """Trials of the environment until a successful one or the trial limit."""

    def __init__(self, cfg):
        g = cfg["gym_sim"]
        self.env = make_env(cfg)
        self.seed, self.run = g["seed"], g["run"]
        self.idx = np.asarray(g["inputs"], dtype=np.int64)
        self.range = np.asarray(g["input_range"], dtype=float)
        self.reflex_fn = _function(g["reflex_function"], f"{cfg.source}: gym_sim") if g["reflex_function"] else None
        self.rc = np.asarray(g["reflex_components"], dtype=np.int64)
        self.rt = np.asarray(g["reflex_threshold"], dtype=float)
        self.rg = np.asarray(g["reflex_gain"], dtype=float)
        self.scale = g["action_scale"]
        self.discrete = not hasattr(self.env.action_space, "low")
        if not self.discrete:
            self.low, self.high = float(self.env.action_space.low[0]), float(self.env.action_space.high[0])
        self.env_reward = g["reward"] == "env"
        self.by_truncation = g["success"] == "truncated"
        self.max_steps = g["max_trial_steps"] or self.env.spec.max_episode_steps
        self.max_trials = g["max_trials"]
        self.begin_run()

    def _start_trial(self):
        self.begin_trial()
        o, _info = self.env.reset(seed=trial_seed(self.seed, self.run, self.trial))
        self.o = np.asarray(o, dtype=float)

    def reflex(self, o):
        if self.reflex_fn is not None:
            return float(self.reflex_fn(o))
        c = o[self.rc]
        return float(np.clip(np.sum(self.rg * np.sign(c) * (np.abs(c) > self.rt)), -1.0, 1.0))

    def observation(self):
        raw = self.o[self.idx]
        scaled = np.clip(raw / self.range, -1.0, 1.0)
        return Observation(raw, scaled, np.array([self.reflex(self.o)]), self.reward, self.first, self.terminal,
                           self.last, self.checking, self.obs_trial, self.total)

    def action(self, o_com):
        """The environment's action for a command."""
        u = self.scale * o_com
        if self.discrete:
            return int(u > 0.0)
        return np.array([min(max(u, self.low), self.high)], dtype=self.env.action_space.dtype)

    def force(self, o_com):
        """The applied input, as a number (the trace, the state topic)."""
        a = self.action(o_com)
        return float(a if self.discrete else a[0])

    def step(self, o_com):
        """Apply the command; returns the trial summary when the trial ended, else None. A
        non-finite command ends the trial as failed without stepping the environment."""
        if self.done or self.last:
            raise RuntimeError("the trial has ended; call next_trial()")
        self.first = False
        if not math.isfinite(o_com):
            self.terminal = self.last = True
            self.reward = -1.0
            return self.end_trial(False, "invalid command")
        o, r, terminated, truncated, _info = self.env.step(self.action(o_com))
        self.o = np.asarray(o, dtype=float)
        self.total += 1
        self.steps += 1
        self.terminal = bool(terminated)
        self.reward = float(r) if self.env_reward else (-1.0 if terminated else 0.0)
        limit = self.steps >= self.max_steps
        if terminated or truncated or limit:
            self.last = True
            ok = not terminated and (truncated if self.by_truncation else limit)
            return self.end_trial(ok, "terminated" if terminated else "time limit" if ok
                             else "truncated" if truncated else "step limit")
        return None


def input_scales(cfg, raw):
    return np.ones(len(cfg["gym_sim"]["inputs"])) if raw else np.asarray(cfg["gym_sim"]["input_range"], float)
