"""`dual-learner`: one subcommand per experiment of the paper, each reading an experiment file."""
import argparse
import os
import sys
import time

from . import config as config_mod
from . import tasks
from .commands import dask_option, positive
from .config import ConfigError

# The presets live in presets.py (below the command line: the comparison and the Gymnasium face
# resolve them too); their names stay importable from here.
from .presets import OVERLAYS, PRESETS_DIR, preset_names, preset_path, preset_paths, presets_paths  # noqa: F401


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


def task_commands():
    """{name: (task, Command)} of every registered task's subcommands (its commands module)."""
    out = {}
    for t in tasks.every():
        if t.commands:
            for c in t.load("commands").COMMANDS:
                if c.name in out or c.name in GENERIC:
                    raise SystemExit(f"dual-learner: task {t.name!r}: the subcommand {c.name!r} is taken")
                out[c.name] = (t, c)
    return out


# The subcommands of no task.
GENERIC = ("sweep", "paper", "rerun", "report", "compare")


def build_parser():
    p = argparse.ArgumentParser(prog="dual-learner", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    for t, c in task_commands().values():
        s = sub.add_parser(c.name, help=c.help)
        s.add_argument("--config", action="append", default=None,
                       help=f"experiment YAML file or preset name (default: {c.preset}); given again, each later "
                            "file overlays the ones before (as several ROS 2 --params-file)")
        s.set_defaults(default_config=c.preset)
        s.add_argument("--out", default=c.out, help=f"output folder (default: {c.out})")
        s.add_argument("--threads", type=positive, default=None, help="worker threads (default: all cores)")
        s.add_argument("--max-trials", type=positive, default=None, help=f"override {t.section}.max_trials")
        if c.options:
            c.options(s)
    s = sub.add_parser("sweep", help="learning runs over the product of parameters' values, one Parquet row a run "
                                     "(dual_learner/sweep_file.py describes the file)")
    s.add_argument("sweep_file", help="the sweep YAML file")
    s.add_argument("--out", default="results/sweep", help="output folder (default: results/sweep)")
    s.add_argument("--threads", type=positive, default=None, help="worker threads (default: all cores)")
    dask_option(s)

    s = sub.add_parser("paper", help="every experiment of the paper, then DIR/report.md and report.html "
                                     "(dual_learner/paper.py)")
    s.add_argument("--out", default="results/paper", help="output folder (default: results/paper)")
    s.add_argument("--scale", choices=("quick", "paper"), default="quick",
                   help="the paper's grids and run counts, or a few minutes' worth (default: quick)")
    s.add_argument("--only", default=None, metavar="NAME,NAME",
                   help="these experiments only (dual_learner/paper_experiments.py's EXPERIMENTS: fig6, fig7, fig7_paper_range15, "
                        "fig7_authors_code, fig8..., fig9..., fig12, fig13, fig14, fig14_robot, fig14_group_code, fig15, "
                        "fig15_robot)")
    s.add_argument("--threads", type=positive, default=None, help="worker threads (default: all cores)")
    dask_option(s)
    s = sub.add_parser("rerun", help="recompute a results folder from its params.yaml and command; equal, or "
                                     "every difference")
    s.add_argument("folder", help="a results folder (with summary.json and params.yaml)")
    s.set_defaults(out=None)
    s = sub.add_parser("report", help="rewrite the generated tables of a markdown file (docs/REPORT.md) from the "
                                      "results they quote, or with --check list those that differ")
    s.add_argument("doc", help="the markdown file with <!-- generated: KIND FOLDER --> blocks")
    s.add_argument("--check", action="store_true", help="change nothing; exit 1 if a block differs")
    s.set_defaults(out=None)
    s = sub.add_parser("compare", help="our three learners against PPO and SAC (sbx) on the same plants, starts, "
                                       "success rule and step budget (dual_learner/compare.py)")
    s.add_argument("--out", default="results/compare", help="output folder (default: results/compare)")
    s.add_argument("--plants", default="cartpole_fig7a,cartpole_fig7b,cartpole_fig8,inverted_pendulum,"
                                       "inverted_double_pendulum", help="plants, comma-separated (default: all)")
    s.add_argument("--learners", default="combined,actor_critic,ico,ppo,sac",
                   help="learners, comma-separated (default: all; ppo and sac need the compare extra)")
    s.add_argument("--seeds", type=positive, default=10, help="seeds 0..N-1 per learner and plant (default 10)")
    s.add_argument("--budget", type=positive, default=20000,
                   help="environment steps per run at most (default 20000)")
    s.add_argument("--jobs", type=positive, default=1, help="runs side by side, one core each (default 1)")

    return p


def _connect(args):
    """--dask: connect the engine's sweeps to Dask (a ConfigError when it cannot)."""
    if getattr(args, "dask", None) is None:
        return
    from .engine.jobs import use_dask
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
    if args.cmd == "compare":
        from . import compare
        return compare.main(args, sys.argv[1:] if argv is None else argv)
    import signal
    try:
        # Ctrl-C from here on says what is kept (a `paper` experiment's process starts without it).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        # The command's modules are imported with Ctrl-C held back (it comes once they are): one
        # inside numpy's import left it half loaded (importing it again, to count what is kept,
        # failed), one inside importlib's locks was "Exception ignored" and lost.
        held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            import numpy  # noqa: F401
            from numba.core import event  # noqa: F401
            if args.cmd not in GENERIC:
                task_commands()[args.cmd][0].load("experiments")
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
        from .notice import compile_notice
        with compile_notice():
            if args.cmd == "paper":
                return _paper(args, only)
            if args.cmd == "rerun":
                return _rerun(args)
            return _sweep(args) if args.cmd == "sweep" else _task_command(args)
    except KeyboardInterrupt:
        # First: a second Ctrl-C (`paper` passes a terminal's on to its experiment, a user presses
        # twice) can come while this says what is kept.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        _interrupted(args.out, _close_dask)
    finally:
        _close_dask()


def _close_dask():
    sweep = sys.modules.get("dual_learner.engine.jobs")  # not imported: no client to close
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
    import threading

    import numpy as np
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


def _task_command(args):
    """A task's subcommand (its commands module): the file read and checked, then run, each summary
    printed by the task's show."""
    t, c = task_commands()[args.cmd]
    try:
        cfg = config_mod.load(presets_paths(args.config or [args.default_config]))
        task = cfg["mixer"]["task"]
        if args.max_trials:
            cfg = cfg.with_overrides({f"{config_mod.sim_section(cfg)}.max_trials": args.max_trials})
        if getattr(args, "combination", None):
            cfg = cfg.with_overrides({"/**.combination": args.combination})
        if task != t.name:
            raise ConfigError(f"{cfg.source}: /**.task is {task!r}, but {args.cmd} is a {t.name} experiment")
        from .packing import pack
        pack(cfg)
        if c.check:
            c.check(cfg, args)
        _connect(args)
    except (ConfigError, ValueError) as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    show = t.load("commands").show
    for name, summary in c.run(cfg, args):
        show(name, summary)
    print(f"wrote {args.out} in {time.monotonic() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
