"""A Config turned into the flat arrays the compiled kernels take."""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import slots as S
from .config import critic_grid, packed_fields, sim_section, slot_names
from .core.critic import CriticGrid
from .core.ico import Reflexes
from .core.learners import AcParams, ExplParams
from .core.mixer import COMBINATIONS
from .core.td import gamma_of
from .slots import *  # noqa: F403  (every slot constant: ALPHA, ZETA, W_GOAL_X, ...)
from .slots import P_SLOTS, W_SLOTS

# The kernels' packed vectors: P (the cart-pole, the learners and the mixer) and the robot's
# world vector W. Their slots are the schema's (config.Param.slot, in schema order), then the
# values that several parameters make (config.DERIVED_*). Each slot name is a constant of
# dual_learner/slots.py, generated from the schema and committed (numba reads module globals as
# compile-time constants; a module written out can be grepped and jumped to), so a new parameter
# is one schema entry with a slot and `python -m dual_learner.tools.slots_gen`.
P_FIELDS = packed_fields(False)
W_FIELDS = packed_fields(True)
if (P_SLOTS, W_SLOTS) != slot_names():
    raise ImportError("dual_learner/slots.py is not the schema's slots: run python -m dual_learner.tools.slots_gen")
NP, NW = len(P_SLOTS), len(W_SLOTS)
# P[S.TWO_TRIAL]: cartpole_sim.success_rule.
RULE_SINGLE, RULE_TWO_TRIAL, RULE_SECOND_SUCCESS = 0, 1, 2
SUCCESS_RULES = {"single": RULE_SINGLE, "two_trial": RULE_TWO_TRIAL, "second_success": RULE_SECOND_SUCCESS}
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


def pack(cfg, init=None, cartpole=True):
    """init = (x [m], theta [deg]) overrides the file's initial condition. cartpole=False packs for a
    learner alone (any number of inputs and reflexes), as the task-agnostic nodes need."""
    sim, ico, ac = cfg["cartpole_sim"], cfg["ico_learner"], cfg["actor_critic"]
    P = np.zeros(NP)
    _fill(P, P_FIELDS, cfg)
    dt = cfg[sim_section(cfg)]["dt"]
    P[S.DT] = dt
    P[S.ICO_ON] = ico["use_ico"]
    P[S.AC_ON] = ac["use_rl"]
    P[S.GAMMA] = gamma_of(dt, ac["tau"])
    P[S.COMB] = COMBINATIONS[cfg["mixer"]["combination"]]
    P[S.SWITCH] = cfg["mixer"]["switch_trial"]
    if not sim["friction"]:
        P[S.MU_C] = P[S.MU_P] = 0.0
    if init is not None:
        P[S.INIT_X], P[S.INIT_TH] = init[0], math.radians(init[1])
    if cartpole and (ico["n_inputs"] != 4 or ac["n_inputs"] != 4 or len(ac["critic_counts"]) != 4):
        raise ValueError("the cart-pole has 4 inputs: ico_learner.n_inputs, actor_critic.n_inputs and "
                         "len(actor_critic.critic_counts) must be 4")
    grid = critic_grid(cfg)
    rho0 = np.asarray(ico["rho0"], dtype=float)
    if cartpole and rho0.size != 1:
        raise ValueError("the cart-pole has one reflex: ico_learner.rho0 needs one value")
    n = ico["n_inputs"]
    mask = (np.asarray(ico["train_mask"], dtype=np.int64).reshape(rho0.size, n) if ico["train_mask"]
            else np.ones((rho0.size, n), dtype=np.int64))
    return Packed(P, grid.centres, grid.inv_widths, grid.offsets, grid.counts, rho0, mask, cfg["cartpole_sim"]["seed"])


def pack_world(cfg):
    """The robot's world vector W and the success test's headings [rad, relative to the mean]."""
    r = cfg["robot_sim"]
    W = np.zeros(NW)
    _fill(W, W_FIELDS, cfg)
    W[S.W_HALF] = 0.5 * r["arena_size"]
    W[S.W_MAX_STEPS] = int(round(r["max_trial_time"] / r["dt"]))
    return W, np.radians(np.asarray(r["check_headings_deg"], dtype=float))


@njit(cache=True, inline="always")
def ac_params(P):
    """The actor-critic's constants from P, as core.learners.ac_learn takes them."""
    return AcParams(int(P[S.EXPL]), P[S.ALPHA], P[S.LAM], P[S.GAMMA], int(P[S.TD_TERM]), P[S.TD_CLIP], P[S.SIG_RATE], P[S.XI],
                    int(P[S.TD_TIMING]), P[S.ACTOR_RESET])


@njit(cache=True, inline="always")
def explore_params(P):
    """The exploration's constants from P, as core.learners.ac_act takes them."""
    return ExplParams(int(P[S.EXPL]), P[S.XI], P[S.VMAX], P[S.VMIN], P[S.BETA], P[S.EXPL_CAP], P[S.ELIG_DRAW] != 0.0,
                      int(P[S.UNIT_DRAW]))


@njit(cache=True, inline="always")
def mixer_params(P):
    """(zeta, zeta_alone) of Eq. 10 from P."""
    return P[S.ZETA], P[S.ZETA_ALONE] != 0.0


@njit(cache=True, inline="always")
def combination_params(P):
    """(combination, switch_trial, adapt_rate, adapt_signal) from P (core.mixer's codes)."""
    return int(P[S.COMB]), int(P[S.SWITCH]), P[S.ADAPT_RATE], int(P[S.ADAPT_SIGNAL])
