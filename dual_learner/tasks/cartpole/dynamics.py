"""Cart-pole of Sec. 5.1: Eq. 11-12, RK4, the plant's step (with its failure test and reward),
reflex, input scaling, and the run's success rule after each trial."""
from collections import namedtuple

import numpy as np
from numba import njit

from ... import slots as S
from ...simd.generic import absolute, both, either, is_finite, select
from ...simd.libm import sincos
from ..common import DIVERGED, RUNNING, SUCCESS, TRIAL_LIMIT

# C[S.C_TWO_TRIAL]: cartpole_sim.success_rule (trial_result).
RULE_SINGLE, RULE_TWO_TRIAL, RULE_SECOND_SUCCESS = 0, 1, 2
SUCCESS_RULES = {"single": RULE_SINGLE, "two_trial": RULE_TWO_TRIAL, "second_success": RULE_SECOND_SUCCESS}


@njit(cache=True, inline="always")
def sgn(v):
    return (v > 0.0) - (v < 0.0)


@njit(cache=True, inline="always")
def accelerations(xd, th, thd, F, g, M, m, l, mu_c, mu_p):
    """(x_dd, th_dd) of Eq. 11-12; theta > 0 leans towards +x, F > 0 pushes to +x. The state
    and F may be floats or `lanes` Lanes (four runs at once); sin and cos equal libm's."""
    s, c = sincos(th)
    Mm = M + m
    fc = mu_c * sgn(xd)
    th_dd = (g * s + c * ((-F - m * l * thd * thd * s + fc) / Mm) - mu_p * thd / (m * l)) / (
        l * (4.0 / 3.0 - m * c * c / Mm))
    x_dd = (F + m * l * (thd * thd * s - th_dd * c) - fc) / Mm
    return x_dd, th_dd


@njit(cache=True, inline="always")
def rk4(x, xd, th, thd, F, dt, g, M, m, l, mu_c, mu_p):
    """One RK4 step of the cart-pole with the force held over the step."""
    a1, b1 = accelerations(xd, th, thd, F, g, M, m, l, mu_c, mu_p)
    h = 0.5 * dt
    xd2 = xd + h * a1
    thd2 = thd + h * b1
    a2, b2 = accelerations(xd2, th + h * thd, thd2, F, g, M, m, l, mu_c, mu_p)
    xd3 = xd + h * a2
    thd3 = thd + h * b2
    a3, b3 = accelerations(xd3, th + h * thd2, thd3, F, g, M, m, l, mu_c, mu_p)
    xd4 = xd + dt * a3
    thd4 = thd + dt * b3
    a4, b4 = accelerations(xd4, th + dt * thd3, thd4, F, g, M, m, l, mu_c, mu_p)
    d6 = dt / 6.0
    return (x + d6 * (xd + 2.0 * xd2 + 2.0 * xd3 + xd4),
            xd + d6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            th + d6 * (thd + 2.0 * thd2 + 2.0 * thd3 + thd4),
            thd + d6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4))


# The plant's constants as `step` takes them (one record): Eq. 11-12's and the failure limits.
Plant = namedtuple("Plant", "dt g m_cart m_pole l_half mu_c mu_p x_lim th_lim")


@njit(cache=True)
def plant_params(C):
    """The packed parameters' Plant record."""
    return Plant(C[S.C_DT], C[S.C_G], C[S.C_M_CART], C[S.C_M_POLE], C[S.C_L_HALF], C[S.C_MU_C], C[S.C_MU_P],
                 C[S.C_X_LIM], C[S.C_TH_LIM])


@njit(cache=True, inline="always")
def step(x, xd, th, thd, F, pl, on):
    """The plant's step, the one of the scalar kernel, the four-lane kernel and the simulator role:
    RK4 with F held over dt where `on` holds (True for one run; for four, the lanes that step, the
    others keep their state), then, on the state reached, the failure test (the trial's terminal
    step), the reward (-1 on failure, else 0) and whether the state is finite. Floats or Lanes.
    Returns (x, xd, th, thd, R, fail, finite)."""
    xn, xdn, thn, thdn = rk4(x, xd, th, thd, F, pl.dt, pl.g, pl.m_cart, pl.m_pole, pl.l_half, pl.mu_c, pl.mu_p)
    x, xd, th, thd = select(on, xn, x), select(on, xdn, xd), select(on, thn, th), select(on, thdn, thd)
    fail = failed(x, th, pl.x_lim, pl.th_lim)
    fin = both(both(is_finite(x), is_finite(xd)), both(is_finite(th), is_finite(thd)))
    return x, xd, th, thd, select(fail, -1.0, 0.0), fail, fin


@njit(cache=True, inline="always")
def reflex(x, th, reflex_x, reflex_th):
    """x0 of Sec. 5.1: +1 if x < -2.35 or th > 11.5 deg, -1 if x > 2.35 or th < -11.5 deg (floats or
    Lanes)."""
    return select(either(x < -reflex_x, th > reflex_th), 1.0,
                  select(either(x > reflex_x, th < -reflex_th), -1.0, 0.0))


@njit(cache=True, inline="always")
def failed(x, th, x_limit, th_limit):
    return either(absolute(x) > x_limit, absolute(th) > th_limit)


@njit(cache=True, inline="always")
def trial_result(diverged, ok, checking, two_trial, for_good, trials_done, max_trials):
    """The run's status after a trial (RUNNING while it goes on) and whether the next trial is a
    check trial. ok: the trial lasted max_trial_steps. Under the two-trial rules a success starts a
    check trial (exploration and ICO learning off) whose success ends the run; a failed check
    trial returns to learning, unless for_good (the authors' second_success rule)."""
    if diverged:
        return DIVERGED, checking
    if ok and not (two_trial and not checking):
        return SUCCESS, checking
    checking = (ok and two_trial and not checking) or (checking and for_good)
    return (TRIAL_LIMIT if trials_done >= max_trials else RUNNING), checking


@njit(cache=True, inline="always")
def scale(v, half_range, clip):
    """Linear map of [-half_range, half_range] onto [-1, 1], optionally clipped (floats or Lanes)."""
    z = v / half_range
    if clip:
        return select(z > 1.0, 1.0, select(z < -1.0, -1.0, z))
    return z


def energy(state, g=9.8, M=1.0, m=0.1, l=0.5):
    """Total mechanical energy of the cart and a uniform rod of half length l (for tests)."""
    x, xd, th, thd = state
    # Rod centre at (x + l sin th, l cos th); inertia about centre m (2l)^2 / 12.
    vx = xd + l * thd * np.cos(th)
    vy = -l * thd * np.sin(th)
    kin = 0.5 * M * xd ** 2 + 0.5 * m * (vx ** 2 + vy ** 2) + 0.5 * (m * (2 * l) ** 2 / 12.0) * thd ** 2
    return kin + m * g * l * np.cos(th)


def pack_plant(cfg, init=None):
    """The cart-pole's plant vector C (packing.pack packs the learners'); init = (x [m], theta [deg])
    overrides the file's initial condition. The learners must fit the plant: 4 inputs, one reflex."""
    import math

    from ...packing import pack_vector
    sim, ico, ac = cfg["cartpole_sim"], cfg["ico_learner"], cfg["actor_critic"]
    if ico["n_inputs"] != 4 or ac["n_inputs"] != 4 or len(ac["critic_counts"]) != 4:
        raise ValueError("the cart-pole has 4 inputs: ico_learner.n_inputs, actor_critic.n_inputs and "
                         "len(actor_critic.critic_counts) must be 4")
    if len(ico["rho0"]) != 1:
        raise ValueError("the cart-pole has one reflex: ico_learner.rho0 needs one value")
    C = pack_vector(cfg, "C")
    C[S.C_DT] = sim["dt"]
    if not sim["friction"]:
        C[S.C_MU_C] = C[S.C_MU_P] = 0.0
    if init is not None:
        C[S.C_INIT_X], C[S.C_INIT_TH] = init[0], math.radians(init[1])
    return C
