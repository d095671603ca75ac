"""The mobile robot as a Gymnasium environment (dual_learner/MobileRobot-v0, registered by
dual_learner.gym): the world's functions as the robot's kernel composes them (world.py)."""
import math

import gymnasium
import numpy as np
from gymnasium import spaces

from ... import slots as S
from ...packing import pack_world
from ..common import RunDraws
from .kernel import sense, start_heading
from .world import END_NONE, advance, drive, reward_step, terminal_end, touches_wall, trial_end

ENV_ID = "dual_learner/MobileRobot-v0"


class MobileRobotEnv(RunDraws, gymnasium.Env):
    """The mobile robot of Sec. 5.2 in its arena. Observation: (phi_G, phi_B [rad], D_G, D_B): the
    bearings of the green goal and the blue object and their proximities; reward +1 inside the
    green circle and -1 inside the blue one (robot_sim.reward_mode); terminated at the goal, the
    blue object or a wall, truncated at the trial's time limit. info: the two reflexes."""
    metadata = {"render_modes": []}

    def __init__(self, cfg):
        self.W, _ = pack_world(cfg)
        self.dt = cfg["robot_sim"]["dt"]
        self.seed_ = cfg["robot_sim"]["seed"]
        W = self.W
        self.observation_space = spaces.Box(np.array([-math.pi, -math.pi, 0.0, 0.0]),
                                            np.array([math.pi, math.pi, 1.0, 1.0]), dtype=np.float64)
        self.action_space = spaces.Box(-W[S.W_UCLIP], W[S.W_UCLIP], shape=(1,), dtype=np.float64)
        self.run, self.trial, self.pose, self.steps, self.prev = 0, -1, None, 0, (0.0, 0.0)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        run, trial = self._next_trial(seed)
        start = (options or {}).get("start")
        W = self.W
        a = start_heading(W, self.seed_, run, trial) if start is None else math.radians(float(start))
        self.pose = (W[S.W_SX], W[S.W_SY], a)
        self.steps = 0
        obs, info = self._sense()
        self.prev = (obs[2], obs[3])
        return obs, info

    def step(self, action):
        if self.pose is None:
            raise RuntimeError("call reset() before step()")
        W = self.W
        u = float(np.asarray(action, dtype=np.float64).reshape(-1)[0])
        if not math.isfinite(u):
            raise ValueError(f"{ENV_ID}: the action {u} is not finite")
        v, om = drive(u, W[S.W_SPEED], W[S.W_BASE], W[S.W_UCLIP])
        self.pose = advance(*self.pose, v, om, self.dt)
        self.steps += 1
        obs, info = self._sense()
        dg, db = obs[2], obs[3]
        x, y, _ = self.pose
        end = trial_end(dg, db, touches_wall(x, y, W[S.W_HALF], W[S.W_RADIUS]), self.steps, int(W[S.W_MAX_STEPS]),
                        W[S.W_RESET_D])
        R = reward_step(dg, db, self.prev[0], self.prev[1], W[S.W_REWARD_D], int(W[S.W_REWARD_MODE]))
        self.prev = (dg, db)
        info["end"] = end
        terminated = bool(terminal_end(end))
        return obs, float(R), terminated, not terminated and end != END_NONE, info

    def _sense(self):
        raw, sc, x0 = np.empty(2), np.empty(2), np.empty(2)
        dg, db = sense(*self.pose, self.W, raw, sc, x0)
        return np.array([raw[0], raw[1], dg, db]), {"reflex": x0, "scaled": sc, "steps": self.steps}
