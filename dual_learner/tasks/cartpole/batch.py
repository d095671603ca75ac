"""The cart-pole's learning runs as the batch engine's Jobs: the four-lane kernel where it covers
the configuration, else the one-run-at-a-time kernel."""
import threading

import numpy as np

from ...engine.jobs import Chunk, Job, entry, interleaved, run_jobs
from ...packing import ZETA, pack
from ...simd.borrow import shape_code
from .dynamics import pack_plant
from .kernel import REC_COLS, Results, run_many
from .lane_kernel import eligible, run_lanes

KERNELS = ("auto", "lanes", "scalar")


def _kernel_for(pk, kernel, static_shape):
    """run_lanes where it covers the configuration (kernel "auto"), else run_many."""
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be one of {KERNELS}, not {kernel!r}")
    code = shape_code(pk.counts) if static_shape else 0
    covered = eligible(pk.P, pk.counts, code, pk.rho0)
    if kernel == "lanes" and not covered:
        raise ValueError("the four-lane kernel does not cover this configuration (see tasks.cartpole.lane_kernel)")
    return (run_lanes if covered and kernel != "scalar" else run_many), code


def _kernel_call(pk, C, fn, code, runs, inits, n_rec):
    n = len(runs)
    # bases: the critic's bases at each run's end (more where it adds them)
    out = Results(np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros((n, 8)),
                  np.zeros((n, n_rec, REC_COLS)), np.zeros((n, 2)), np.full(n, pk.M, np.int64))
    args = (pk.P, C, pk.grid, pk.reflexes, pk.seed, np.ascontiguousarray(runs, dtype=np.int64),
            np.ascontiguousarray(inits, dtype=float), out)
    if fn is run_lanes:
        busy = np.zeros(2, np.int64)
        args = args + (busy, code)
        entry(fn, args)(*args)
        with _BUSY_LOCK:
            LANES_BUSY[:] += busy
        out.zetas[:] = pk.P[ZETA]  # lanes run the parallel sum only
    else:
        args = args + (code,)
        entry(fn, args)(*args)
    return out._asdict()


# The four-lane kernel's lane steps that stepped a run and those there were, summed over every
# call of this process (make bench reads their ratio: the lanes' occupancy).
LANES_BUSY = np.zeros(2, np.int64)
_BUSY_LOCK = threading.Lock()


def run_batch(cfg, inits_deg, runs, record_trials=False, threads=None, chunk=25, label="runs",
              chunk_dir=None, progress=True, static_shape=True, kernel="auto"):
    """Learning runs from inits_deg[i] = (x [m], theta [deg]) with run indices runs[i].

    Returns arrays: status (see kernel.STATUS_NAMES), trials, steps, weights (n, 8: rho then w)
    and, with record_trials, recs (n, max_trials, 9: steps, rho, w after each trial; rows past
    the last trial are 0). chunk_dir keeps finished chunks so that a rerun resumes.
    static_shape=False runs the kernel that reads the critic grid's shape at run time, and
    kernel="scalar" the one-run-at-a-time kernel where the four-lane one would run (the same
    results in every case; for tests and benchmarks)."""
    job = batch_job(cfg, inits_deg, runs, record_trials, chunk, label, chunk_dir, static_shape, kernel)
    return run_jobs([job], threads, progress)[0]


def batch_job(cfg, inits_deg, runs, record_trials=False, chunk=25, label="runs", chunk_dir=None,
              static_shape=True, kernel="auto"):
    """run_batch's runs as a Job, for run_jobs to run beside others."""
    inits_deg = np.asarray(inits_deg, dtype=float).reshape(-1, 2)
    runs = np.asarray(runs, dtype=np.int64)
    if len(inits_deg) != len(runs):
        raise ValueError("one run index per initial condition is needed")
    if len(runs) == 0:
        raise ValueError("no runs requested: the grid is empty")
    inits = np.column_stack([inits_deg[:, 0], np.radians(inits_deg[:, 1])])
    pk, C = pack(cfg), pack_plant(cfg)
    _kernel_for(pk, kernel, static_shape)  # a bad choice fails before any work
    n_rec = cfg["cartpole_sim"]["max_trials"] + 1 if record_trials else 0
    key = (pk.P.tobytes() + C.tobytes() + pk.centres.tobytes() + pk.inv_widths.tobytes() + pk.rho0.tobytes() + pk.mask.tobytes()
           + str(pk.seed).encode() + inits.tobytes() + runs.tobytes() + str(n_rec).encode())
    order = interleaved(len(runs), chunk)
    return Job(_CartpoleChunk(pk, C, kernel, static_shape, runs[order], inits[order], n_rec), len(runs), key, chunk,
               label, chunk_dir, order)


class _CartpoleChunk(Chunk):
    def __init__(self, pk, C, kernel, static_shape, runs, inits, n_rec):
        self.pk, self.C, self.kernel, self.static_shape = pk, C, kernel, static_shape
        self.runs, self.inits, self.n_rec = runs, inits, n_rec

    def __call__(self, a, b):
        fn, code = _kernel_for(self.pk, self.kernel, self.static_shape)
        return _kernel_call(self.pk, self.C, fn, code, self.runs[a:b], self.inits[a:b], self.n_rec)


def warm_up():
    """Compile (or load from cache) the kernels once, before timing anything."""
    from ... import config
    cfg = config.defaults().with_overrides({"cartpole_sim.max_trials": 1, "cartpole_sim.max_trial_steps": 10})
    for kernel in ("auto", "scalar"):
        run_batch(cfg, [(0.0, 0.0)], [0], progress=False, kernel=kernel)


def sweep_job(cfg, inits_deg, runs, chunk, label, chunk_dir):
    """A sweep's runs of one variant and learner (sweep_file): from inits_deg[i], run indices runs[i]."""
    return batch_job(cfg, inits_deg, runs, chunk=chunk, label=label, chunk_dir=chunk_dir)
