"""What every task shares: the observation a simulator role gives the learners, the run statuses,
the learner variants, the sweeps' default summary, and the simulator roles' run
bookkeeping (the Task record and the learner variants are in task.py)."""
import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np

from .task import LEARNERS, learner_cfg  # noqa: F401  (the learner variants, for the tasks' experiments)

TRIAL_LIMIT, SUCCESS, DIVERGED = 0, 1, 2
RUNNING = -1  # the run goes on
# A run's learned weights, the starting ones in and the final ones out: ICO's rho, the actor's w,
# the critic's v, and the combination's (zeta_ICO, zeta_RL).
Learned = namedtuple("Learned", "rho w v zeta")
STATUS_NAMES = {TRIAL_LIMIT: "trial_limit", SUCCESS: "success", DIVERGED: "diverged"}


@dataclass
class Observation:
    """What the simulator publishes each step (the fields a learner needs)."""
    raw: np.ndarray          # x_k in SI units
    scaled: np.ndarray       # x_k mapped onto [-1, 1]
    reflex: np.ndarray       # x0 per reflex
    reward: float
    first: bool              # first step of a trial: no transition to learn from
    terminal: bool           # failure: TD error without bootstrap
    last: bool               # the trial ends here: no command is needed
    check: bool              # the two-trial rule's check trial: exploration and ICO learning off
    trial: int
    step: int                # steps taken so far in the run (the noise counter)


class SimRole:
    """The run bookkeeping both simulator roles share (each provides _start_trial)."""

    done = False
    status = None

    def settle(self, status):
        """The run ends once a trial's result is not RUNNING."""
        if status != RUNNING:
            self.done, self.status = True, STATUS_NAMES[status]

    def next_trial(self):
        if not self.done:
            self._start_trial()

    def begin_run(self):
        """The run's counters, then its first trial (_start_trial)."""
        self.total = self.trial = 0
        self.checking = False
        self.trial_log = []
        self._start_trial()

    def begin_trial(self):
        """A trial's flags and counters (a task's _start_trial calls it, then sets the plant)."""
        self.obs_trial = self.trial  # the trial's index on all its observations, the last included
        self.steps, self.reward = 0, 0.0
        self.first, self.terminal, self.last = True, False, False

    def end_trial(self, ok, reason):
        """A trial's end where one successful trial ends the run (no check trials): its summary,
        logged and returned (needs trial, steps, total, trial_log, max_trials). A trial whose
        state became non-finite (reason "diverged") ends the run as diverged, as in the kernels."""
        summary = {"trial": self.trial, "steps": self.steps, "success": ok, "reason": reason,
                   "check_trial": False, "total_steps": self.total}
        self.trial_log.append(summary)
        self.trial += 1
        self.settle(DIVERGED if reason == "diverged" else SUCCESS if ok else
                    TRIAL_LIMIT if self.trial >= self.max_trials else RUNNING)
        return summary

    def run_summary(self):
        return {"status": self.status, "trials": self.trial, "total_steps": self.total}


class PlantRole(SimRole):
    """A simulator role whose plant fails at a limit and succeeds after max_steps steps (the
    cart-pole's, the double pole's): its step, once. A task gives `force(o_com)`, the applied
    input, and `advance(F)`, which moves its state and returns (reward, failed, finite); a trial's
    end goes to `finish(ok, reason)` (end_trial unless the task has check trials)."""

    def finish(self, ok, reason):
        return self.end_trial(ok, reason)

    def step(self, o_com):
        """Apply the command; returns the trial summary when the trial ended, else None. A
        non-finite command is refused: the trial ends as failed, the state is not integrated."""
        if self.done or self.last:
            raise RuntimeError("the trial has ended; call next_trial()")
        F = self.force(o_com)
        self.first = False
        if not math.isfinite(F):
            self.terminal = self.last = True
            self.reward = -1.0
            return self.finish(False, "invalid command")
        self.reward, fail, fin = self.advance(F)
        self.total += 1
        self.steps += 1
        self.terminal = bool(fail)
        if not fin:
            self.terminal = self.last = True
            return self.finish(False, "diverged")
        if fail:
            self.last = True
            return self.finish(False, "failure")
        if self.steps >= self.max_steps:
            self.last = True
            return self.finish(True, "balanced")
        return None


class SweepSummary:
    """How a task's sweeps (dual_learner/sweep_file.py) are read and summarised: its experiments
    module's SWEEP, an instance of this or of a subclass; a task without one gets this. The
    default: runs that start where the file says (no `inits`), each (variant, learner)'s success
    share with its standard error and mean trials to success."""
    inits = False            # whether a sweep file names initial conditions (parse_inits)
    default_inits = None
    head_cols = ()           # the task's Parquet columns before run, status, trials, steps
    tail_cols = ()           # and after them
    trials_key = "trials"    # the results' trials to success

    def parse_inits(self, doc, source):
        """(initial conditions, grid axes or None) from a sweep file's `inits`."""
        raise NotImplementedError

    def rows(self, sw, res, cols):
        """The task's columns (and run) of one (variant, learner)'s rows."""
        cols["run"] += np.arange(len(res["status"])).tolist()

    def entry(self, sw, res, entry):
        """The task's summary of one (variant, learner), into entry; returns its success-rate map
        (for a grid of initial conditions) or None."""
        from ..stats import share
        ok = res["status"] == SUCCESS
        tr = res[self.trials_key]
        entry["success_rate"] = float(ok.mean())
        entry["success_rate_se"] = share(int(ok.sum()), len(ok))["se"]
        entry["mean_trials_to_success"] = float(tr[ok].mean()) if ok.any() else None
        return None

    def head(self, sw):
        """The table's columns of the results, one or more per learner, and after them."""
        from ..plots import TITLES
        return [f"{TITLES[ln]}: success ± se, mean trials" for ln in sw.learners]

    def cells(self, sw, row):
        """The cells of one variant's row (row: its results, a learner each)."""
        out = []
        for r in row:
            mt = r["mean_trials_to_success"]
            out.append(f"{100 * r['success_rate']:.0f} ± {100 * r['success_rate_se']:.0f} %, "
                       f"{'-' if mt is None else f'{mt:.0f}'}")
        return out

    def bar(self, r):
        """(the plotted success [%] of one result, its axis label)."""
        return 100 * r["success_rate"], "success rate [%]"


class RunDraws:
    """A Gymnasium environment's run and trial (its task's gym_env): reset(seed=r) starts run r of
    the file's seed, and every reset after it the next trial, so the environment draws what the
    batch engine draws for that run's trials."""

    def _next_trial(self, seed):
        if seed is not None:
            self.run, self.trial = int(seed), 0
        else:
            self.trial += 1
        return self.run, self.trial
