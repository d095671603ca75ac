"""The point mass's runs as the batch engine's Jobs. A task of the package compiles a kernel for
this (tasks/*/kernel.py); this one runs its roles in-process, which is enough to show the engine
taking a task from outside: chunks on the pool, kept and resumed."""
import numpy as np

from dual_learner.engine.jobs import Job, run_jobs
from dual_learner.roles import run_in_process
from dual_learner.tasks.common import SUCCESS, TRIAL_LIMIT


class PointChunk:
    def __init__(self, cfg, runs):
        self.cfg, self.runs = cfg, runs

    def __call__(self, a, b):
        out = {k: np.zeros(b - a, np.int64) for k in ("status", "trials", "steps")}
        out["weights"], out["zetas"] = np.zeros((b - a, 4)), np.zeros((b - a, 2))
        for i, r in enumerate(self.runs[a:b]):
            log, weights, summary = run_in_process(self.cfg.with_overrides({"/**.run": int(r)}))
            out["status"][i] = SUCCESS if summary["status"] == "success" else TRIAL_LIMIT
            out["trials"][i], out["steps"][i] = summary["trials"], summary["total_steps"]
            out["weights"][i], out["zetas"][i] = weights[-1][:4], weights[-1][4:6]
        return out


def sweep_job(cfg, inits, runs, chunk, label, chunk_dir):
    runs = np.asarray(runs, dtype=np.int64)
    key = repr(sorted(((s, sorted(cfg[s].items())) for s in ("point_sim", "ico_learner", "actor_critic", "mixer")),
                      key=str)).encode() + runs.tobytes()
    return Job(PointChunk(cfg, runs), len(runs), key, chunk, label, chunk_dir)


def run_point_batch(cfg, runs, chunk=2, chunk_dir=None, threads=1):
    return run_jobs([sweep_job(cfg, None, runs, chunk, "point runs", chunk_dir)], threads, progress=False)[0]
