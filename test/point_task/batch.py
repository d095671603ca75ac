"""The point mass's runs as the batch engine's Jobs. A task of the package compiles a kernel for
this (tasks/*/kernel.py); this one runs its roles in-process (dual_learner/roles_jobs.py), which is
enough to show the engine taking a task from outside: chunks on the pool, kept and resumed."""
from dual_learner.engine.jobs import run_jobs
from dual_learner.roles_jobs import roles_job

SECTIONS = ("point_sim", "ico_learner", "actor_critic", "mixer")


def sweep_job(cfg, inits, runs, chunk, label, chunk_dir):
    return roles_job(cfg, runs, chunk, label, chunk_dir, SECTIONS)


def run_point_batch(cfg, runs, chunk=2, chunk_dir=None, threads=1):
    return run_jobs([sweep_job(cfg, None, runs, chunk, "point runs", chunk_dir)], threads, progress=False)[0]
