"""The point mass's simulator role, one step at a time."""
import math

import numpy as np

from dual_learner.tasks.common import Observation, SimRole


def step(x, v, F, p):
    """One step: (x, v, reward, failed). Reward -1 at a wall, else 0."""
    v = v + p["dt"] * (F / p["mass"] - p["damping"] * v)
    x = x + p["dt"] * v
    failed = abs(x) > p["x_limit"]
    return x, v, -1.0 if failed else 0.0, failed


class PointSim(SimRole):
    def __init__(self, cfg):
        self.p = dict(cfg["point_sim"])
        self.max_steps, self.max_trials = self.p["max_trial_steps"], self.p["max_trials"]
        self.begin_run()

    def _start_trial(self):
        self.begin_trial()
        self.state = (0.0, self.p["init_v"])

    def observation(self):
        x, v = self.state
        raw = np.array([x, v])
        scaled = np.clip(raw / np.array([self.p["x_limit"], self.p["v_range"]]), -1.0, 1.0)
        x0 = 1.0 if x > self.p["reflex_x"] else (-1.0 if x < -self.p["reflex_x"] else 0.0)
        return Observation(raw, scaled, np.array([x0]), self.reward, self.first, self.terminal, self.last,
                           self.checking, self.obs_trial, self.total)

    def force(self, o_com):
        return -self.p["force_gain"] * o_com  # a positive command pushes towards -x, away from the wall at +x

    def step(self, o_com):
        if self.done or self.last:
            raise RuntimeError("the trial has ended; call next_trial()")
        self.first = False
        F = self.force(o_com)
        if not math.isfinite(F):
            self.terminal = self.last = True
            self.reward = -1.0
            return self.end_trial(False, "invalid command")
        x, v, self.reward, failed = step(*self.state, F, self.p)
        self.state = (x, v)
        self.total += 1
        self.steps += 1
        self.terminal = failed
        if failed or self.steps >= self.max_steps:
            self.last = True
            return self.end_trial(not failed, "wall" if failed else "held")
        return None


def input_scales(cfg, raw):
    p = cfg["point_sim"]
    return np.ones(2) if raw else np.array([p["x_limit"], p["v_range"]])
