"""The gym task's runs as the batch engine's Jobs, through the in-process roles (the environment
is Python: there is no kernel to compile). Like its commands, it stands above the roles."""
from ...roles_jobs import roles_job

SECTIONS = ("gym_sim", "ico_learner", "actor_critic", "mixer")


def sweep_job(cfg, inits, runs, chunk, label, chunk_dir):
    return roles_job(cfg, runs, chunk, label, chunk_dir, SECTIONS)
