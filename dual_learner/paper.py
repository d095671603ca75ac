"""`dual-learner paper --out DIR`: every experiment of the paper (Figs. 6-20) with the presets the
report uses, each into DIR/<name> as its own subcommand would write it (in a process of its own),
then DIR/report.md and DIR/report.html (dual_learner/report.py). `--scale paper` runs the paper's grids and run counts,
`--scale quick` a few minutes' worth; `--only` picks experiments. A rerun keeps what is done (an
experiment whose folder holds its summary for the same arguments) and resumes the rest from their
kept chunks. `dual-learner rerun DIR` recomputes a results folder from its params.yaml and its
command and says whether it is the same."""
import contextlib
import json
import os
import shlex
import signal
import subprocess
import sys
import tempfile
import time

from .notice import REPORT_ENV
from .paper_experiments import EXPERIMENTS, SCALES  # noqa: F401  (re-exported)


def parse_only(text):
    names = [n.strip() for n in text.split(",") if n.strip()]
    bad = [n for n in names if n not in EXPERIMENTS]
    if bad or not names:
        from .config import ConfigError
        raise ConfigError(f"--only {text}: {', '.join(bad) or 'nothing'} is not an experiment (the experiments: "
                          f"{', '.join(EXPERIMENTS)})")
    return names


def command(name, scale, threads=None, dask=None):
    _, args, extra, _, _ = EXPERIMENTS[name]
    out = list(args) + list(extra.get(scale, []))
    if threads and args[0] not in ("fig13", "fig9"):
        out += ["--threads", str(threads)]
    if dask and args[0] in ("fig6", "fig7", "fig14"):
        out += ["--dask", dask]
    return out


# An experiment's process. It starts with Ctrl-C ignored (so that no traceback comes from its
# start-up), leaves quietly on one while it imports, and from cli.main's work on says what is kept.
# Its provenance names its own command (`dual-learner fig6 ...`).
CHILD = """import os, signal, sys
signal.signal(signal.SIGINT, lambda *_: os._exit(130))
from dual_learner import cli
sys.argv[0] = "dual-learner"
sys.exit(cli.main(sys.argv[1:]))
"""


def _ignore_sigint():
    # In the child, before exec: Ctrl-C ignored first, then let through (_child held it back).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def _child(argv, env=None):
    """One experiment in its own process: what a process keeps of its compilations and results
    does not add up over seventeen experiments (the peak memory is the largest one's), and the
    experiments before a crash stay done."""
    # Ctrl-C is held back while the child is made: one that came between the fork and `p` would
    # leave this process without the child's handle, and the child (which starts with Ctrl-C
    # ignored) running on unseen; in the forked child it was a traceback from threading's
    # _after_fork.
    # The mask holds it back from this thread only: a process-directed Ctrl-C is delivered to any
    # other thread that does not block it (one started before, such as the background compile's),
    # and Python then raises it in this thread, inside Popen. So it is also only noted meanwhile.
    noted = []
    handler = signal.signal(signal.SIGINT, lambda *_: noted.append(True))
    held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        p = subprocess.Popen([sys.executable, "-c", CHILD, *argv], preexec_fn=_ignore_sigint,
                             env={**os.environ, **(env or {})})
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)  # a Ctrl-C held back is noted here
        signal.signal(signal.SIGINT, handler)
    try:
        if noted:
            raise KeyboardInterrupt
        return p.wait()
    except KeyboardInterrupt:
        # The child may have had the same Ctrl-C (a terminal's reaches the group), or have ignored
        # it while starting: say it again until it has said what it keeps and left, first after a
        # moment (a second one at once could land inside its threads' locks as it left).
        deadline = time.monotonic() + 30
        while p.poll() is None and time.monotonic() < deadline:
            try:
                p.wait(timeout=0.5)
            except subprocess.TimeoutExpired:
                p.send_signal(signal.SIGINT)
        if p.poll() is None:
            p.kill()
        raise


def _kept(out, name, args):
    """Whether out/name holds a finished run of these arguments."""
    marker = os.path.join(out, name, "done.json")
    if os.path.exists(marker) and os.path.exists(os.path.join(out, name, "summary.json")):
        with open(marker) as f:
            return json.load(f).get("args") == args
    return False


def run(out, scale="quick", only=None, threads=None, dask=None, stream=sys.stderr):
    """Every (or every `only`) experiment, then the report. Returns (rows, times {name: s})."""
    from . import warm
    from .io import atomic_json
    from .report import generate
    names = list(only or EXPERIMENTS)
    weights = {n: EXPERIMENTS[n][4][scale] for n in names}
    os.makedirs(out, exist_ok=True)
    times, t0 = {}, time.monotonic()
    done_w, compiled = 0.0, 0.0
    commands = {n: command(n, scale, threads, dask) for n in names}
    todo = [n for n in names if not _kept(out, n, commands[n])]
    # The later experiments' kernels compiled beside the first one's work (from a cold cache only).
    background = warm.start(warm.needed(todo))
    try:
        for k, name in enumerate(names, 1):
            args = commands[name]
            folder = os.path.join(out, name)
            if name not in todo:
                print(f"[{k}/{len(names)}] {name}: kept from an earlier run", file=stream, flush=True)
                times[name] = None
                weights.pop(name)
                continue
            el = time.monotonic() - t0 - compiled  # the experiments' work, their compilation left out
            left = sum(weights[n] for n in names[k - 1:] if n in weights)
            est = (f", about {el / done_w * left / 60:.0f} min left (and any compilation of kernels not yet "
                   "cached)" if done_w else "")
            print(f"[{k}/{len(names)}] {name}: dual-learner {' '.join(args)}{est}", file=stream, flush=True)
            s = time.monotonic()
            argv = args + ["--out", folder]
            report = os.path.join(out, f".{name}.compile_s")
            with contextlib.suppress(FileNotFoundError):
                os.remove(report)
            code = _child(argv, {REPORT_ENV: report})
            if code != 0:
                raise RuntimeError(f"{name}: dual-learner {' '.join(argv)} exited with {code}")
            times[name] = round(time.monotonic() - s, 1)
            try:
                with open(report) as f:
                    c = float(f.read())
                os.remove(report)
            except (OSError, ValueError):
                c = 0.0
            compiled += c
            done_w += weights[name]
            atomic_json(os.path.join(folder, "done.json"),
                        {"args": args, "seconds": times[name], "compile_seconds": round(c, 1)})
            print(f"    {name} took {times[name]:.0f} s" + (f", {c:.0f} s of it compiling" if c >= 1 else ""),
                  file=stream, flush=True)
    finally:
        warm.stop(background)
    rows = generate(out, [(n, EXPERIMENTS[n][0], EXPERIMENTS[n][3]) for n in names], scale)
    return rows, times


# -- rerun --------------------------------------------------------------------------------------
IGNORED = {"provenance", "wall_time_s", "core_s", "elapsed_s", "resumed_runs"}


def _strip(doc):
    if isinstance(doc, dict):
        return {k: _strip(v) for k, v in doc.items() if k not in IGNORED}
    if isinstance(doc, list):
        return [_strip(v) for v in doc]
    return doc


def differences(a, b, where=""):
    """Where two summaries differ (their timings and provenance aside): [(path, a's, b's)]."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += differences(a.get(k, "<missing>"), b.get(k, "<missing>"), f"{where}.{k}" if where else k)
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, f"{where}.{i}")]
    same = a == b or (isinstance(a, float) and isinstance(b, float) and a != a and b != b)  # NaN == NaN here
    return [] if same else [(where, a, b)]


def rerun(folder, stream=sys.stdout):
    """Recompute `folder` from its params.yaml and its command into a temporary folder; returns the
    differences of the two summaries (none: equal)."""
    from .config import ConfigError
    path = os.path.join(folder, "summary.json")
    try:
        with open(path) as f:
            before = json.load(f)
    except OSError as exc:
        raise ConfigError(f"{folder}: no summary.json ({exc.strerror})") from None
    prov = before.get("provenance")
    if not prov or not prov.get("command"):
        raise ConfigError(f"{path}: no provenance: this folder was not made by this version of dual-learner")
    words = shlex.split(prov["command"])[1:]
    params = os.path.join(folder, "params.yaml")
    args, i = [], 0
    with tempfile.TemporaryDirectory(prefix="dual_learner_rerun_") as tmp:
        while i < len(words):
            w = words[i]
            if w in ("--config", "--out", "--dask") and i + 1 < len(words):
                if w == "--config" and "--config" not in args and words[0] != "sweep":
                    args += ["--config", params]
                elif w == "--out":
                    args += ["--out", tmp]
                i += 2
                continue
            args.append(w)
            i += 1
        if "--out" not in args:
            args += ["--out", tmp]
        if words[0] != "sweep" and "--config" not in args:
            args += ["--config", params]
        print(f"rerun: dual-learner {' '.join(args)}", file=stream, flush=True)
        code = _child(args)
        if code != 0:
            raise RuntimeError(f"the rerun exited with {code}")
        with open(os.path.join(tmp, "summary.json")) as f:
            after = json.load(f)
    return differences(_strip(before), _strip(after))
