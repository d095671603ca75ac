"""The mobile robot's simulator role (Sec. 5.2), one step at a time, without ROS: the node wraps it."""
import math

import numpy as np

from ... import params as L
from ...params import pack
from ...roles import Observation
from ..common import RUNNING, SimRole


class RobotSim(SimRole):
    """The mobile robot of Sec. 5.2 in pymunk: a kinematic disc driven by the differential drive,
    the arena's walls as static segments (contact by pymunk's shape query), the IR sensors as
    pymunk ray queries. The pose is integrated by pymunk; the sensors and rules are the core's, so
    a run equals the batch engine's (test/test_robot.py)."""

    WALLS = 1  # collision category of the walls

    def __init__(self, cfg):
        import pymunk

        from ...params import pack_world
        from . import world as R
        self.R = R
        self.cfg = cfg
        c = cfg["robot_sim"]
        self.pk = pack(cfg, cartpole=False)
        self.P = self.pk.P
        self.W, self.checks = pack_world(cfg)
        self.seed, self.run = c["seed"], c["run"]
        self.dt = c["dt"]
        self.ir_range = c["ir_range"]
        self.max_steps = int(self.W[L.W_MAX_STEPS])
        self.max_trials = c["max_trials"]
        self.stop = c["stop_on_success"]
        self.space = pymunk.Space()
        half = 0.5 * c["arena_size"]
        corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
        self.walls = [pymunk.Segment(self.space.static_body, corners[i], corners[(i + 1) % 4], 0.0) for i in range(4)]
        for seg in self.walls:
            seg.filter = pymunk.ShapeFilter(categories=self.WALLS)
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.shape = pymunk.Circle(self.body, c["robot_radius"])
        self.shape.filter = pymunk.ShapeFilter(categories=2, mask=self.WALLS)
        self.space.add(self.body, self.shape, *self.walls)
        self.ray_filter = pymunk.ShapeFilter(mask=self.WALLS)
        self.total = 0
        self.trial = 0       # learning and check trials
        self.learning = 0    # learning trials
        self.queue = []      # check headings still to run
        self.checking = False
        self.first_pass = 0
        self.streak = 0  # learning trials in a row that reached the goal (success_test learning_trials)
        self.done = False
        self.status = None
        self.trial_log = []
        self.u = 0.0
        self._start_trial()

    def _start_trial(self):
        from .kernel import start_heading
        self.checking = bool(self.queue)
        heading = (self.W[L.W_HEAD] + self.queue[0] if self.checking
                   else start_heading(self.W, self.seed, self.run, self.learning))
        self.body.position = (self.W[L.W_SX], self.W[L.W_SY])
        self.body.angle = heading
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.body)
        self.heading0 = heading
        self.obs_trial = self.trial
        self.steps = 0
        self.reward = 0.0
        self.first = True
        self.terminal = False
        self.last = False
        self._sense()

    def _sense(self):
        self.raw, self.scaled, self.x0 = np.empty(2), np.empty(2), np.zeros(2)
        from .kernel import sense
        x, y = self.body.position
        self.D = sense(x, y, self.body.angle, self.W, self.raw, self.scaled, self.x0)

    @property
    def pose(self):
        x, y = self.body.position
        return x, y, self.body.angle

    def observation(self):
        return Observation(self.raw.copy(), self.scaled.copy(), self.x0.copy(), self.reward, self.first,
                           self.terminal, self.last, self.checking, self.obs_trial, self.total)

    def velocity(self, u):
        """(forward speed, yaw rate) for the command u."""
        W = self.W
        return self.R.drive(u, W[L.W_SPEED], W[L.W_BASE], W[L.W_UCLIP])

    def touching_wall(self):
        return bool(self.space.shape_query(self.shape))

    def ir(self):
        """8 IR readings, front first and then clockwise every 45 deg: -1 sees nothing within
        ir_range of the body, +1 touches a wall; and the distances beyond the body [m] (inf: none)."""
        x, y, a = self.pose
        r = self.shape.radius
        reach = r + self.ir_range
        readings, dists = np.full(8, -1.0), np.full(8, math.inf)
        for k in range(8):
            b = a - k * math.pi / 4
            q = self.space.segment_query_first((x, y), (x + reach * math.cos(b), y + reach * math.sin(b)), 0.0,
                                               self.ray_filter)
            if q is not None:
                d = max(0.0, q.alpha * reach - r)
                dists[k] = d
                readings[k] = min(1.0, max(-1.0, 1.0 - 2.0 * d / self.ir_range))
        return readings, dists

    def step(self, u):
        """Apply the steering command; returns the trial summary when the trial ended, else None."""
        if self.done or self.last:
            raise RuntimeError("the trial has ended; call next_trial()")
        R, W = self.R, self.W
        self.first = False
        self.u = u
        if not math.isfinite(u):
            self.terminal = self.last = True
            self.reward = 0.0
            return self._end(R.END_INVALID)
        v, om = self.velocity(u)
        a = self.body.angle
        self.body.velocity = (v * math.cos(a), v * math.sin(a))
        self.body.angular_velocity = om
        self.space.step(self.dt)
        self.total += 1
        self.steps += 1
        dg_prev, db_prev = self.D
        self._sense()
        dg, db = self.D
        end = R.trial_end(dg, db, self.touching_wall(), self.steps, self.max_steps, W[L.W_RESET_D])
        self.reward = R.reward_step(dg, db, dg_prev, db_prev, W[L.W_REWARD_D], int(W[L.W_REWARD_MODE]))
        self.terminal = end in (R.END_GOAL, R.END_BLUE, R.END_WALL)
        if end == R.END_NONE:
            return None
        self.last = True
        return self._end(end)

    def _end(self, end):
        R = self.R
        summary = {"trial": self.trial, "learning_trial": self.learning, "check_trial": self.checking,
                   "steps": self.steps, "end": R.END_NAMES[end], "success": end == R.END_GOAL,
                   "heading_deg": math.degrees(self.heading0), "total_steps": self.total}
        self.trial += 1
        if self.checking:
            self.queue = self.queue[1:] if end == R.END_GOAL else []
            if end == R.END_GOAL and not self.queue:
                self.first_pass = self.learning
                summary["success_test_passed"] = True
        else:
            self.learning += 1
            passed = self.first_pass
            checks, self.streak, self.first_pass = R.learning_trial_done(
                end, self.first_pass, self.streak, self.learning, int(self.W[L.W_CHECK_AFTER]),
                int(self.W[L.W_SUCCESS_TEST]), int(self.W[L.W_STREAK]))
            if checks:
                self.queue = list(self.checks)
            if self.first_pass and not passed:
                summary["success_test_passed"] = True
        self.trial_log.append(summary)
        self.settle(RUNNING if self.queue else R.run_status(self.first_pass, self.stop, self.learning, self.max_trials))
        return summary

    def run_summary(self):
        return {"status": self.status, "trials": self.learning, "success_trial": self.first_pass,
                "all_trials": self.trial, "total_steps": self.total}
