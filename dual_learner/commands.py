"""The subcommands a task gives `dual-learner` (each task's commands module, Task.commands): the
Command record and the options several commands share. Plain Python, like the registry: building
the CLI's parser imports neither numba nor ROS (a task's experiments are imported when its
command runs)."""
from dataclasses import dataclass


@dataclass(frozen=True)
class Command:
    """One subcommand: `dual-learner NAME --config FILE --out DIR ...`. The CLI adds --config,
    --out, --threads and --max-trials to every one; `options(parser)` adds its own. `run(cfg, args)`
    runs it and returns [(summary name, summary)], each printed by the task's `show`; `check(cfg,
    args)`, if given, refuses bad input (ConfigError or ValueError) before any work."""
    name: str
    help: str
    out: str                 # the default output folder
    run: object
    options: object = None
    preset: str = "paper"    # the default --config
    check: object = None


def positive(v):
    """An argparse type: an integer of at least 1."""
    import argparse
    i = int(v)
    if i < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return i


def combination_option(sp):
    sp.add_argument("--combination", choices=("parallel", "sequential", "adaptive"), default=None,
                    help="how the combined learner combines ICO and the actor-critic (/**.combination; "
                         "default: the file's, parallel in the presets)")


def dask_option(sp):
    sp.add_argument("--dask", metavar="local[:N] | tcp://HOST:PORT", default=None,
                    help="run the learning runs on Dask: a LocalCluster of N worker processes, or a running "
                         "scheduler (default: this machine's threads)")


def learners_option(sp):
    sp.add_argument("--learners", nargs="+", choices=("combined", "actor_critic", "ico"),
                    default=("combined", "actor_critic", "ico"))


def fmt(v, spec=".1f"):
    """A number for a summary line, or - for none."""
    return "-" if v is None else format(v, spec)


def weights(v):
    return "(" + ", ".join(f"{x:.3g}" for x in v) + ")"


def run_line(ln, s):
    """One learner's line of a single run's summary (fig8, fig12, fig15): status, trials, the first
    passed success test, the final weights and when they settled."""
    conv = s.get("converged_after")
    extra = f"  weights settle after trial {conv['trial']}" if conv else ""
    if "final_rho" in s:
        final = f"rho {weights(s['final_rho'])}  w {weights(s['final_w'])}"
    else:
        final = "final " + ", ".join(f"{k} {v:.3g}" for k, v in s["final"].items())
    first = s.get("first_success_trial")
    when = f" (success test first passed after {first})" if first else ""
    return f"  {ln:18s} {s['status']:11s} {s['trials']:5d} trials{when}  {final}{extra}"
