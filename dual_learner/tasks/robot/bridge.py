"""The base bridge's role, without ROS: the robot task of Sec. 5.2 on any differential-drive base
that gives its pose (odometry) and takes a velocity (a Twist's linear.x and angular.z). The
observation the learners read comes from the pose through the same world functions as robot_sim's
(kernel.sense, world.trial_end, world.reward_step); the learners' command u becomes the base's
velocity through robot_sim's differential drive (world.drive), clipped to the base's limits; the
trials, the success test and the run's status are robot_sim's (trials.RobotTrials).

Free-running: `tick(pose)` once a period (1 / rate) with the latest pose; it returns what the base
should do and, while a trial runs, the observation to publish. Between trials the base is stopped,
reset (the node calls the reset service), brought to the trial's start heading by a turn in place
where needed (a check trial's fixed heading, or a drawn one with start_heading: draw), and the next
trial starts from where the base then is."""
import math

import numpy as np

from ... import slots as S
from ...packing import pack_world
from ..common import Observation
from . import world as R
from .trials import RobotTrials

# Phases of the bridge.
RESET, TURN, RUN, DONE = "reset", "turn", "run", "done"


class BaseBridge:
    def __init__(self, cfg):
        self.cfg = cfg
        r, rw, b = cfg["robot_sim"], cfg["robot_world"], cfg["base_bridge"]
        self.W, self.checks = pack_world(cfg)
        self.rate = b["rate"] or 1.0 / r["dt"]
        self.period = 1.0 / self.rate
        self.max_steps = max(1, int(round(rw["max_trial_time"] * self.rate)))
        self.max_linear, self.max_angular = b["max_linear"], b["max_angular"]
        self.reset_tolerance = b["reset_tolerance"]
        self.heading_tolerance = math.radians(b["heading_tolerance_deg"])
        self.turn_gain = b["turn_gain"]
        self.draw = b["start_heading"] == "draw"
        self.wall_source = b["wall_source"]
        self.scan_margin = b["scan_margin"]
        self.radius, self.half = rw["robot_radius"], 0.5 * rw["arena_size"]
        self.trials = RobotTrials(cfg, self.W, self.checks)
        self.total = 0           # steps taken in the run: the observations' noise counter
        self.phase = RESET
        self.target = None       # the heading the turn goes to
        self.steps = 0
        self.D_prev = (0.0, 0.0)
        self.heading0 = 0.0
        self.raw, self.scaled, self.x0 = np.empty(2), np.empty(2), np.zeros(2)

    # -- the world --------------------------------------------------------------------------------
    def move(self, which, x, y):
        """The goal (`goal`) or the avoided object (`blue`) moved to (x, y) in the odom frame."""
        ix, iy = (S.W_GX, S.W_GY) if which == "goal" else (S.W_BX, S.W_BY)
        self.W[ix], self.W[iy] = float(x), float(y)

    def sense(self, pose):
        from .kernel import sense
        x, y, a = pose
        return sense(x, y, a, self.W, self.raw, self.scaled, self.x0)

    def at_wall(self, pose, scan_min):
        if self.wall_source == "arena":
            return R.touches_wall(pose[0], pose[1], self.half, self.radius)
        if self.wall_source == "scan":
            return scan_min is not None and scan_min < self.radius + self.scan_margin
        return False

    def velocity(self, u):
        """The base's (linear.x, angular.z) for the learners' command u (robot_sim's drive), within the
        base's limits; (0, 0) for a non-finite u. Returns (v, omega, finite)."""
        if not math.isfinite(u):
            return 0.0, 0.0, False
        v, om = R.drive(u, self.W[S.W_SPEED], self.W[S.W_BASE], self.W[S.W_UCLIP])
        return (min(self.max_linear, max(-self.max_linear, v)), min(self.max_angular, max(-self.max_angular, om)),
                True)

    # -- between trials ---------------------------------------------------------------------------
    def at_start(self, pose):
        return math.hypot(pose[0] - self.W[S.W_SX], pose[1] - self.W[S.W_SY]) <= self.reset_tolerance

    def reset_done(self, pose):
        """The base shows the start position after a reset: the next trial's heading is chosen (a
        check trial's, or a drawn one with start_heading: draw), turned to if need be."""
        heading = self.trials.next_heading()
        if self.trials.checking or self.draw:
            self.target = heading
            self.phase = TURN
        else:
            self.target = None
            self._begin(pose)

    def turn(self, pose):
        """A turn in place towards the start heading: the angular velocity, or None once there (the
        trial has begun)."""
        err = R.wrap(self.target - pose[2])
        if abs(err) <= self.heading_tolerance:
            self._begin(pose)
            return None
        return min(self.max_angular, max(-self.max_angular, self.turn_gain * err))

    def _begin(self, pose):
        self.phase = RUN
        self.steps = 0
        self.heading0 = pose[2]
        self.first = True
        self.invalid = False
        self.obs_trial = self.trials.trial

    # -- a trial ----------------------------------------------------------------------------------
    def tick(self, pose, scan_min=None):
        """One period of a running trial with the base at `pose` = (x, y, yaw): the observation,
        and the trial's summary if it ended here (else None)."""
        D = self.sense(pose)
        summary = None
        reward, terminal, last = 0.0, False, False
        if self.invalid:  # the learners' last command was not finite: the trial ends, as in robot_sim
            terminal = last = True
            summary = self.end_trial(R.END_INVALID)
        elif not self.first:
            self.total += 1
            self.steps += 1
            end = R.trial_end(D[0], D[1], self.at_wall(pose, scan_min), self.steps, self.max_steps,
                              self.W[S.W_RESET_D])
            reward = R.reward_step(D[0], D[1], self.D_prev[0], self.D_prev[1], self.W[S.W_REWARD_D],
                                   int(self.W[S.W_REWARD_MODE]))
            terminal = bool(R.terminal_end(end))
            if end != R.END_NONE:
                last = True
                summary = self.end_trial(end)
        obs = Observation(self.raw.copy(), self.scaled.copy(), self.x0.copy(), reward, self.first, terminal, last,
                          self.trials.checking if not last else bool(summary["check_trial"]), self.obs_trial,
                          self.total)
        self.first = False
        self.D_prev = D
        return obs, summary

    def end_trial(self, end):
        summary = self.trials.end(end, self.steps, self.heading0, self.total)
        self.phase = DONE if self.trials.done else RESET
        return summary

    def invalid_command(self):
        """A non-finite command: the running trial ends at the next tick (END_INVALID)."""
        if self.phase == RUN:
            self.invalid = True

    def run_summary(self):
        return self.trials.run_summary(self.total)
