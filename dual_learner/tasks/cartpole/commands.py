"""The cart-pole's subcommands of `dual-learner` (Figs. 6-12 and the demo) and their printed
summaries. Light: each command imports the experiments when it runs."""
import os

from ...commands import Command, combination_option, dask_option, fmt, learners_option, positive, run_line


def _ex():
    from . import experiments
    return experiments


def _check(cfg, args):
    """The learners fit the cart-pole (4 inputs, one reflex), before any work."""
    from .dynamics import pack_plant
    pack_plant(cfg)


def _check_grid(cfg, args):
    _check(cfg, args)
    _ex().grid_axes(*args.grid)


def _grid_options(sp, grid, runs):
    sp.add_argument("--grid", nargs=2, type=positive, metavar=("N_THETA", "N_X"), default=grid)
    sp.add_argument("--runs", type=positive, default=runs)


def _fig6_options(sp):
    dask_option(sp)
    combination_option(sp)
    _grid_options(sp, (25, 49), 25)
    learners_option(sp)


def _fig7_options(sp):
    dask_option(sp)
    combination_option(sp)
    sp.add_argument("--runs", type=positive, default=25)


def _run_option(sp):
    sp.add_argument("--run", type=int, default=0, help="run index (noise stream)")


def _fig12_options(sp):
    _run_option(sp)
    sp.add_argument("--delay", type=positive, default=100)


def _demo(cfg, args):
    ex = _ex()
    return [("demo-fig6", ex.fig6(cfg, os.path.join(args.out, "fig6"), *args.grid, runs=args.runs,
                                  threads=args.threads)),
            ("demo-fig7", ex.fig7(cfg, os.path.join(args.out, "fig7"), runs=25, threads=args.threads))]


COMMANDS = [
    Command("fig6", "success-rate maps over the (theta, x) grid and their areas", "results/fig6",
            lambda cfg, a: [("fig6", _ex().fig6(cfg, a.out, *a.grid, runs=a.runs, threads=a.threads,
                                                learners=tuple(a.learners)))], _fig6_options, check=_check_grid),
    Command("fig7", "success rate against trials at (1.0 m, -1 deg) and (-1.8 m, -5 deg)", "results/fig7",
            lambda cfg, a: [("fig7", _ex().fig7(cfg, a.out, runs=a.runs, threads=a.threads))], _fig7_options,
            check=_check),
    Command("fig8", "weights against time at (2.1 m, 11 deg)", "results/fig8",
            lambda cfg, a: [("fig8", _ex().fig8(cfg, a.out, run=a.run))], _run_option, check=_check),
    Command("fig9", "the fixed-weight runs of Figs. 9-11", "results/fig9_11",
            lambda cfg, a: [("fig9", _ex().fig9_11(cfg, a.out))], check=_check),
    Command("fig12", "one learner switched on 100 trials after the other", "results/fig12",
            lambda cfg, a: [("fig12", _ex().fig12(cfg, a.out, delay=a.delay, run=a.run))], _fig12_options,
            check=_check),
    Command("demo", "a reduced Fig. 6 map and the Fig. 7 comparison (a few minutes)", "results/demo", _demo,
            lambda sp: _grid_options(sp, (9, 13), 5), check=_check_grid),
]


def show(name, summary):
    """A summary's lines, as each command prints them."""
    print(f"== {name}")
    if name in ("fig6", "demo-fig6"):
        for ln, s in summary["learners"].items():
            a = s["areas_percent"]
            print(f"  {ln:13s} mean rate {a['mean_rate']:5.1f} %  any success {a['any_success']:5.1f} %  "
                  f">=50 % {a['majority']:5.1f} %  (paper {summary['paper_areas_percent'][ln]:.0f} %)  "
                  f"mean trials {fmt(s['mean_trials_to_success'])}  {s['core_s']:.0f} core-s")
        print(f"  wall time {summary['wall_time_s']:.0f} s")
    elif name in ("fig7", "demo-fig7"):
        for key, p in summary["points"].items():
            print(f"  {key} (x = {p['x_m']} m, theta = {p['theta_deg']} deg)")
            for ln, s in p["learners"].items():
                print(f"    {ln:13s} success {100 * s['success_rate']:5.1f} %  mean trials "
                      f"{fmt(s['mean_trials_to_success'])}")
    elif name in ("fig8", "fig12"):
        for ln, s in summary.get("learners", summary.get("orders", {})).items():
            print(run_line(ln, s))
    elif name == "fig9":
        for key, c in summary["cases"].items():
            end = ("balanced for the whole run" if c["balanced"] else
                   f"fails at t = {c['fail_time_s']:.2f} s (theta {c['fail_theta_deg']:.1f} deg, x {c['fail_x_m']:.2f} m)")
            print(f"  {key:15s} F(0) = {c['initial_force_N']:7.2f} N  {end}")
