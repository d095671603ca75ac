"""What every task shares: the observation a simulator role gives the learners, the run statuses,
the learner variants, and the simulator roles' run
bookkeeping (the Task record and the learner variants are in task.py)."""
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

