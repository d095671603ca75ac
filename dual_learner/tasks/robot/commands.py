"""The robot's subcommands of `dual-learner` (Figs. 13-20) and their printed summaries. Light:
each command imports the experiments when it runs."""
from ...commands import Command, combination_option, dask_option, fmt, learners_option, positive, run_line

# The default preset: the one that comes closest to Fig. 14 (docs/REPORT.md).
PRESET = "robot_eq5_draw"


def _ex():
    from . import experiments
    return experiments


def _fig14_options(sp):
    dask_option(sp)
    combination_option(sp)
    sp.add_argument("--runs", type=positive, default=50)
    learners_option(sp)


def _fig15_options(sp):
    sp.add_argument("--run", type=int, default=None, help="run index (noise stream); default: the first of "
                    "runs 0-49 in which the combined learner passes the success test")
    sp.add_argument("--headings", type=positive, default=11, help="start headings of the trajectory plots")


def _fig15(cfg, args):
    rx = _ex()
    run = args.run if args.run is not None else rx.first_successful_run(cfg)
    summary, runs = rx.fig15(cfg, args.out, run=run)
    return [("fig15", summary), ("fig17_20", rx.fig17_20(cfg, args.out, run=run, n_headings=args.headings,
                                                          recorded=runs["combined"]))]


COMMANDS = [
    Command("fig13", "robot: the arena, drawn like Fig. 13c", "results/fig13",
            lambda cfg, a: [("fig13", _ex().fig13(cfg, a.out))], preset=PRESET),
    Command("fig14", "robot: success rate and trials to success of the three learners", "results/fig14",
            lambda cfg, a: [("fig14", _ex().fig14(cfg, a.out, runs=a.runs, threads=a.threads,
                                                  learners=tuple(a.learners)))], _fig14_options, preset=PRESET),
    Command("fig15", "robot: weights against time, one combined run and each learner alone; with the "
            "trajectories of Figs. 17-20 from the combined run", "results/fig15_20", _fig15, _fig15_options,
            preset=PRESET),
]


def show(name, summary):
    """A summary's lines, as each command prints them."""
    print(f"== {name}")
    if name == "fig14":
        for ln, s in summary["learners"].items():
            r, q = s.get("weight_ratio"), s.get("trials_to_success_quartiles")
            ratio = ("-" if r is None or r["n"] == 0 else
                     f"median {r['median']:.2f}, mean {r['mean']:.2f} +- {r['sd']:.2f} over {r['n']} runs "
                     f"(w_G, w_B > 0 in {r['w_positive']['n']})")
            trials = "-" if q is None else f"{q[1]:.0f} (IQR {q[0]:.0f}-{q[2]:.0f})"
            print(f"  {ln:13s} success {100 * s['success_rate']:5.1f} +- {100 * s['success_rate_se']:.1f} %  "
                  f"trials to success {trials}  ratio {ratio}  ends {s['trial_ends']}  {s['core_s']:.0f} core-s")
        for pair, o in summary.get("orderings", {}).items():
            print(f"  {pair}: success {100 * o['share_difference']:+.1f} +- {100 * o['share_difference_se']:.1f} points "
                  f"(p {o['p_share']:.3f}{', significant' if o['share_significant'] else ''}), trials p "
                  f"{fmt(o['p_trials'], '.3f')}{' (significant)' if o['trials_significant'] else ''}")
        print(f"  wall time {summary['wall_time_s']:.0f} s")
    elif name == "fig17_20":
        for key, st in summary["states"].items():
            rates = ", ".join(f"{c} {100 * v['goal_rate']:.0f} %" for c, v in st["controllers"].items())
            print(f"  {key}: goal reached: {rates}")
    elif name == "fig15":
        for ln, s in summary["learners"].items():
            print(run_line(ln, s))
    elif name == "fig13":
        g = summary["geometry"]
        print(f"  arena {g['arena_size_m']} m, start {g['start_m']}, goal {g['goal_m']} (bearing "
              f"{g['goal_bearing_from_start_deg']:.0f} deg), blue {g['blue_m']} (bearing "
              f"{g['blue_bearing_from_start_deg']:.0f} deg), reward radius {g['reward_radius_m']:.2f} m")
