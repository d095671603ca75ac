"""What every task's compiled run shares: the run statuses and two array helpers."""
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
