"""The mobile robot's simulator role (Sec. 5.2), one step at a time, without ROS: the node wraps it."""
import math

import numpy as np

from ... import slots as S
from ...packing import pack
from ..common import Observation
from .trials import RobotTrials


class RobotSim:
    """The mobile robot of Sec. 5.2 in pymunk: a kinematic disc driven by the differential drive,
    the arena's walls as static segments (contact by pymunk's shape query), the IR sensors as
    pymunk ray queries. The pose is integrated by pymunk; the sensors and rules are the core's, so
    a run equals the batch engine's (test/test_robot.py)."""

    WALLS = 1  # collision category of the walls

    def __init__(self, cfg):
        import pymunk

        from ...packing import pack_world
        from . import world as R
        self.R = R
        self.cfg = cfg
        c = cfg["robot_sim"]
        cw = cfg["robot_world"]
        self.pk = pack(cfg)
        self.P = self.pk.P
        self.W, self.checks = pack_world(cfg)
        self.dt = c["dt"]
        self.ir_range = c["ir_range"]
        self.max_steps = int(self.W[S.W_MAX_STEPS])
        self.space = pymunk.Space()
        half = 0.5 * cw["arena_size"]
        corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
        self.walls = [pymunk.Segment(self.space.static_body, corners[i], corners[(i + 1) % 4], 0.0) for i in range(4)]
        for seg in self.walls:
            seg.filter = pymunk.ShapeFilter(categories=self.WALLS)
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.shape = pymunk.Circle(self.body, cw["robot_radius"])
        self.shape.filter = pymunk.ShapeFilter(categories=2, mask=self.WALLS)
        self.space.add(self.body, self.shape, *self.walls)
        self.ray_filter = pymunk.ShapeFilter(mask=self.WALLS)
        self.total = 0
        self.trials = RobotTrials(cfg, self.W, self.checks)
        self.u = 0.0
        self._start_trial()

    # The run's bookkeeping (trials.RobotTrials), as the node and the tests read it.
    trial = property(lambda self: self.trials.trial)
    learning = property(lambda self: self.trials.learning)
    checking = property(lambda self: self.trials.checking)
    first_pass = property(lambda self: self.trials.first_pass)
    done = property(lambda self: self.trials.done)
    status = property(lambda self: self.trials.status)
    trial_log = property(lambda self: self.trials.log)

    def next_trial(self):
        if not self.done:
            self._start_trial()

    def _start_trial(self):
        heading = self.trials.next_heading()
        self.place(self.W[S.W_SX], self.W[S.W_SY], heading)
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
        return self.R.drive(u, W[S.W_SPEED], W[S.W_BASE], W[S.W_UCLIP])

    def move(self, v, om):
        """One step of dt at forward speed v and yaw rate om (pymunk integrates the pose)."""
        a = self.body.angle
        self.body.velocity = (v * math.cos(a), v * math.sin(a))
        self.body.angular_velocity = om
        self.space.step(self.dt)

    def place(self, x, y, heading):
        """The body at (x, y) with `heading`, at rest (a reset of the base)."""
        self.body.position = (x, y)
        self.body.angle = heading
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.body)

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
        self.move(*self.velocity(u))
        self.total += 1
        self.steps += 1
        dg_prev, db_prev = self.D
        self._sense()
        dg, db = self.D
        end = R.trial_end(dg, db, self.touching_wall(), self.steps, self.max_steps, W[S.W_RESET_D])
        self.reward = R.reward_step(dg, db, dg_prev, db_prev, W[S.W_REWARD_D], int(W[S.W_REWARD_MODE]))
        self.terminal = bool(R.terminal_end(end))
        if end == R.END_NONE:
            return None
        self.last = True
        return self._end(end)

    def _end(self, end):
        return self.trials.end(end, self.steps, self.heading0, self.total)

    def run_summary(self):
        return self.trials.run_summary(self.total)


def input_scales(cfg, raw):
    """The divisors of a learner's inputs (the kernel's rule)."""
    from .kernel import input_scales as scales
    return scales(raw)
