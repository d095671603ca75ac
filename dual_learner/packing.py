"""A Config turned into the flat arrays the compiled kernels take."""
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import slots as S
from .config import VECTORS, critic_grid, packed_fields, sim_section, slot_names
from .core.critic import CriticGrid
from .core.ico import BEFORE_STEP, Reflexes
from .core.learners import AcParams, ExplParams, IcoParams, MixParams
from .core.mixer import COMBINATIONS
from .core.td import gamma_of
from .slots import *  # noqa: F403  (every slot constant: ALPHA, ZETA, W_GOAL_X, ...)
from .slots import C_SLOTS, P_SLOTS, W_SLOTS

# The kernels' packed vectors: P (the learners and the mixer), and one plant vector per task: C
# (the cart-pole, tasks/cartpole/dynamics.pack_plant), W (the robot's world, pack_world). Their
# slots are the schema's (config.Param.slot, in schema order; config.VECTORS says which vector by
# the slot's prefix), then the values that several parameters make (config.DERIVED). Each slot
# name is a constant of dual_learner/slots.py, generated from the schema and committed (numba
# reads module globals as compile-time constants; a module written out can be grepped and jumped
# to), so a new parameter is one schema entry with a slot and `python -m dual_learner.tools.slots_gen`.
FIELDS = {v: packed_fields(v) for v in VECTORS}
if {"P": P_SLOTS, "C": C_SLOTS, "W": W_SLOTS} != slot_names():
    raise ImportError("dual_learner/slots.py is not the schema's slots: run python -m dual_learner.tools.slots_gen")
NP, NC, NW = len(P_SLOTS), len(C_SLOTS), len(W_SLOTS)
# The codes the kernels read for a string parameter are its index among the schema's choices;
# the named tables of the core and the tasks list them in that order (test_config checks).


def packed_value(p, value):
    """A parameter's value as the kernels read it: a choice's index, a bool as 0/1, degrees in
    radians (names ending in _deg)."""
    if p.choices:
        return [float(p.choices.index(value))]
    values = np.atleast_1d(np.asarray(value, dtype=float))
    return np.radians(values) if p.name.endswith("_deg") else values


def _fill(vec, fields, cfg):
    for sec, p, names in fields:
        values = packed_value(p, cfg[sec][p.name])
        for n, v in zip(names, values, strict=True):
            vec[getattr(S, n)] = v


@dataclass
class Packed:
    P: np.ndarray
    centres: np.ndarray
    inv_widths: np.ndarray
    offsets: np.ndarray
    counts: np.ndarray
    rho0: np.ndarray
    mask: np.ndarray
    seed: int

    @property
    def M(self):
        return int(np.prod(self.counts))

    @property
    def grid(self):
        """The critic's grid as the kernels take it (core.critic.CriticGrid)."""
        return CriticGrid(self.centres, self.inv_widths, self.offsets, self.counts)

    @property
    def reflexes(self):
        """rho0 and the training mask as the kernels take them (core.ico.Reflexes)."""
        return Reflexes(self.rho0, self.mask)


def pack(cfg):
    """The learners' vector P with the critic's grid and ICO's reflexes, for any task: reads the
    learners' and the mixer's sections and the task's dt and seed only (a task's plant has its
    own vector: pack_vector)."""
    ico, ac, sim = cfg["ico_learner"], cfg["actor_critic"], cfg[sim_section(cfg)]
    P = pack_vector(cfg, "P")
    P[S.DT] = sim["dt"]
    P[S.ICO_ON] = ico["use_ico"]
    P[S.AC_ON] = ac["use_rl"]
    P[S.GAMMA] = gamma_of(sim["dt"], ac["tau"])
    P[S.COMB] = COMBINATIONS[cfg["mixer"]["combination"]]
    P[S.SWITCH] = cfg["mixer"]["switch_trial"]
    grid = critic_grid(cfg)
    rho0 = np.asarray(ico["rho0"], dtype=float)
    n = ico["n_inputs"]
    mask = (np.asarray(ico["train_mask"], dtype=np.int64).reshape(rho0.size, n) if ico["train_mask"]
            else np.ones((rho0.size, n), dtype=np.int64))
    return Packed(P, grid.centres, grid.inv_widths, grid.offsets, grid.counts, rho0, mask, sim["seed"])


def pack_vector(cfg, vector):
    """One packed vector (config.VECTORS) with the schema's slots filled and its derived ones 0."""
    vec = np.zeros({"P": NP, "C": NC, "W": NW}[vector])
    _fill(vec, FIELDS[vector], cfg)
    return vec


def pack_world(cfg):
    """The robot's world vector W and the success test's headings [rad, relative to the mean]."""
    r = cfg["robot_sim"]
    rw = cfg["robot_world"]
    W = pack_vector(cfg, "W")
    W[S.W_HALF] = 0.5 * rw["arena_size"]
    W[S.W_MAX_STEPS] = int(round(rw["max_trial_time"] / r["dt"]))
    return W, np.radians(np.asarray(rw["check_headings_deg"], dtype=float))


@njit(cache=True, inline="always")
def ico_params(P):
    """ICO's constants from P (core.learners.IcoParams)."""
    return IcoParams(P[S.MU], int(P[S.RULE]), P[S.THRESH], int(P[S.ICO_TIMING]) == BEFORE_STEP, P[S.ICO_RAW] != 0.0)


@njit(cache=True, inline="always")
def ac_params(P):
    """The actor-critic's constants from P (core.learners.AcParams)."""
    return AcParams(int(P[S.EXPL]), P[S.ALPHA], P[S.LAM], P[S.GAMMA], int(P[S.TD_TERM]), P[S.TD_CLIP], P[S.SIG_RATE], P[S.XI],
                    int(P[S.TD_TIMING]), P[S.ACTOR_RESET], P[S.PRUNE], P[S.ACTOR_RAW] != 0.0, P[S.CRITIC_RAW] != 0.0,
                    explore_params(P))


@njit(cache=True, inline="always")
def explore_params(P):
    """The exploration's constants from P (core.learners.ExplParams)."""
    return ExplParams(int(P[S.EXPL]), P[S.XI], P[S.VMAX], P[S.VMIN], P[S.BETA], P[S.EXPL_CAP], P[S.ELIG_DRAW] != 0.0,
                      int(P[S.UNIT_DRAW]))


@njit(cache=True, inline="always")
def mixer_params(P):
    """The mixer's constants from P (core.learners.MixParams)."""
    return MixParams(P[S.ZETA], P[S.ZETA_ALONE] != 0.0, int(P[S.COMB]), int(P[S.SWITCH]), P[S.ADAPT_RATE],
                     int(P[S.ADAPT_SIGNAL]))
