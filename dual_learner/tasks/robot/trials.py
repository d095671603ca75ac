"""The robot's run of trials (Sec. 5.2), one trial at a time, without ROS: learning trials from
drawn start headings and, by the success test's rule, check trials from its fixed headings; each
trial's summary and the run's status. robot_sim's role (sim.py) and the base bridge (bridge.py) keep
their trials with it; the batch kernel (kernel.run_robot) applies the same world rules."""
import math

from ... import slots as S
from ..common import RUNNING, STATUS_NAMES
from . import world as R


class RobotTrials:
    def __init__(self, cfg, W, checks):
        c = cfg["robot_sim"]
        cw = cfg["robot_world"]
        self.W, self.checks = W, checks
        self.seed, self.run = c["seed"], c["run"]
        self.max_trials, self.stop = cw["max_trials"], cw["stop_on_success"]
        self.trial = 0       # learning and check trials
        self.learning = 0    # learning trials
        self.queue = []      # check headings still to run
        self.checking = False
        self.first_pass = 0
        self.streak = 0      # learning trials in a row that reached the goal (success_test learning_trials)
        self.done = False
        self.status = None
        self.log = []

    def next_heading(self):
        """The start heading [rad] of the trial about to start: a check trial's fixed one while the
        success test runs, else a learning trial's drawn one (kernel.start_heading)."""
        from .kernel import start_heading
        self.checking = bool(self.queue)
        return (self.W[S.W_HEAD] + self.queue[0] if self.checking
                else start_heading(self.W, self.seed, self.run, self.learning))

    def end(self, end, steps, heading, total):
        """The trial ended (world.END_*) after `steps` steps from `heading`: its summary, and the
        success test and the run's status brought up to date."""
        summary = {"trial": self.trial, "learning_trial": self.learning, "check_trial": self.checking,
                   "steps": steps, "end": R.END_NAMES[end], "success": end == R.END_GOAL,
                   "heading_deg": math.degrees(heading), "total_steps": total}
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
                end, self.first_pass, self.streak, self.learning, int(self.W[S.W_CHECK_AFTER]),
                int(self.W[S.W_SUCCESS_TEST]), int(self.W[S.W_STREAK]))
            if checks:
                self.queue = list(self.checks)
            if self.first_pass and not passed:
                summary["success_test_passed"] = True
        self.log.append(summary)
        status = RUNNING if self.queue else R.run_status(self.first_pass, self.stop, self.learning, self.max_trials)
        if status != RUNNING:
            self.done, self.status = True, STATUS_NAMES[status]
        return summary

    def run_summary(self, total):
        return {"status": self.status, "trials": self.learning, "success_trial": self.first_pass,
                "all_trials": self.trial, "total_steps": total}
