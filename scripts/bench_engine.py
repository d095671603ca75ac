"""Engine speed and memory (not a test): combined-learner cart-pole steps per second per core
(the engine's default four-lane kernel, and beside it the one-run-at-a-time kernel), a
plain-numpy version of the same step and Gymnasium's CartPole-v1 env.step (if installed), all
measured in this one process; and the peak memory of a full-scale Fig. 6 sweep (25 x 49 grid x
25 runs x 3 learners; trials shortened, which leaves the memory unchanged)."""
import argparse
import math
import os
import resource
import sys
import time

import numpy as np
from numba import njit

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner import config  # noqa: E402
from dual_learner.tasks.cartpole import dynamics as cp  # noqa: E402
from dual_learner.tasks.cartpole.batch import run_batch, warm_up  # noqa: E402
from dual_learner.tasks.cartpole.experiments import FIG6_CHUNK  # noqa: E402
from dual_learner.tasks.double_pole import dynamics as dp  # noqa: E402


def engine_rate(cfg, runs=16, static_shape=True, kernel="auto"):
    """Single-thread steps/s of the compiled kernel on full learning runs, one chunk (kernel
    "scalar": one run at a time; static_shape=False: that kernel reading the critic grid's shape
    at run time). Idle lanes at the end of the batch count against the four-lane kernel."""
    kw = dict(threads=1, progress=False, static_shape=static_shape, kernel=kernel, chunk=runs)
    r = run_batch(cfg, [(1.0, -1.0)] * runs, np.arange(runs), **kw)
    t = time.perf_counter()
    r = run_batch(cfg, [(1.0, -1.0)] * runs, np.arange(runs), **kw)
    return r["steps"].sum() / (time.perf_counter() - t)


@njit(cache=True)
def _cart_loop(n, pl):
    """n steps of the cart-pole's plant alone (its `step`, as the kernels call it)."""
    s = (0.0, 0.0, 0.01, 0.0)
    for i in range(n):
        x, xd, th, thd, _, _, _ = cp.step(s[0], s[1], s[2], s[3], 0.001 * (i % 7), pl, True)
        s = (x, xd, th, thd)
    return s[0]


@njit(cache=True)
def _double_loop(n, pl):
    """n steps of the double pole's plant alone."""
    s = (0.0, 0.0, 0.01, 0.0, -0.01, 0.0)
    for i in range(n):
        s, _, _, _ = dp.step(s, 0.001 * (i % 7), pl)
    return s[0]


def double_pole_rates(cart_cfg, runs=16, steps=200_000):
    """The double pole against the cart-pole, one thread, in this process: the combined learner's
    learning runs (the cart-pole's one-run-at-a-time kernel, as the double pole has no lanes; its
    critic has 3^6 = 729 bases against the cart-pole's 162) and each plant's RK4 step alone."""
    from dual_learner.presets import preset_paths
    from dual_learner.tasks.double_pole.batch import run_batch as dp_batch
    dcfg = config.load(preset_paths("double_pole"))

    def learning():
        kw = dict(threads=1, progress=False, chunk=runs)
        dp_batch(dcfg, [(0.0, 2.0, 0.0)] * runs, np.arange(runs), **kw)
        t = time.perf_counter()
        r = dp_batch(dcfg, [(0.0, 2.0, 0.0)] * runs, np.arange(runs), **kw)
        return r["steps"].sum() / (time.perf_counter() - t)

    cpl, dpl = cp.plant_params(cp.pack_plant(cart_cfg)), dp.plant_params(dp.pack_plant(dcfg))

    def plant(loop, pl):
        loop(10, pl)
        t = time.perf_counter()
        loop(steps, pl)
        return steps / (time.perf_counter() - t)
    # Each pair measured alternately, twice, so that a drift of the machine's speed cancels.
    pairs = [(engine_rate(cart_cfg, runs, kernel="scalar"), learning(), plant(_cart_loop, cpl), plant(_double_loop, dpl))
             for _ in range(2)]
    return [float(np.mean([p[k] for p in pairs])) for k in range(4)]


def numpy_rate(cfg, steps=20000):
    """The same combined step (RK4, ICO, actor, 162-basis critic, TD) in plain numpy, one run."""
    from dual_learner.config import critic_grid
    g = critic_grid(cfg)
    C, S = g.dense()
    rng = np.random.default_rng(0)
    rng_half = np.array(cfg["cartpole_sim"]["input_range"])
    rho, w, v = np.zeros(4), np.zeros(4), np.zeros(g.M)

    def acc(s, F):
        x, xd, th, thd = s
        sn, cs = np.sin(th), np.cos(th)
        thdd = (9.8 * sn + cs * ((-F - 0.05 * thd ** 2 * sn + 5e-4 * np.sign(xd)) / 1.1) - 2e-6 * thd / 0.05) / (
            0.5 * (4 / 3 - 0.1 * cs ** 2 / 1.1))
        xdd = (F + 0.05 * (thd ** 2 * sn - thdd * cs) - 5e-4 * np.sign(xd)) / 1.1
        return np.array([xd, xdd, thd, thdd])

    def feats(s):
        a = np.exp(-np.sum(((s - C) / S) ** 2, axis=1))
        return a / a.sum()

    s = np.array([1.0, 0.0, math.radians(-1.0), 0.0])
    y = feats(s)
    V = v @ y
    x0 = 0.0
    t = time.perf_counter()
    for _ in range(steps):
        z = np.clip(s / rng_half, -1, 1)
        eps = 5.0 * rng.standard_normal() * min(1.0, max(0.0, -V))
        F = 10 * 0.5 * (x0 + rho @ z + eps + w @ s)
        k1 = acc(s, F)
        k2 = acc(s + 0.005 * k1, F)
        k3 = acc(s + 0.005 * k2, F)
        k4 = acc(s + 0.01 * k3, F)
        s2 = s + 0.01 / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        fail = abs(s2[0]) > 2.4 or abs(s2[2]) > math.radians(12)
        y2 = feats(s2)
        V2 = v @ y2
        delta = (-1.0 - V) if fail else 0.95 * V2 - V
        w += 0.5 * delta * eps * s
        v += 0.5 * delta * y
        x1 = 1.0 if (s2[0] < -2.35 or s2[2] > math.radians(11.5)) else (
            -1.0 if (s2[0] > 2.35 or s2[2] < -math.radians(11.5)) else 0.0)
        if abs(x1) > abs(x0):
            rho += 0.1 * z * (x1 - x0)
        x0 = x1
        s, y, V = (np.array([1.0, 0.0, math.radians(-1.0), 0.0]), y, v @ y) if fail else (s2, y2, v @ y2)
    return steps / (time.perf_counter() - t)


def gym_rate(steps=100000):
    try:
        import gymnasium as gym
    except ImportError:
        return None
    env = gym.make("CartPole-v1").unwrapped
    env.reset(seed=0)
    t = time.perf_counter()
    for i in range(steps):
        _, _, term, _, _ = env.step(i & 1)
        if term:
            env.reset()
    return steps / (time.perf_counter() - t)


def sweep_rate(cfg, threads, chunk=25, n_theta=13, n_x=25, runs=2):
    """A real sweep, as fig6 runs one: the combined learner over the Fig. 6 grid (13 x 25 points x 2
    runs by default), whole learning runs, chunks of `chunk` runs. Returns (steps/s summed over the
    threads, lanes busy, threads' utilisation)."""
    from dual_learner.engine.jobs import LAST_SWEEP
    from dual_learner.tasks.cartpole import batch
    from dual_learner.tasks.cartpole.experiments import grid_axes
    from dual_learner.tasks.common import learner_cfg
    thetas, xs = grid_axes(n_theta, n_x)
    T, X = np.meshgrid(thetas, xs, indexing="ij")
    inits = np.repeat(np.column_stack([X.ravel(), T.ravel()]), runs, axis=0)
    before = batch.LANES_BUSY.copy()
    t = time.perf_counter()
    r = run_batch(learner_cfg(cfg, "combined"), inits, np.arange(len(inits)), threads=threads, chunk=chunk,
                  progress=False)
    el = time.perf_counter() - t
    busy = batch.LANES_BUSY - before
    last = LAST_SWEEP
    return r["steps"].sum() / el, busy[0] / busy[1], last["busy_s"] / (last["threads"] * last["elapsed_s"])


def fig6_steps():
    """Steps of the paper-scale Fig. 6 with the paper preset, from its committed summary."""
    import json
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "results", "paper", "fig6",
                        "summary.json")
    with open(path) as f:
        return sum(v["total_steps"] for v in json.load(f)["learners"].values())


# Floating-point operations of one combined step, counted from the code (sin, cos, exp and log as
# the operations of their polynomials): RK4 4 x (accelerations 25 + sin and cos 40) + 20; the
# scaled inputs 16; the critic's 15 exponentials 15 x (3 + 15) and Z 18; its factors 36; V
# 162 x 2 + 36; its update 162 x 2 + the overlap 30; TD error, actor, ICO, mixer and the
# noise's log and cos 80.
FLOPS_PER_STEP = 4 * (25 + 40) + 20 + 16 + 15 * 18 + 18 + 36 + 162 * 2 + 36 + 162 * 2 + 30 + 80


def core_peak():
    """(GHz, double-precision flops per cycle) of one core: 2 FMA units x 8 doubles x 2 with
    AVX-512 (avx512f), x 4 doubles with AVX2, else 2 x 2 x 2."""
    ghz, flags = None, ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("cpu MHz") and ghz is None:
                    ghz = float(line.split(":")[1]) / 1000.0
                elif line.startswith("flags") and not flags:
                    flags = line
    except OSError:
        pass
    width = 8 if " avx512f" in flags else (4 if " avx2" in flags else 2)
    return ghz, 2 * width * 2


def sweep_peak_memory(cfg, threads):
    """Peak RSS of a sweep of the full Fig. 6 size (3 x 30,625 runs), trials shortened."""
    from dual_learner.tasks.cartpole.experiments import grid_axes
    from dual_learner.tasks.common import learner_cfg
    short = cfg.with_overrides({"cartpole_sim.max_trial_steps": 50, "cartpole_sim.max_trials": 3})
    thetas, xs = grid_axes(25, 49)
    T, X = np.meshgrid(thetas, xs, indexing="ij")
    inits = np.repeat(np.column_stack([X.ravel(), T.ravel()]), 25, axis=0)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    for name in ("combined", "actor_critic", "ico"):
        run_batch(learner_cfg(short, name), inits, np.arange(len(inits)), threads=threads, chunk=25,
                  progress=False)
    return before, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--config", default=os.path.join(os.path.dirname(__file__), "..", "config", "paper.yaml"))
    ap.add_argument("--runs", type=int, default=16, help="learning runs per measurement (one chunk)")
    ap.add_argument("--engine-only", type=int, metavar="N", default=0,
                    help="print only the engine's rate, N times (to compare two checkouts run alternately)")
    args = ap.parse_args()
    cfg = config.load(args.config)
    warm_up()
    for _ in range(args.engine_only):
        print(f"engine, combined learner, 1 thread : {engine_rate(cfg, args.runs) / 1e6:8.3f} M steps/s per core; "
              f"one run at a time {engine_rate(cfg, args.runs, kernel='scalar') / 1e6:.3f}", flush=True)
    if args.engine_only:
        return
    eng = engine_rate(cfg, args.runs)
    one = engine_rate(cfg, args.runs, kernel="scalar")
    dyn = engine_rate(cfg, args.runs, static_shape=False)
    eng = 0.5 * (eng + engine_rate(cfg, args.runs))  # measured either side of the baselines
    one = 0.5 * (one + engine_rate(cfg, args.runs, kernel="scalar"))
    npy = numpy_rate(cfg)
    gym = gym_rate()
    print(f"engine, combined learner, 1 thread : {eng / 1e6:8.3f} M steps/s per core")
    print(f"one run at a time (scalar kernel)  : {one / 1e6:8.3f} M steps/s   four lanes / one = {eng / one:.2f}x")
    print(f"scalar, grid shape read at run time: {dyn / 1e6:8.3f} M steps/s   static / run-time shape = {one / dyn:.2f}x")
    print(f"plain numpy, same step, 1 run      : {npy / 1e6:8.4f} M steps/s   engine / numpy = {eng / npy:,.0f}x")
    if gym is None:
        print("gymnasium CartPole-v1 env.step     : not installed (pip install gymnasium)")
    else:
        print(f"gymnasium CartPole-v1 env.step only: {gym / 1e6:8.4f} M steps/s   engine / gym   = {eng / gym:,.1f}x")
    print(f"floor 1.5 M steps/s per core       : engine / floor = {eng / 1.5e6:.2f}")
    cart_run, dp_run, cart_plant, dp_plant = double_pole_rates(cfg, args.runs)
    print(f"double pole, combined, scalar      : {dp_run / 1e6:8.3f} M steps/s   / the cart-pole's scalar kernel "
          f"({cart_run / 1e6:.3f}) = {dp_run / cart_run:.2f}x")
    print(f"double pole's RK4 plant step alone : {dp_plant / 1e6:8.3f} M steps/s   / the cart-pole's ({cart_plant / 1e6:.2f})"
          f" = {dp_plant / cart_plant:.2f}x")
    before, peak = sweep_peak_memory(cfg, os.cpu_count())
    cores = os.cpu_count() or 1
    rates = {}
    # The 200-run chunks on a sweep with enough of them (19) that the threads stay busy to its end,
    # as on a paper-scale map (459 chunks); the 25-run chunks (one grid point's runs) on a smaller one.
    for chunk, (n_theta, n_x, runs) in ((25, (13, 25, 2)), (FIG6_CHUNK, (25, 49, 3))):
        for threads in sorted({1, cores}):
            rate, lanes, util = sweep_rate(cfg, threads, chunk, n_theta, n_x, runs)
            rates[chunk, threads] = rate
            print(f"sweep {n_theta}x{n_x}x{runs}, {threads} thread{'s' if threads > 1 else ' '}, {chunk:3d}-run chunks: "
                  f"{rate / 1e6:7.3f} M steps/s   lanes busy {100 * lanes:5.1f} %   threads busy {100 * util:5.1f} %")
    best = rates[FIG6_CHUNK, cores]
    print(f"goal, >= 16 M steps/s on a sweep   : {best / 1e6:8.3f} M steps/s on {cores} cores ({best / 16e6:.2f} of the goal)")
    steps = fig6_steps()
    print(f"goal, paper-scale Fig. 6 <= 600 s  : about {steps / best:.0f} s at this rate ({steps:.3g} steps;"
          " the actor-critic's and ICO's runs step faster than the combined learner's)")
    ghz, per_cycle = core_peak()
    if ghz:
        flops = ghz * 1e9 * per_cycle
        print(f"limit estimate                     : {FLOPS_PER_STEP} flops a combined step x {eng / 1e6:.2f} M steps/s"
              f" = {FLOPS_PER_STEP * eng / 1e9:.1f} GFLOP/s of a core's {flops / 1e9:.0f} ({ghz:.2f} GHz x {per_cycle}"
              f" flops/cycle): {100 * FLOPS_PER_STEP * eng / flops:.1f} % of peak")
    print(f"full-size Fig. 6 sweep peak RSS    : {peak:8.0f} MiB (before the sweep {before:.0f} MiB; limit 2048 MiB)")


if __name__ == "__main__":
    main()
