"""A Config turned into the flat arrays the compiled kernels take."""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .config import SCHEMA, critic_grid, sim_section
from .core.actor import EXPLORATIONS
from .core.ico import REFLEX_TIMINGS, RULES
from .core.learners import AcParams, ExplParams
from .core.mixer import COMBINATIONS, SIGNALS
from .core.td import TERMINALS, TIMINGS, gamma_of
from .tasks.robot.world import CHECK_AFTER, REWARD_MODES, SUCCESS_TESTS

# The kernels' packed vectors: P (the cart-pole, the learners and the mixer) and the robot's
# world vector W. Their slots are the schema's (config.Param.slot, in schema order), then the
# values that several parameters make (DERIVED_*). Each slot name becomes a module constant here
# (numba reads module globals as compile-time constants), so a new parameter is one schema entry
# with a slot.
P_SECTIONS = ("cartpole_sim", "ico_learner", "actor_critic", "mixer")
DERIVED_P = ("DT", "ICO_ON", "AC_ON", "GAMMA", "COMB", "SWITCH")
DERIVED_W = ("W_HALF", "W_MAX_STEPS")


def _slots(p):
    return () if p.slot is None else ((p.slot,) if isinstance(p.slot, str) else tuple(p.slot))


def _packed(sections, world):
    """(section, Param, slot names) of every packed parameter of one vector."""
    return [(sec, p, _slots(p)) for sec in sections for p in SCHEMA[sec]
            if _slots(p) and _slots(p)[0].startswith("W_") == world]


P_FIELDS = _packed(P_SECTIONS, False)
W_FIELDS = _packed(("robot_sim",), True)
P_SLOTS = tuple(n for _, _, names in P_FIELDS for n in names) + DERIVED_P
W_SLOTS = tuple(n for _, _, names in W_FIELDS for n in names) + DERIVED_W
globals().update({n: i for i, n in enumerate(P_SLOTS)})
globals().update({n: i for i, n in enumerate(W_SLOTS)})
NP, NW = len(P_SLOTS), len(W_SLOTS)
# P[TWO_TRIAL]: cartpole_sim.success_rule.
RULE_SINGLE, RULE_TWO_TRIAL, RULE_SECOND_SUCCESS = 0, 1, 2
SUCCESS_RULES = {"single": RULE_SINGLE, "two_trial": RULE_TWO_TRIAL, "second_success": RULE_SECOND_SUCCESS}
# The codes the kernels read for a string parameter are its index among the schema's choices;
# the named tables of the core and the tasks list them in that order (test_config checks).
CODE_TABLES = {("ico_learner", "rule"): RULES, ("ico_learner", "reflex_timing"): REFLEX_TIMINGS, ("actor_critic", "exploration"): EXPLORATIONS,
               ("actor_critic", "td_terminal"): TERMINALS, ("actor_critic", "td_timing"): TIMINGS,
               ("cartpole_sim", "success_rule"): SUCCESS_RULES, ("robot_sim", "check_after"): CHECK_AFTER,
               ("robot_sim", "reward_mode"): REWARD_MODES, ("robot_sim", "success_test"): SUCCESS_TESTS, ("mixer", "adapt_signal"): SIGNALS,
               ("mixer", "combination"): COMBINATIONS}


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
            vec[globals()[n]] = v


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


def pack(cfg, init=None, cartpole=True):
    """init = (x [m], theta [deg]) overrides the file's initial condition. cartpole=False packs for a
    learner alone (any number of inputs and reflexes), as the task-agnostic nodes need."""
    sim, ico, ac = cfg["cartpole_sim"], cfg["ico_learner"], cfg["actor_critic"]
    P = np.zeros(NP)
    _fill(P, P_FIELDS, cfg)
    dt = cfg[sim_section(cfg)]["dt"]
    P[DT] = dt
    P[ICO_ON] = ico["use_ico"]
    P[AC_ON] = ac["use_rl"]
    P[GAMMA] = gamma_of(dt, ac["tau"])
    P[COMB] = COMBINATIONS[cfg["mixer"]["combination"]]
    P[SWITCH] = cfg["mixer"]["switch_trial"]
    if not sim["friction"]:
        P[MU_C] = P[MU_P] = 0.0
    if init is not None:
        P[INIT_X], P[INIT_TH] = init[0], math.radians(init[1])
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
    W[W_HALF] = 0.5 * r["arena_size"]
    W[W_MAX_STEPS] = int(round(r["max_trial_time"] / r["dt"]))
    return W, np.radians(np.asarray(r["check_headings_deg"], dtype=float))


@njit(cache=True, inline="always")
def ac_params(P):
    """The actor-critic's constants from P, as core.learners.ac_learn takes them."""
    return AcParams(int(P[EXPL]), P[ALPHA], P[LAM], P[GAMMA], int(P[TD_TERM]), P[TD_CLIP], P[SIG_RATE], P[XI],
                    int(P[TD_TIMING]), P[ACTOR_RESET])


@njit(cache=True, inline="always")
def explore_params(P):
    """The exploration's constants from P, as core.learners.ac_act takes them."""
    return ExplParams(int(P[EXPL]), P[XI], P[VMAX], P[VMIN], P[BETA], P[EXPL_CAP], P[ELIG_DRAW] != 0.0)


@njit(cache=True, inline="always")
def mixer_params(P):
    """(zeta, zeta_alone) of Eq. 10 from P."""
    return P[ZETA], P[ZETA_ALONE] != 0.0


@njit(cache=True, inline="always")
def combination_params(P):
    """(combination, switch_trial, adapt_rate, adapt_signal) from P (core.mixer's codes)."""
    return int(P[COMB]), int(P[SWITCH]), P[ADAPT_RATE], int(P[ADAPT_SIGNAL])
