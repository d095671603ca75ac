"""A cart carrying two poles in series, the paper's outlook ("the double-pendulum scenario"):
the equations of motion of Bogdanov (2004), "Optimal control of a double inverted pendulum on a
cart", OGI School of Science and Engineering, Technical Report CSE-04-006, Sec. 2 (Eq. 1-3 and
the constants d1..d6, f1, f2), without friction, integrated with RK4 at the paper's dt; the
plant's step (failure test and reward), the reflex and the input scaling.

Coordinates (Bogdanov's): x the cart [m] (+x to the right), theta1 and theta2 each pole's angle
from the upright [rad], positive leaning towards +x (the poles' tops at x + L1 sin theta1 and
x + L1 sin theta1 + L2 sin theta2), F > 0 pushes the cart to +x. Each pole is a uniform rod
(centre of mass at half its length, inertia m L^2 / 12 about it), as in Bogdanov and in MuJoCo's
InvertedDoublePendulum. The task packs its own plant vector (slots below): a task of its own
needs no generated slot."""
import math
from collections import namedtuple

import numpy as np
from numba import njit

from ..common import DIVERGED, RUNNING, SUCCESS, TRIAL_LIMIT

# The plant vector D, in this order (pack_plant).
D_SLOTS = ("DT", "G", "M0", "M1", "M2", "L1", "L2", "I1", "I2", "GAIN", "X_LIM", "TH_LIM", "REF_X", "REF_TH", "REF_S1", "REF_S2",
           "R_X", "R_XD", "R_TH1", "R_THD1", "R_TH2", "R_THD2", "CLIP", "INIT_X", "INIT_TH1", "INIT_TH2",
           "INIT_UNIFORM", "INIT_SD_XD", "INIT_SD_THD", "INIT_PER_TRIAL", "MAX_STEPS", "MAX_TRIALS")
(DT, G, M0, M1, M2, L1, L2, I1, I2, GAIN, X_LIM, TH_LIM, REF_X, REF_TH, REF_S1, REF_S2, R_X, R_XD, R_TH1, R_THD1, R_TH2, R_THD2, CLIP,
 INIT_X, INIT_TH1, INIT_TH2, INIT_UNIFORM, INIT_SD_XD, INIT_SD_THD, INIT_PER_TRIAL, MAX_STEPS, MAX_TRIALS) = range(len(D_SLOTS))
N_STATE = 6  # x, x_dot, theta1, theta1_dot, theta2, theta2_dot: the learners' six inputs

# Bogdanov's constants of the mass matrix and gravity vector, and the failure limits.
Plant = namedtuple("Plant", "dt d1 d2 d3 d4 d5 d6 f1 f2 x_lim th_lim")


@njit(cache=True)
def constants(g, m0, m1, m2, L1, L2, I1, I2):
    """Bogdanov's d1..d6, f1, f2 (Sec. 2): l_i = L_i / 2, I_i each pole's inertia about its centre
    (0: a uniform rod's, m_i L_i^2 / 12)."""
    l1, l2 = 0.5 * L1, 0.5 * L2
    I1 = I1 if I1 > 0.0 else m1 * L1 * L1 / 12.0
    I2 = I2 if I2 > 0.0 else m2 * L2 * L2 / 12.0
    return (m0 + m1 + m2, m1 * l1 + m2 * L1, m2 * l2, m1 * l1 * l1 + m2 * L1 * L1 + I1, m2 * L1 * l2,
            m2 * l2 * l2 + I2, (m1 * l1 + m2 * L1) * g, m2 * l2 * g)


@njit(cache=True)
def plant_params(D):
    """The packed plant vector's Plant record."""
    k = constants(D[G], D[M0], D[M1], D[M2], D[L1], D[L2], D[I1], D[I2])
    return Plant(D[DT], k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], D[X_LIM], D[TH_LIM])


@njit(cache=True, inline="always")
def accelerations(th1, th1d, th2, th2d, F, pl):
    """(x_dd, th1_dd, th2_dd) from D(theta) q_dd = H F - C(theta, theta_dot) q_dot - G(theta)
    (Bogdanov Eq. 1), D symmetric 3 x 3, solved by its adjugate."""
    s1, c1 = math.sin(th1), math.cos(th1)
    s2, c2 = math.sin(th2), math.cos(th2)
    s12, c12 = math.sin(th1 - th2), math.cos(th1 - th2)
    a, b, c = pl.d1, pl.d2 * c1, pl.d3 * c2
    d, e, f = pl.d4, pl.d5 * c12, pl.d6
    r0 = F + pl.d2 * s1 * th1d * th1d + pl.d3 * s2 * th2d * th2d
    r1 = pl.f1 * s1 - pl.d5 * s12 * th2d * th2d
    r2 = pl.f2 * s2 + pl.d5 * s12 * th1d * th1d
    A00, A01, A02 = d * f - e * e, c * e - b * f, b * e - c * d
    A11, A12, A22 = a * f - c * c, b * c - a * e, a * d - b * b
    det = a * A00 + b * A01 + c * A02
    return ((A00 * r0 + A01 * r1 + A02 * r2) / det, (A01 * r0 + A11 * r1 + A12 * r2) / det,
            (A02 * r0 + A12 * r1 + A22 * r2) / det)


@njit(cache=True, inline="always")
def rk4(x, xd, t1, t1d, t2, t2d, F, pl):
    """One RK4 step of the six states with the force held over dt."""
    dt = pl.dt
    h = 0.5 * dt
    a1, b1, c1 = accelerations(t1, t1d, t2, t2d, F, pl)
    xd2, t1d2, t2d2 = xd + h * a1, t1d + h * b1, t2d + h * c1
    a2, b2, c2 = accelerations(t1 + h * t1d, t1d2, t2 + h * t2d, t2d2, F, pl)
    xd3, t1d3, t2d3 = xd + h * a2, t1d + h * b2, t2d + h * c2
    a3, b3, c3 = accelerations(t1 + h * t1d2, t1d3, t2 + h * t2d2, t2d3, F, pl)
    xd4, t1d4, t2d4 = xd + dt * a3, t1d + dt * b3, t2d + dt * c3
    a4, b4, c4 = accelerations(t1 + dt * t1d3, t1d4, t2 + dt * t2d3, t2d4, F, pl)
    d6 = dt / 6.0
    return (x + d6 * (xd + 2.0 * xd2 + 2.0 * xd3 + xd4), xd + d6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            t1 + d6 * (t1d + 2.0 * t1d2 + 2.0 * t1d3 + t1d4), t1d + d6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
            t2 + d6 * (t2d + 2.0 * t2d2 + 2.0 * t2d3 + t2d4), t2d + d6 * (c1 + 2.0 * c2 + 2.0 * c3 + c4))


@njit(cache=True, inline="always")
def failed(x, t1, t2, x_lim, th_lim):
    """Failure: the cart beyond the track or either pole beyond the angle limit."""
    return abs(x) > x_lim or abs(t1) > th_lim or abs(t2) > th_lim


@njit(cache=True, inline="always")
def step(s, F, pl):
    """The plant's step, the one of the kernel and of the simulator role: RK4 with F held over dt,
    then on the state reached the failure test (the trial's terminal step), the reward (-1 on
    failure, else 0) and whether the state is finite. s: the six states as a tuple.
    Returns (state, R, fail, finite)."""
    n = rk4(s[0], s[1], s[2], s[3], s[4], s[5], F, pl)
    fail = failed(n[0], n[2], n[4], pl.x_lim, pl.th_lim)
    fin = (math.isfinite(n[0]) and math.isfinite(n[1]) and math.isfinite(n[2]) and math.isfinite(n[3])
           and math.isfinite(n[4]) and math.isfinite(n[5]))
    return n, -1.0 if fail else 0.0, fail, fin


@njit(cache=True, inline="always")
def _side(v, limit):
    return 1.0 if v > limit else (-1.0 if v < -limit else 0.0)


@njit(cache=True, inline="always")
def reflex(x, t1, t2, reflex_x, reflex_th, s1, s2):
    """x0, derived as the cart-pole's (Sec. 5.1): +1 (push to +x) near the wall at -x, -1 near +x;
    pole i beyond reflex_th votes s_i times the sign of its lean (s_i = +1: push towards it, as
    for the cart-pole's pole; -1: away from it; 0: no vote). The votes are summed and clipped to
    [-1, 1]."""
    r = s1 * _side(t1, reflex_th) + s2 * _side(t2, reflex_th) - _side(x, reflex_x)
    return 1.0 if r > 1.0 else (-1.0 if r < -1.0 else r)


@njit(cache=True, inline="always")
def scale(v, half_range, clip):
    """Linear map of [-half_range, half_range] onto [-1, 1], optionally clipped."""
    z = v / half_range
    if clip:
        return 1.0 if z > 1.0 else (-1.0 if z < -1.0 else z)
    return z


@njit(cache=True, inline="always")
def trial_result(diverged, ok, trials_done, max_trials):
    """The run's status after a trial: one trial of max_trial_steps is a success."""
    if diverged:
        return DIVERGED
    if ok:
        return SUCCESS
    return TRIAL_LIMIT if trials_done >= max_trials else RUNNING


def energy(state, g=9.8, m0=1.5, m1=0.5, m2=0.75, L1=0.5, L2=0.75, I1=0.0, I2=0.0):
    """Total mechanical energy (for tests), from the bodies' positions, independently of D(theta)."""
    x, xd, t1, t1d, t2, t2d = state
    I1, I2 = I1 or m1 * L1 ** 2 / 12.0, I2 or m2 * L2 ** 2 / 12.0
    l1, l2 = 0.5 * L1, 0.5 * L2
    v1x, v1y = xd + l1 * t1d * np.cos(t1), -l1 * t1d * np.sin(t1)
    v2x = xd + L1 * t1d * np.cos(t1) + l2 * t2d * np.cos(t2)
    v2y = -L1 * t1d * np.sin(t1) - l2 * t2d * np.sin(t2)
    kin = (0.5 * m0 * xd ** 2 + 0.5 * m1 * (v1x ** 2 + v1y ** 2) + 0.5 * m2 * (v2x ** 2 + v2y ** 2)
           + 0.5 * I1 * t1d ** 2 + 0.5 * I2 * t2d ** 2)
    return kin + g * (m1 * l1 * np.cos(t1) + m2 * (L1 * np.cos(t1) + l2 * np.cos(t2)))


def pack_plant(cfg, init=None):
    """The plant vector D from the double_pole_sim section; init = (x [m], theta1 [deg], theta2
    [deg]) overrides the file's start. (That the learners fit the plant, six inputs and one
    reflex, every Config has been checked for: sections.check.)"""
    sim = cfg["double_pole_sim"]
    inertias = sim["pole_inertias"] or [0.0, 0.0]  # 0: a uniform rod's (constants)
    r = sim["input_range"]
    x, t1, t2 = (sim["init_x"], sim["init_theta1_deg"], sim["init_theta2_deg"]) if init is None else init
    values = {"DT": sim["dt"], "G": sim["gravity"], "M0": sim["cart_mass"], "M1": sim["pole1_mass"],
              "M2": sim["pole2_mass"], "L1": sim["pole1_length"], "L2": sim["pole2_length"],
              "I1": inertias[0], "I2": inertias[1],
              "GAIN": sim["force_gain"], "X_LIM": sim["x_limit"], "TH_LIM": math.radians(sim["theta_limit_deg"]),
              "REF_X": sim["reflex_x"], "REF_TH": math.radians(sim["reflex_theta_deg"]),
              "REF_S1": sim["reflex_signs"][0], "REF_S2": sim["reflex_signs"][1],
              "R_X": r[0], "R_XD": r[1], "R_TH1": r[2], "R_THD1": r[3], "R_TH2": r[4], "R_THD2": r[5],
              "CLIP": float(sim["input_clip"]), "INIT_X": x, "INIT_TH1": math.radians(t1),
              "INIT_TH2": math.radians(t2), "INIT_UNIFORM": float(sim["init_noise"] == "uniform"),
              "INIT_SD_XD": sim["init_noise_xdot"], "INIT_SD_THD": sim["init_noise_thetadot"],
              "INIT_PER_TRIAL": float(sim["init_noise_per_trial"]), "MAX_STEPS": sim["max_trial_steps"],
              "MAX_TRIALS": sim["max_trials"]}
    return np.array([float(values[k]) for k in D_SLOTS])
