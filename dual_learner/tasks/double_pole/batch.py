"""The double pole's learning runs as the batch engine's Jobs (the scalar kernel)."""
import numpy as np

from ...engine.jobs import Chunk, Job, interleaved, run_jobs
from ...packing import pack
from .dynamics import N_STATE, pack_plant
from .kernel import REC_COLS, Results, run_many


def _kernel_call(pk, D, runs, inits, n_rec):
    n = len(runs)
    out = Results(np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros((n, 2 * N_STATE)),
                  np.zeros((n, n_rec, REC_COLS)), np.zeros((n, 2)), np.zeros(n, np.int64))
    run_many(pk.P, D, pk.grid, pk.reflexes, pk.seed, np.ascontiguousarray(runs, dtype=np.int64),
             np.ascontiguousarray(inits, dtype=float), out)
    return out._asdict()


def run_batch(cfg, inits_deg, runs, record_trials=False, threads=None, chunk=25, label="runs", chunk_dir=None,
              progress=True):
    """Learning runs from inits_deg[i] = (x [m], theta1 [deg], theta2 [deg]) with run indices runs[i].
    Returns arrays: status, trials, steps, longest (the longest trial's steps), weights (n, 12: rho then
    w), zetas and, with record_trials,
    recs (n, max_trials + 1, kernel.REC_COLS). chunk_dir keeps finished chunks for a resumed rerun."""
    return run_jobs([batch_job(cfg, inits_deg, runs, record_trials, chunk, label, chunk_dir)], threads, progress)[0]


def batch_job(cfg, inits_deg, runs, record_trials=False, chunk=25, label="runs", chunk_dir=None):
    """run_batch's runs as a Job."""
    inits_deg = np.asarray(inits_deg, dtype=float).reshape(-1, 3)
    runs = np.asarray(runs, dtype=np.int64).reshape(-1)
    if len(inits_deg) != len(runs):
        raise ValueError("one run index per initial condition is needed")
    if len(runs) == 0:
        raise ValueError("no runs requested: the grid is empty")
    inits = np.column_stack([inits_deg[:, 0], np.radians(inits_deg[:, 1:])])
    pk, D = pack(cfg), pack_plant(cfg)
    n_rec = cfg["double_pole_sim"]["max_trials"] + 1 if record_trials else 0
    key = (pk.P.tobytes() + D.tobytes() + pk.centres.tobytes() + pk.inv_widths.tobytes() + pk.rho0.tobytes()
           + pk.mask.tobytes() + str(pk.seed).encode() + inits.tobytes() + runs.tobytes() + str(n_rec).encode())
    order = interleaved(len(runs), chunk)
    return Job(_Chunk(pk, D, runs[order], inits[order], n_rec), len(runs), key, chunk, label, chunk_dir, order)


class _Chunk(Chunk):
    def __init__(self, pk, D, runs, inits, n_rec):
        self.pk, self.D, self.runs, self.inits, self.n_rec = pk, D, runs, inits, n_rec

    def __call__(self, a, b):
        return _kernel_call(self.pk, self.D, self.runs[a:b], self.inits[a:b], self.n_rec)


def sweep_job(cfg, inits, runs, chunk, label, chunk_dir):
    """A sweep's runs of one variant and learner (sweep_file): from the file's start (inits None)
    or inits[i] = (x, theta1, theta2 [deg])."""
    sim = cfg["double_pole_sim"]
    if inits is None:
        inits = np.tile([sim["init_x"], sim["init_theta1_deg"], sim["init_theta2_deg"]], (len(runs), 1))
    return batch_job(cfg, inits, runs, chunk=chunk, label=label, chunk_dir=chunk_dir)
