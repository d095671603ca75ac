"""What every task shares: the run statuses, two array helpers for the compiled runs, and the
simulator roles' run bookkeeping."""
from numba import njit

TRIAL_LIMIT, SUCCESS, DIVERGED = 0, 1, 2
RUNNING = -1  # the run goes on
STATUS_NAMES = {TRIAL_LIMIT: "trial_limit", SUCCESS: "success", DIVERGED: "diverged"}


@njit(cache=True, inline="always")
def pick(raw, scaled, use_raw, out):
    src = raw if use_raw else scaled
    for k in range(out.shape[0]):
        out[k] = src[k]


@njit(cache=True, inline="always")
def copy(src, dst):
    # An explicit loop: slice assignment costs reference counting on the hot path.
    for k in range(dst.shape[0]):
        dst[k] = src[k]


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
