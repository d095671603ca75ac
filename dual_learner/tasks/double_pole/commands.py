"""The double pole's subcommands of `dual-learner` (the paper's Fig. 6-8 experiments carried over)
and their printed summaries. Light: each command imports the experiments when it runs."""
from ...commands import Command, dask_option, fmt, learners_option, positive

PRESET = "double_pole"


def _ex():
    from . import experiments
    return experiments


def _check_map(cfg, args):
    # (That the learners fit the plant, every Config has been checked for: sections.check.)
    _ex().map_axes(args.grid)


def _map_options(sp):
    dask_option(sp)
    sp.add_argument("--grid", type=positive, default=9, metavar="N", help="N x N starts over theta1, theta2 in [-10, 10] deg")
    sp.add_argument("--runs", type=positive, default=5)
    learners_option(sp)


def _fig7_options(sp):
    dask_option(sp)
    sp.add_argument("--runs", type=positive, default=25)


def _run_option(sp):
    sp.add_argument("--run", type=int, default=0, help="run index (noise stream)")


COMMANDS = [
    Command("double_pole_fig6", "the double pole: success maps over the two poles' initial angles",
            "results/double_pole/fig6",
            lambda cfg, a: [("double_pole_fig6", _ex().fig6(cfg, a.out, a.grid, runs=a.runs, threads=a.threads,
                                                            learners=tuple(a.learners)))],
            _map_options, preset=PRESET, check=_check_map),
    Command("double_pole_fig7", "the double pole: the three learners at two starts", "results/double_pole/fig7",
            lambda cfg, a: [("double_pole_fig7", _ex().fig7(cfg, a.out, runs=a.runs, threads=a.threads))],
            _fig7_options, preset=PRESET),
    Command("double_pole_fig8", "the double pole: the weights after each trial", "results/double_pole/fig8",
            lambda cfg, a: [("double_pole_fig8", _ex().fig8(cfg, a.out, run=a.run))], _run_option, preset=PRESET),
]


def _line(name, s):
    q = s["longest_trial_s"]
    return (f"    {name:13s} success {100 * s['success_rate']:5.1f} ± {100 * s['success_rate_se']:4.1f} %  mean trials "
            f"{fmt(s['mean_trials_to_success'])}  longest trial median {q['median']:.2f} s [{q['q25']:.2f}, "
            f"{q['q75']:.2f}], max {q['max']:.2f} s")


def show(name, summary):
    print(f"== {name}")
    if name == "double_pole_fig6":
        for ln, s in summary["learners"].items():
            print(_line(ln, s) + f"  {s['core_s']:.0f} core-s")
        print(f"  wall time {summary['wall_time_s']:.0f} s")
    elif name == "double_pole_fig7":
        for key, p in summary["points"].items():
            print(f"  {key} (theta1 = {p['theta1_deg']} deg, theta2 = {p['theta2_deg']} deg)")
            for ln, s in p["learners"].items():
                print(_line(ln, s))
    else:
        for ln, s in summary["learners"].items():
            print(f"  {ln:13s} {s['status']:11s} {s['trials']:5d} trials, longest {s['longest_trial_steps']} steps")
