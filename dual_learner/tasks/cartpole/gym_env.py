"""The cart-pole as a Gymnasium environment (dual_learner/CartPole-v0, registered by
dual_learner.gym): the plant step of the kernels and the simulator role (dynamics.step)."""
import math

import gymnasium
import numpy as np
from gymnasium import spaces

from ... import slots as S
from ..common import RunDraws
from .dynamics import pack_plant, plant_params, reflex, step
from .kernel import initial_velocities, observe

ENV_ID = "dual_learner/CartPole-v0"


class CartPoleEnv(RunDraws, gymnasium.Env):
    """The cart-pole of Sec. 5.1. Observation: (x [m], x_dot [m/s], theta [rad], theta_dot
    [rad/s]); reward -1 at the failing step, else 0; terminated at failure (|x| > x_limit or
    |theta| > theta_limit) or a state no longer finite, truncated after max_trial_steps (a
    success). info: the reflex x0 and the scaled state the learners read."""
    metadata = {"render_modes": []}

    def __init__(self, cfg, max_command=10.0):
        self.C = pack_plant(cfg)
        self.plant = plant_params(self.C)
        self.seed_ = cfg["cartpole_sim"]["seed"]
        self.max_steps = int(self.C[S.C_MAX_STEPS])
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(4,), dtype=np.float64)
        self.action_space = spaces.Box(-max_command, max_command, shape=(1,), dtype=np.float64)
        self.run, self.trial, self.state, self.steps = 0, -1, None, 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        run, trial = self._next_trial(seed)
        start = (options or {}).get("start")
        if start is not None and len(start) == 4:
            x, xd, th_deg, thd = (float(v) for v in start)
            self.state = (x, xd, math.radians(th_deg), thd)
        else:
            xd, thd = initial_velocities(self.C, self.seed_, run, trial)
            x, th = ((self.C[S.C_INIT_X], self.C[S.C_INIT_TH]) if start is None else
                     (float(start[0]), math.radians(float(start[1]))))
            self.state = (x, xd, th, thd)
        self.steps = 0
        return self._obs(), self._info()

    def step(self, action):
        if self.state is None:
            raise RuntimeError("call reset() before step()")
        u = float(np.asarray(action, dtype=np.float64).reshape(-1)[0])
        if not math.isfinite(u):
            raise ValueError(f"{ENV_ID}: the action {u} is not finite")
        u = min(max(u, self.action_space.low[0]), self.action_space.high[0])
        x, xd, th, thd, R, fail, fin = step(*self.state, self.C[S.C_GAIN] * u, self.plant, True)
        self.state = (x, xd, th, thd)
        self.steps += 1
        terminated = bool(fail) or not fin
        truncated = not terminated and self.steps >= self.max_steps
        return self._obs(), float(R), terminated, truncated, self._info()

    def _obs(self):
        return np.array(self.state, dtype=np.float64)

    def _info(self):
        raw, sc = np.empty(4), np.empty(4)
        x, xd, th, thd = self.state
        observe(x, xd, th, thd, self.C, raw, sc)
        return {"reflex": np.array([reflex(x, th, self.C[S.C_REF_X], self.C[S.C_REF_TH])]), "scaled": sc,
                "steps": self.steps}
