"""The robot's learning runs (Sec. 5.2) as the batch engine's Jobs."""
import numpy as np

from ...engine.jobs import Chunk, Job, run_jobs
from ...packing import pack, pack_world
from .kernel import R_COLS, RobotResults, run_many_robot


def _robot_kernel_call(pk, W, checks, runs, n_rec):
    n = len(runs)
    out = RobotResults(*(np.zeros(n, np.int64) for _ in range(5)), np.zeros((n, 4)), np.zeros((n, n_rec, R_COLS)),
                       np.zeros((n, 2)))
    run_many_robot(pk.P, W, checks, pk.grid, pk.reflexes, np.uint64(pk.seed), np.ascontiguousarray(runs, dtype=np.int64),
                   out)
    return out._asdict()


def run_robot_batch(cfg, runs, record_trials=False, threads=None, chunk=5, label="runs", chunk_dir=None,
                    progress=True):
    """Robot learning runs (Sec. 5.2) with run indices runs[i]. Returns arrays: status, success_trial
    (learning trials at the first passed success test, 0: none), steps, trials (learning trials
    run), arrivals (goal arrivals), weights (n, 4: rho_G, rho_B, w_G, w_B) and, with record_trials,
    recs (n, max_trials, robot_kernel.R_COLS)."""
    return run_jobs([robot_job(cfg, runs, record_trials, chunk, label, chunk_dir)], threads, progress)[0]


def robot_job(cfg, runs, record_trials=False, chunk=5, label="runs", chunk_dir=None):
    """run_robot_batch's runs as a Job."""
    runs = np.asarray(runs, dtype=np.int64).reshape(-1)
    if len(runs) == 0:
        raise ValueError("no runs requested")
    pk = pack(cfg)
    if pk.rho0.size != 2 or cfg["ico_learner"]["n_inputs"] != 2 or cfg["actor_critic"]["n_inputs"] != 2:
        raise ValueError("the robot task has 2 inputs (phi_G, phi_B) and 2 reflexes: ico_learner.n_inputs, "
                         "ico_learner.rho0 and actor_critic.n_inputs must say so")
    W, checks = pack_world(cfg)
    n_rec = cfg["robot_world"]["max_trials"] if record_trials else 0
    key = (pk.P.tobytes() + W.tobytes() + checks.tobytes() + pk.centres.tobytes() + pk.inv_widths.tobytes()
           + pk.rho0.tobytes() + pk.mask.tobytes() + str(pk.seed).encode() + runs.tobytes() + str(n_rec).encode())
    return Job(_RobotChunk(pk, W, checks, runs, n_rec), len(runs), key, chunk, label, chunk_dir)


class _RobotChunk(Chunk):
    def __init__(self, pk, W, checks, runs, n_rec):
        self.pk, self.W, self.checks, self.runs, self.n_rec = pk, W, checks, runs, n_rec

    def __call__(self, a, b):
        return _robot_kernel_call(self.pk, self.W, self.checks, self.runs[a:b], self.n_rec)


def sweep_job(cfg, inits, runs, chunk, label, chunk_dir):
    """A sweep's runs of one variant and learner (sweep_file); the robot starts where its file says."""
    return robot_job(cfg, runs, chunk=chunk, label=label, chunk_dir=chunk_dir)
