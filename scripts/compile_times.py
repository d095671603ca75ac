"""Where a cold machine's first `dual-learner paper --scale quick` spends its compilation: every
experiment of it run in one process on an empty numba cache (a temporary NUMBA_CACHE_DIR), each
numba compilation timed as numba reports it (its "numba:compile" events), per kernel and per
specialisation (argument types, the literal shape code). Prints, per experiment, the wall time
and the seconds spent compiling, then the kernels by their compile seconds (inclusive of what
they inline, exclusive of nested compilations of other dispatchers), and writes all events to
--json. Usage: python scripts/compile_times.py [--only fig6,fig14] [--json FILE]."""
import argparse
import json
import os
import sys
import tempfile
import threading
import time


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--only", default=None, help="comma-separated experiments (default: every one)")
    ap.add_argument("--json", default=None, help="write the events here")
    ap.add_argument("--cache", default=None, help="numba cache folder (default: a new, empty one)")
    args = ap.parse_args(argv)
    os.environ["NUMBA_CACHE_DIR"] = args.cache or tempfile.mkdtemp(prefix="dl_numba_cold_")
    from numba.core import event

    from dual_learner import cli
    from dual_learner.paper import EXPERIMENTS, command

    lock, stack, events = threading.Lock(), {}, []
    current = {"exp": None}

    class Listener(event.Listener):
        def on_start(self, ev):
            with lock:
                stack.setdefault(threading.get_ident(), []).append([time.perf_counter(), 0.0])

        def on_end(self, ev):
            now = time.perf_counter()
            with lock:
                st = stack[threading.get_ident()]
                t0, nested = st.pop()
                dt = now - t0
                if st:
                    st[-1][1] += dt  # the caller's own time leaves this one out
                d = ev.data or {}
                disp = d.get("dispatcher")
                name = getattr(getattr(disp, "py_func", None), "__qualname__", str(disp))
                mod = getattr(getattr(disp, "py_func", None), "__module__", "")
                events.append({"experiment": current["exp"], "kernel": f"{mod}.{name}", "args": str(d.get("args")),
                               "seconds": dt, "own_seconds": dt - nested, "depth": len(st)})
    listener = Listener()
    event.register("numba:compile", listener)
    names = args.only.split(",") if args.only else list(EXPERIMENTS)
    walls = {}
    with tempfile.TemporaryDirectory() as out:
        for name in names:
            current["exp"] = name
            t = time.perf_counter()
            code = cli.main(command(name, "quick") + ["--out", os.path.join(out, name)])
            walls[name] = time.perf_counter() - t
            comp = sum(e["seconds"] for e in events if e["experiment"] == name and e["depth"] == 0)
            print(f"{name}: {walls[name]:.1f} s, {comp:.1f} s of it compiling (exit {code})", file=sys.stderr, flush=True)
    event.unregister("numba:compile", listener)
    total = sum(e["seconds"] for e in events if e["depth"] == 0)
    print(f"\nall: {sum(walls.values()):.1f} s, {total:.1f} s compiling, {len(events)} compilations")
    by = {}
    for e in events:
        k = by.setdefault(e["kernel"], {"own": 0.0, "n": 0, "sigs": set()})
        k["own"] += e["own_seconds"]
        k["n"] += 1
        k["sigs"].add(e["args"])
    print("\nkernel | own compile s | compilations | specialisations")
    for kname, k in sorted(by.items(), key=lambda kv: -kv[1]["own"]):
        if k["own"] >= 0.5:
            print(f"{kname} | {k['own']:.1f} | {k['n']} | {len(k['sigs'])}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"walls": walls, "events": events}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
