"""Learning runs through the in-process roles (roles.run_in_process) as the batch engine's Jobs,
for a task without a compiled kernel (the gym task, a task from outside the package): chunks on
the engine's pool, kept and resumed like a kernel's. Apart from roles.py: the nodes import the
roles and nothing of the engine."""
import numpy as np

from .engine.jobs import Job
from .roles import run_in_process
from .tasks.common import STATUS_NAMES

STATUS_OF = {name: code for code, name in STATUS_NAMES.items()}


class RolesChunk:
    """Runs a..b-1 of `runs` (their /**.run): status, trials, steps, the final rho and w, zeta."""

    def __init__(self, cfg, runs):
        self.cfg, self.runs = cfg, runs

    def __call__(self, a, b):
        out = {k: np.zeros(b - a, np.int64) for k in ("status", "trials", "steps")}
        weights, zetas = [], []
        for i, r in enumerate(self.runs[a:b]):
            _log, w, summary = run_in_process(self.cfg.with_overrides({"/**.run": int(r)}))
            out["status"][i] = STATUS_OF[summary["status"]]
            out["trials"][i], out["steps"][i] = summary["trials"], summary["total_steps"]
            weights.append(w[-1][:-2])
            zetas.append(w[-1][-2:])
        out["weights"], out["zetas"] = np.array(weights), np.array(zetas)
        return out


def roles_job(cfg, runs, chunk, label, chunk_dir, sections):
    """The Job of `runs` of cfg; `sections`: those whose values are the runs' inputs (the key of
    the kept chunks)."""
    runs = np.asarray(runs, dtype=np.int64)
    key = repr(sorted(((s, sorted(cfg[s].items())) for s in sections), key=str)).encode() + runs.tobytes()
    return Job(RolesChunk(cfg, runs), len(runs), key, chunk, label, chunk_dir)
