"""A Config turned into the flat arrays the compiled kernels take."""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .config import critic_grid, sim_section
from .core.actor import EXPLORATIONS
from .core.ico import RULES
from .core.learners import AcParams
from .core.td import TERMINALS, TIMINGS, gamma_of
from .tasks.robot.world import CHECK_AFTER, REWARD_MODES

# Slots of the float parameter vector P (numba reads module globals as constants).
DT, G, M_CART, M_POLE, L_HALF, MU_C, MU_P, GAIN, X_LIM, TH_LIM, REF_X, REF_TH = range(12)
R_X, R_XD, R_TH, R_THD, CLIP, INIT_X, INIT_TH, INIT_UNIFORM, INIT_SD_XD, INIT_SD_THD = range(12, 22)
MAX_STEPS, MAX_TRIALS, TWO_TRIAL, INIT_PER_TRIAL = range(22, 26)
ICO_ON, ICO_RAW, MU, RULE, THRESH, ICO_START = range(26, 32)
AC_ON, ACTOR_RAW, CRITIC_RAW, ALPHA, LAM, GAMMA, XI, VMAX, VMIN, EXPL, SIG_RATE, BETA = range(32, 44)
PRUNE, TD_TERM, TD_CLIP, AC_START, ZETA, ZETA_ALONE, LEARN_CHECK, DECAY = range(44, 52)
TD_TIMING, ACTOR_RESET, EXPL_CAP, ELIG_DRAW = range(52, 56)
NP = 56
# P[TWO_TRIAL]: cartpole_sim.success_rule.
RULE_SINGLE, RULE_TWO_TRIAL, RULE_SECOND_SUCCESS = 0, 1, 2
SUCCESS_RULES = {"single": RULE_SINGLE, "two_trial": RULE_TWO_TRIAL, "second_success": RULE_SECOND_SUCCESS}

# Slots of the robot's world vector W (Sec. 5.2).
(W_HALF, W_SX, W_SY, W_HEAD, W_HRANGE, W_GX, W_GY, W_BX, W_BY, W_SENSE, W_REWARD_D, W_RESET_D, W_SPEED,
 W_BASE, W_UCLIP, W_RADIUS, W_REFLEX_GAIN, W_MAX_STEPS, W_MAX_TRIALS, W_CHECK_AFTER, W_STOP, W_REWARD_MODE) = range(22)
NW = 22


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
    sim, ico, ac, mx = cfg["cartpole_sim"], cfg["ico_learner"], cfg["actor_critic"], cfg["mixer"]
    P = np.zeros(NP)
    dt = cfg[sim_section(cfg)]["dt"]
    P[DT] = dt
    P[G] = sim["gravity"]
    P[M_CART] = sim["cart_mass"]
    P[M_POLE] = sim["pole_mass"]
    P[L_HALF] = sim["half_length"]
    P[MU_C] = sim["mu_c"] if sim["friction"] else 0.0
    P[MU_P] = sim["mu_p"] if sim["friction"] else 0.0
    P[GAIN] = sim["force_gain"]
    P[X_LIM] = sim["x_limit"]
    P[TH_LIM] = math.radians(sim["theta_limit_deg"])
    P[REF_X] = sim["reflex_x"]
    P[REF_TH] = math.radians(sim["reflex_theta_deg"])
    P[R_X:R_THD + 1] = sim["input_range"]
    P[CLIP] = sim["input_clip"]
    x0, th0 = (sim["init_x"], sim["init_theta_deg"]) if init is None else init
    P[INIT_X] = x0
    P[INIT_TH] = math.radians(th0)
    P[INIT_UNIFORM] = sim["init_noise"] == "uniform"
    P[INIT_SD_XD] = sim["init_noise_xdot"]
    P[INIT_SD_THD] = sim["init_noise_thetadot"]
    P[MAX_STEPS] = sim["max_trial_steps"]
    P[MAX_TRIALS] = sim["max_trials"]
    P[TWO_TRIAL] = SUCCESS_RULES[sim["success_rule"]]
    P[INIT_PER_TRIAL] = sim["init_noise_per_trial"]
    P[ICO_ON] = ico["use_ico"]
    P[ICO_RAW] = ico["inputs"] == "raw"
    P[MU] = ico["mu"]
    P[RULE] = RULES[ico["rule"]]
    P[THRESH] = ico["threshold"]
    P[ICO_START] = ico["start_trial"]
    P[AC_ON] = ac["use_rl"]
    P[ACTOR_RAW] = ac["actor_inputs"] == "raw"
    P[CRITIC_RAW] = ac["critic_inputs"] == "raw"
    P[ALPHA] = ac["alpha"]
    P[LAM] = ac["lam"]
    P[GAMMA] = gamma_of(dt, ac["tau"])
    P[XI] = ac["xi"]
    P[VMAX] = ac["v_max"]
    P[VMIN] = ac["v_min"]
    P[EXPL] = EXPLORATIONS[ac["exploration"]]
    P[SIG_RATE] = ac["sigma_rate"]
    P[BETA] = ac["noise_filter"]
    P[PRUNE] = ac["prune"]
    P[TD_TERM] = TERMINALS[ac["td_terminal"]]
    P[TD_CLIP] = ac["td_clip"]
    P[AC_START] = ac["start_trial"]
    P[ZETA] = mx["zeta"]
    P[ZETA_ALONE] = mx["zeta_alone"]
    P[LEARN_CHECK] = ac["learn_in_check"]
    P[DECAY] = ac["noise_decay"]
    P[TD_TIMING] = TIMINGS[ac["td_timing"]]
    P[ACTOR_RESET] = ac["w_reset"]
    P[EXPL_CAP] = ac["exploration_cap"]
    P[ELIG_DRAW] = ac["eligibility_noise"] == "draw"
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
    W[W_HALF] = 0.5 * r["arena_size"]
    W[W_SX], W[W_SY] = r["start"]
    W[W_HEAD] = math.radians(r["start_heading_deg"])
    W[W_HRANGE] = math.radians(r["heading_range_deg"])
    W[W_GX], W[W_GY] = r["goal"]
    W[W_BX], W[W_BY] = r["blue"]
    W[W_SENSE] = r["sense_range"]
    W[W_REWARD_D] = r["reward_d"]
    W[W_RESET_D] = r["reset_d"]
    W[W_SPEED] = r["speed"]
    W[W_BASE] = r["wheel_base"]
    W[W_UCLIP] = r["command_clip"]
    W[W_RADIUS] = r["robot_radius"]
    W[W_REFLEX_GAIN] = r["reflex_gain"]
    W[W_MAX_STEPS] = int(round(r["max_trial_time"] / r["dt"]))
    W[W_MAX_TRIALS] = r["max_trials"]
    W[W_CHECK_AFTER] = CHECK_AFTER[r["check_after"]]
    W[W_STOP] = r["stop_on_success"]
    W[W_REWARD_MODE] = REWARD_MODES[r["reward_mode"]]
    return W, np.radians(np.asarray(r["check_headings_deg"], dtype=float))


@njit(cache=True, inline="always")
def ac_params(P):
    """The actor-critic's constants from P, as core.learners.ac_learn takes them."""
    return AcParams(int(P[EXPL]), P[ALPHA], P[LAM], P[GAMMA], int(P[TD_TERM]), P[TD_CLIP], P[SIG_RATE], P[XI],
                    int(P[TD_TIMING]), P[ACTOR_RESET])
