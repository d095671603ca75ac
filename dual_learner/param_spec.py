"""A parameter's description (its type, range, meaning and packed slot) and the simulator-node
protocol every task's simulator section begins with. The task folders describe their own sections
with these (tasks/<task>/sections.py); config.py assembles the whole schema."""
from dataclasses import dataclass


class ConfigError(ValueError):
    """A bad experiment file; the message names the file and the key."""


@dataclass(frozen=True)
class Param:
    name: str
    kind: str  # float, int, bool, str, float_array, int_array
    default: object
    description: str
    lo: float = None
    hi: float = None
    lo_open: bool = False
    choices: tuple = ()
    length: int = None  # exact length for arrays, if fixed
    # Its slot (or, for an array, slots) in the kernels' packed vectors (packing.py): P, or a
    # task's plant vector by the name's prefix (config.VECTORS: C_, W_). None: not packed as it is.
    slot: object = None


def _p(*a, **k):
    return Param(*a, **k)


# The simulator-node protocol, the same for every plant.
SIM_PROTOCOL = [
        _p("mode", "str", "lockstep", "lockstep: step when the command of the current step arrives; "
           "free: step on a timer with the latest command.", choices=("lockstep", "free")),
        _p("real_time_factor", "float", 1.0, "Free-running speed relative to real time.", lo=0.0, hi=1e4, lo_open=True),
        _p("command_timeout", "float", 1.0, "Lockstep: re-send the observation after this long without a "
           "command [s].", lo=0.0, hi=3600.0, lo_open=True),
        _p("shutdown_on_done", "bool", True, "The graph shuts down when the run has ended: the simulator, "
           "and the learners and the mixer on its run summary (false: all stay up)."),
        _p("shutdown_delay", "float", 2.0, "Seconds the node stays up after the run, so that late subscribers "
           "still get the kept summaries.", lo=0.0, hi=3600.0),
        _p("trace_file", "str", "", "At the end of the run, the last trial's states and commands (per step) are "
           "written here (npz, atomically); empty: not kept."),
        _p("state_every", "int", 1, "Publish the plant's state (joint_states; odom and ir for the robot) every this many "
           "steps (and at every trial's last step), while the topic has a subscriber.", lo=1, hi=100000),
        _p("wait_subscribers", "int", 0, "Before its first step the simulator waits until trial_summary has this many "
           "matched subscribers (a recorder, the test harness): nothing of the run is missed.", lo=0, hi=1000),
        _p("run_summary_file", "str", "", "The run summary is also written here (JSON, atomically) when the run ends; "
           "empty: not written."),
        _p("clock_every", "int", 10, "Publish /clock every this many steps (every node with use_sim_time "
           "receives each one; per-step messages carry their own stamps).", lo=1, hi=100000),
]
