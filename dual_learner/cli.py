"""`dual-learner`: one subcommand per experiment of the paper, each reading an experiment file."""
import argparse
import json
import os
import sys
import time

from . import config as config_mod
from . import tasks
from .config import ConfigError

PRESETS_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config"))


def preset_path(name):
    """A preset by name from the source tree or the installed share folder, or a path as given."""
    if os.path.exists(name):
        return name
    candidates = [os.path.join(PRESETS_DIR, f"{name}.yaml"),
                  os.path.join(sys.prefix, "share", "dual_learner", "config", f"{name}.yaml")]
    for c in candidates:
        if os.path.exists(c):
            return c
    raise ConfigError(f"{name}: no such file or preset (the presets: {', '.join(preset_names())})")


def preset_names():
    folders = [PRESETS_DIR, os.path.join(sys.prefix, "share", "dual_learner", "config")]
    return sorted({f[:-5] for d in folders if os.path.isdir(d) for f in os.listdir(d) if f.endswith(".yaml")})


def check_out(out):
    """--out must be a folder this user can create or write into: refused before any work (a
    results folder that fails at the end loses the whole run). Tried with a temporary file in the
    folder or its nearest existing parent (permissions alone say nothing for root or a read-only
    mount); nothing stays behind."""
    import tempfile
    path = os.path.abspath(out)
    base = path
    while not os.path.exists(base):
        base = os.path.dirname(base)
    if not os.path.isdir(base):
        raise ConfigError(f"--out {out}: {base} is a file, not a folder")
    try:
        with tempfile.TemporaryFile(dir=base):
            pass
    except OSError as exc:
        where = f"cannot create {path}: {base} takes no new files" if base != path else f"cannot write into {base}"
        raise ConfigError(f"--out {out}: {where} ({exc.strerror})") from None


def check_dask(spec):
    """--dask: local, local:N or a scheduler's address with its protocol (refused at once: an
    address without one is taken as a host name and fails only after the connect timeout)."""
    if spec is None:
        return
    if spec == "local" or spec.startswith("local:"):
        n = spec.partition(":")[2]
        if n and not (n.isdigit() and int(n) >= 1):
            raise ConfigError(f"--dask {spec}: local:N takes a number of workers, at least one worker")
        return
    if "://" not in spec or spec.split("://", 1)[0] not in ("tcp", "tls", "ucx", "inproc", "ws", "wss"):
        raise ConfigError(f"--dask {spec}: expected local, local:N or a scheduler address such as "
                          "tcp://HOST:8786")


# Presets that hold only what they change, and the preset each one overlays.
OVERLAYS = {"paper_range15": "paper", "authors_code": "paper", "robot_eq5_draw": "robot",
            "robot_group_code": "robot", "robot_base": "robot"}
# The robot subcommands' default: the preset that comes closest to Fig. 14 (docs/REPORT.md).
ROBOT_DEFAULT = "robot_eq5_draw"


def preset_paths(name):
    """The files of a preset or a path, in load order: an overlay preset (by name, or its file)
    comes after the preset it overlays."""
    path = preset_path(name)
    stem = os.path.splitext(os.path.basename(path))[0]
    if stem in OVERLAYS and os.path.samefile(path, preset_path(stem)):
        return preset_paths(OVERLAYS[stem]) + [path]
    return [path]


def presets_paths(names):
    """The files of several presets in load order, each file once (at its first place): with
    `--config robot_eq5_draw --config robot_base` both overlays lie on one robot.yaml, not the second
    overlay's base over the first overlay."""
    out = []
    for name in names:
        for p in preset_paths(name):
            if not any(os.path.samefile(p, q) for q in out):
                out.append(p)
    return out


def _positive(v):
    i = int(v)
    if i < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return i


def _combination_option(sp):
    sp.add_argument("--combination", choices=("parallel", "sequential", "adaptive"), default=None,
                    help="how the combined learner combines ICO and the actor-critic (/**.combination; "
                         "default: the file's, parallel in the presets)")


def _dask_option(sp):
    sp.add_argument("--dask", metavar="local[:N] | tcp://HOST:PORT", default=None,
                    help="run the learning runs on Dask: a LocalCluster of N worker processes, or a running "
                         "scheduler (default: this machine's threads)")


def build_parser():
    p = argparse.ArgumentParser(prog="dual-learner", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)

    def common(sp, out, preset="paper"):
        sp.add_argument("--config", action="append", default=None,
                        help=f"experiment YAML file or preset name (default: {preset}); given again, each later "
                             "file overlays the ones before (as several ROS 2 --params-file)")
        sp.set_defaults(default_config=preset)
        sp.add_argument("--out", default=out, help=f"output folder (default: {out})")
        sp.add_argument("--threads", type=_positive, default=None, help="worker threads (default: all cores)")
        sp.add_argument("--max-trials", type=_positive, default=None,
                        help=f"override {'robot_sim' if preset.startswith('robot') else 'cartpole_sim'}.max_trials")

    s = sub.add_parser("fig6", help="success-rate maps over the (theta, x) grid and their areas")
    _dask_option(s)
    _combination_option(s)
    common(s, "results/fig6")
    s.add_argument("--grid", nargs=2, type=_positive, metavar=("N_THETA", "N_X"), default=(25, 49))
    s.add_argument("--runs", type=_positive, default=25)
    s.add_argument("--learners", nargs="+", choices=("combined", "actor_critic", "ico"),
                   default=("combined", "actor_critic", "ico"))
    s = sub.add_parser("fig7", help="success rate against trials at (1.0 m, -1 deg) and (-1.8 m, -5 deg)")
    _dask_option(s)
    _combination_option(s)
    common(s, "results/fig7")
    s.add_argument("--runs", type=_positive, default=25)
    s = sub.add_parser("fig8", help="weights against time at (2.1 m, 11 deg)")
    common(s, "results/fig8")
    s.add_argument("--run", type=int, default=0, help="run index (noise stream)")
    s = sub.add_parser("fig9", help="the fixed-weight runs of Figs. 9-11")
    common(s, "results/fig9_11")
    s = sub.add_parser("fig12", help="one learner switched on 100 trials after the other")
    common(s, "results/fig12")
    s.add_argument("--run", type=int, default=0)
    s.add_argument("--delay", type=_positive, default=100)
    s = sub.add_parser("fig13", help="robot: the arena, drawn like Fig. 13c")
    common(s, "results/fig13", ROBOT_DEFAULT)
    s = sub.add_parser("fig14", help="robot: success rate and trials to success of the three learners")
    _dask_option(s)
    _combination_option(s)
    common(s, "results/fig14", ROBOT_DEFAULT)
    s.add_argument("--runs", type=_positive, default=50)
    s.add_argument("--learners", nargs="+", choices=("combined", "actor_critic", "ico"),
                   default=("combined", "actor_critic", "ico"))
    s = sub.add_parser("fig15", help="robot: weights against time, one combined run and each learner alone; "
                       "with the trajectories of Figs. 17-20 from the combined run")
    common(s, "results/fig15_20", ROBOT_DEFAULT)
    s.add_argument("--run", type=int, default=None, help="run index (noise stream); default: the first of "
                   "runs 0-49 in which the combined learner passes the success test")
    s.add_argument("--headings", type=_positive, default=11, help="start headings of the trajectory plots")
    s = sub.add_parser("sweep", help="learning runs over the product of parameters' values, one Parquet row a run "
                                     "(dual_learner/sweep_file.py describes the file)")
    s.add_argument("sweep_file", help="the sweep YAML file")
    s.add_argument("--out", default="results/sweep", help="output folder (default: results/sweep)")
    s.add_argument("--threads", type=_positive, default=None, help="worker threads (default: all cores)")
    _dask_option(s)

    s = sub.add_parser("paper", help="every experiment of the paper, then DIR/report.md and report.html "
                                     "(dual_learner/paper.py)")
    s.add_argument("--out", default="results/paper", help="output folder (default: results/paper)")
    s.add_argument("--scale", choices=("quick", "paper"), default="quick",
                   help="the paper's grids and run counts, or a few minutes' worth (default: quick)")
    s.add_argument("--only", default=None, metavar="NAME,NAME",
                   help="these experiments only (dual_learner/experiments.py's EXPERIMENTS: fig6, fig7, fig7_paper_range15, "
                        "fig7_authors_code, fig8..., fig9..., fig12, fig13, fig14, fig14_robot, fig14_group_code, fig15, "
                        "fig15_robot)")
    s.add_argument("--threads", type=_positive, default=None, help="worker threads (default: all cores)")
    _dask_option(s)
    s = sub.add_parser("rerun", help="recompute a results folder from its params.yaml and command; equal, or "
                                     "every difference")
    s.add_argument("folder", help="a results folder (with summary.json and params.yaml)")
    s.set_defaults(out=None)
    s = sub.add_parser("report", help="rewrite the generated tables of a markdown file (docs/REPORT.md) from the "
                                      "results they quote, or with --check list those that differ")
    s.add_argument("doc", help="the markdown file with <!-- generated: KIND FOLDER --> blocks")
    s.add_argument("--check", action="store_true", help="change nothing; exit 1 if a block differs")
    s.set_defaults(out=None)

    s = sub.add_parser("demo", help="a reduced Fig. 6 map and the Fig. 7 comparison (a few minutes)")
    common(s, "results/demo")
    s.add_argument("--grid", nargs=2, type=_positive, metavar=("N_THETA", "N_X"), default=(9, 13))
    s.add_argument("--runs", type=_positive, default=5)
    return p


ROBOT_CMDS = ("fig13", "fig14", "fig15")


def _t(v, fmt=".1f"):
    return "-" if v is None else format(v, fmt)


def _w(v):
    return "(" + ", ".join(f"{x:.3g}" for x in v) + ")"


def _print_summary(name, summary):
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
                  f"{_t(o['p_trials'], '.3f')}{' (significant)' if o['trials_significant'] else ''}")
        print(f"  wall time {summary['wall_time_s']:.0f} s")
        return
    if name == "fig17_20":
        for key, st in summary["states"].items():
            rates = ", ".join(f"{c} {100 * v['goal_rate']:.0f} %" for c, v in st["controllers"].items())
            print(f"  {key}: goal reached: {rates}")
        return
    if name in ("fig6", "demo-fig6"):
        for ln, s in summary["learners"].items():
            a = s["areas_percent"]
            print(f"  {ln:13s} mean rate {a['mean_rate']:5.1f} %  any success {a['any_success']:5.1f} %  "
                  f">=50 % {a['majority']:5.1f} %  (paper {summary['paper_areas_percent'][ln]:.0f} %)  "
                  f"mean trials {_t(s['mean_trials_to_success'])}  {s['core_s']:.0f} core-s")
        print(f"  wall time {summary['wall_time_s']:.0f} s")
    elif name in ("fig7", "demo-fig7"):
        for key, p in summary["points"].items():
            print(f"  {key} (x = {p['x_m']} m, theta = {p['theta_deg']} deg)")
            for ln, s in p["learners"].items():
                print(f"    {ln:13s} success {100 * s['success_rate']:5.1f} %  mean trials "
                      f"{_t(s['mean_trials_to_success'])}")
    elif name in ("fig8", "fig12", "fig15"):
        for ln, s in summary.get("learners", summary.get("orders", {})).items():
            conv = s.get("converged_after")
            extra = f"  weights settle after trial {conv['trial']}" if conv else ""
            if "final_rho" in s:
                weights = f"rho {_w(s['final_rho'])}  w {_w(s['final_w'])}"
            else:
                weights = "final " + ", ".join(f"{k} {v:.3g}" for k, v in s["final"].items())
            first = s.get("first_success_trial")
            when = f" (success test first passed after {first})" if first else ""
            print(f"  {ln:18s} {s['status']:11s} {s['trials']:5d} trials{when}  {weights}{extra}")
    elif name == "fig9":
        for key, c in summary["cases"].items():
            end = ("balanced for the whole run" if c["balanced"] else
                   f"fails at t = {c['fail_time_s']:.2f} s (theta {c['fail_theta_deg']:.1f} deg, x {c['fail_x_m']:.2f} m)")
            print(f"  {key:15s} F(0) = {c['initial_force_N']:7.2f} N  {end}")
    elif name == "fig13":
        g = summary["geometry"]
        print(f"  arena {g['arena_size_m']} m, start {g['start_m']}, goal {g['goal_m']} (bearing "
              f"{g['goal_bearing_from_start_deg']:.0f} deg), blue {g['blue_m']} (bearing "
              f"{g['blue_bearing_from_start_deg']:.0f} deg), reward radius {g['reward_radius_m']:.2f} m")
    else:
        print(json.dumps({k: v for k, v in summary.items() if k != "provenance"}, indent=1)[:3000])


def _connect(args):
    """--dask: connect the engine's sweeps to Dask (a ConfigError when it cannot)."""
    if getattr(args, "dask", None) is None:
        return
    from .engine.sweep import use_dask
    try:
        use_dask(args.dask)
    except ImportError:
        raise ConfigError("--dask needs dask and distributed (pip install 'dual_learner[dask]')") from None
    except (OSError, ValueError, TimeoutError) as exc:
        raise ConfigError(f"--dask {args.dask}: {' '.join(str(exc).split())}") from None


def _sweep(args):
    from . import sweep_file
    try:
        sw = sweep_file.load(args.sweep_file, preset_paths)
        _connect(args)
    except (ConfigError, ValueError) as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    summary = sweep_file.run(sw, args.out, threads=args.threads)
    where = f" x {len(sw.inits)} points" if sw.inits is not None else ""
    print(f"== sweep: {len(sw.variants)} variants x {len(sw.learners)} learners{where} x {sw.runs} runs")
    print(sweep_file.table(sw, summary), end="")
    print(f"wrote {args.out}/runs.parquet, summary.json, table.md and sweep.png in {time.monotonic() - t0:.0f} s")
    return 0


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        if args.out is not None:
            check_out(args.out)
        check_dask(getattr(args, "dask", None))
        only = None
        if args.cmd == "paper" and args.only is not None:
            from .paper import parse_only
            only = parse_only(args.only)
    except ConfigError as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    if args.cmd == "report":
        return _report(args)  # reads results only: no kernels, no numba
    import signal
    try:
        # Ctrl-C from here on says what is kept (a `paper` experiment's process starts without it).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        from .notice import compile_notice
        with compile_notice():
            if args.cmd == "paper":
                return _paper(args, only)
            if args.cmd == "rerun":
                return _rerun(args)
            return _sweep(args) if args.cmd == "sweep" else _figure(args)
    except KeyboardInterrupt:
        _interrupted(args.out, _close_dask)
    finally:
        _close_dask()


def _close_dask():
    sweep = sys.modules.get("dual_learner.engine.sweep")  # not imported: no client to close
    if sweep is not None:
        sweep.close_dask()


def _paper(args, only):
    from . import paper
    t0 = time.monotonic()
    rows, times = paper.run(args.out, args.scale, only, args.threads, args.dask)
    ran = {k: v for k, v in times.items() if v is not None}
    print(f"== paper ({args.scale}): " + ", ".join(f"{k} {v:.0f} s" for k, v in ran.items()))
    verdicts = [r[5] for r in rows]
    from .report import VERDICTS
    print("  " + ", ".join(f"{verdicts.count(v)} {v}" for v in VERDICTS) + f"; the experiments {sum(ran.values()):.0f} s, in all "
          f"{time.monotonic() - t0:.0f} s")
    print(f"wrote {args.out}/report.md and report.html")
    return 0


def _rerun(args):
    from . import paper
    try:
        diffs = paper.rerun(args.folder)
    except ConfigError as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    if not diffs:
        print(f"equal: {args.folder} is what its params.yaml and its command give")
        return 0
    print(f"different: {len(diffs)} entries of {args.folder}/summary.json")
    for where, a, b in diffs[:50]:
        print(f"  {where}: {a!r} there, {b!r} now")
    return 1


def _report(args):
    from .report import blocks_in, update_doc
    if not os.path.isfile(args.doc):
        print(f"dual-learner: error: {args.doc}: no such file", file=sys.stderr)
        return 2
    try:
        stale = update_doc(args.doc, check=args.check)
    except (ValueError, OSError, KeyError) as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    n = len(blocks_in(args.doc))
    for spec, old, new in stale:
        changed = sum(a != b for a, b in zip(old, new)) + abs(len(old) - len(new))
        print(f"  {spec}: {changed} lines {'differ' if args.check else 'rewritten'}")
    print(f"{args.doc}: {n} generated blocks, {len(stale)} {'differ' if args.check else 'rewritten'}")
    return 1 if (stale and args.check) else 0


def _interrupted(out, close_dask):
    """Ctrl-C: one line, what is kept, exit 130 at once (a running chunk is not waited for; every
    kept chunk was written whole)."""
    import glob
    import logging
    import signal
    import threading

    import numpy as np
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C while this is said
    logging.getLogger("distributed").setLevel(logging.CRITICAL)  # its warnings about the closing client
    closing = threading.Thread(target=close_dask, daemon=True)
    closing.start()
    closing.join(10.0)
    chunks = os.path.join(out or ".", "chunks")
    kept = 0
    for path in glob.glob(os.path.join(chunks, "*", "*.npz")):
        try:
            with np.load(path) as z:
                kept += len(z["status"])
        except (OSError, ValueError, KeyError):
            pass
    done = glob.glob(os.path.join(out or ".", "*", "done.json"))  # `paper`: its finished experiments
    sys.stdout.flush()
    if done:
        msg = f"interrupted: {len(done)} finished experiments kept in {out}; rerun the same command to resume"
    elif os.path.isdir(chunks):
        msg = f"interrupted: {kept} runs kept in {chunks}; rerun the same command to resume"
    else:
        msg = "interrupted: nothing kept (this experiment keeps no chunks; rerun it)"
    print("\n" + msg, file=sys.stderr, flush=True)
    os._exit(130)


def _figure(args):
    try:
        cfg = config_mod.load(presets_paths(args.config or [args.default_config]))
        task = cfg["mixer"]["task"]
        if args.max_trials:
            cfg = cfg.with_overrides({f"{config_mod.sim_section(cfg)}.max_trials": args.max_trials})
        if getattr(args, "combination", None):
            cfg = cfg.with_overrides({"/**.combination": args.combination})
        wanted = "robot" if args.cmd in ROBOT_CMDS else "cartpole"
        if task != wanted:
            raise ConfigError(f"{cfg.source}: /**.task is {task!r}, but {args.cmd} is a {wanted} experiment")
        if args.cmd in ("fig6", "demo"):
            tasks.get("cartpole").load("experiments").grid_axes(*args.grid)
        from .params import pack
        pack(cfg, cartpole=task == "cartpole")
        _connect(args)
    except (ConfigError, ValueError) as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    ex = tasks.get("cartpole").load("experiments")
    t0 = time.monotonic()
    out = args.out
    if args.cmd == "fig6":
        _print_summary("fig6", ex.fig6(cfg, out, *args.grid, runs=args.runs, threads=args.threads,
                                       learners=tuple(args.learners)))
    elif args.cmd == "fig7":
        _print_summary("fig7", ex.fig7(cfg, out, runs=args.runs, threads=args.threads))
    elif args.cmd == "fig8":
        _print_summary("fig8", ex.fig8(cfg, out, run=args.run))
    elif args.cmd == "fig9":
        _print_summary("fig9", ex.fig9_11(cfg, out))
    elif args.cmd == "fig12":
        _print_summary("fig12", ex.fig12(cfg, out, delay=args.delay, run=args.run))
    elif args.cmd in ROBOT_CMDS:
        rx = tasks.get("robot").load("experiments")
        if args.cmd == "fig13":
            _print_summary("fig13", rx.fig13(cfg, out))
        elif args.cmd == "fig14":
            _print_summary("fig14", rx.fig14(cfg, out, runs=args.runs, threads=args.threads,
                                             learners=tuple(args.learners)))
        else:
            run = args.run if args.run is not None else rx.first_successful_run(cfg)
            summary, runs = rx.fig15(cfg, out, run=run)
            _print_summary("fig15", summary)
            _print_summary("fig17_20", rx.fig17_20(cfg, out, run=run, n_headings=args.headings,
                                                   recorded=runs["combined"]))
    elif args.cmd == "demo":
        _print_summary("demo-fig6", ex.fig6(cfg, os.path.join(out, "fig6"), *args.grid, runs=args.runs,
                                            threads=args.threads))
        _print_summary("demo-fig7", ex.fig7(cfg, os.path.join(out, "fig7"), runs=25, threads=args.threads))
    print(f"wrote {out} in {time.monotonic() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
