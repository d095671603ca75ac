"""The compiled double-pole learning run: trials from one initial condition until success or the
trial limit, the plant of dynamics.py stepped between the learners' one step (core/learners.py),
as the cart-pole's scalar kernel does. No four-lane kernel: see docs/DESIGN.md."""
import math
from collections import namedtuple

import numpy as np
from numba import njit

from ... import slots as S
from ...core.critic import CriticGrid, n_bases, scratch_size
from ...core.learners import (
    AcBufs,
    Critic,
    Gates,
    Learners,
    StepBufs,
    ac_mem,
    finite_weights,
    learners_act,
    learners_begin,
    learners_learn,
    record_weights,
)
from ...core.mixer import ADAPTIVE, SEQUENTIAL, ico_to_actor
from ...core.noise import STREAM_EXPLORATION, STREAM_INITIAL, normal, stream_key, uniform_pair
from ...packing import ac_params, ico_params, mixer_params
from ..common import RUNNING, TRIAL_LIMIT, Learned
from . import dynamics as dp
from .dynamics import N_STATE, plant_params, reflex, scale, step, trial_result

# Columns of the per-trial record: steps, rho (6), w (6), the combination's output weights (2).
REC_STEPS, REC_RHO, REC_W, REC_ZETA = 0, 1, 7, 13
REC_COLS = 15


@njit(cache=True, inline="always")
def observe(s, D, raw, scaled):
    """The six inputs, raw and scaled, and the reflex x0 of state s."""
    clip = D[dp.CLIP] != 0.0
    for k in range(N_STATE):  # the half ranges' slots R_X .. R_THD2 in the state's order
        raw[k] = s[k]
        scaled[k] = scale(s[k], D[dp.R_X + k], clip)
    return reflex(s[0], s[2], s[4], D[dp.REF_X], D[dp.REF_TH], D[dp.REF_S1], D[dp.REF_S2])


@njit(cache=True)
def initial_state(D, init, seed, run, trial):
    """A trial's first state: init = (x, theta1, theta2 [rad]) at rest but for the noise of the
    three velocities (Gaussian or uniform, once per run or per trial), as the cart-pole's."""
    key = stream_key(seed, run, STREAM_INITIAL)
    c = trial if D[dp.INIT_PER_TRIAL] != 0.0 else 0
    sd_x, sd_t = D[dp.INIT_SD_XD], D[dp.INIT_SD_THD]
    if D[dp.INIT_UNIFORM] != 0.0:
        u1, u2 = uniform_pair(key, 2 * c)
        u3, _ = uniform_pair(key, 2 * c + 1)
        return (init[0], sd_x * (2.0 * u1 - 1.0), init[1], sd_t * (2.0 * u2 - 1.0), init[2], sd_t * (2.0 * u3 - 1.0))
    return (init[0], sd_x * normal(key, 3 * c), init[1], sd_t * normal(key, 3 * c + 1), init[2],
            sd_t * normal(key, 3 * c + 2))


@njit(cache=True, inline="always")
def input_scales(D, raw, out):
    """The divisors of the inputs a learner reads: the scaling ranges, or 1 for raw states."""
    for k in range(N_STATE):
        out[k] = 1.0 if raw else D[dp.R_X + k]


# What run_many fills, a row per run: status, trials, steps, weights (rho, w), the per-trial
# records (n, n_trials, REC_COLS; or 0 trials), zetas and the longest trial's steps.
Results = namedtuple("Results", "status trials steps weights recs zetas longest")


@njit(cache=True, nogil=True)
def run_one(P, D, grid, refl, ids, init, learned, rec):
    """One learning run (ids: (seed, run index)) from init = (x [m], theta1, theta2 [rad]) with the
    weights `learned` (a Learned; receives the final ones). rec (n_trials x REC_COLS, or 0 rows)
    receives the per-trial record. Returns (status, trials, total_steps, the longest trial's steps)."""
    centres, inv_widths, offsets, counts = grid
    grid = CriticGrid(centres, inv_widths, offsets, counts)
    n_e = centres.shape[0]
    n_f = scratch_size(counts, 0)
    b = StepBufs(np.empty(N_STATE), np.zeros(1), np.zeros(1), np.zeros(1),
                 AcBufs(np.empty(n_e), np.empty(n_e), np.empty(n_f), np.empty(n_f), np.empty(N_STATE), np.empty(N_STATE)))
    obs = (np.empty(N_STATE), np.empty(N_STATE))
    x0, x0_n = b.x0, b.x0_n  # stored through these names (a store through a record's field can be lost)
    rho, w, v, zeta = learned
    mp = mixer_params(P)
    lr = Learners(ico_params(P), ac_params(P), mp, refl, rho, w, Critic(v, grid, None), zeta)
    seed, run = ids
    key = stream_key(seed, run, STREAM_EXPLORATION)
    pl = plant_params(D)
    gain = D[dp.GAIN]
    max_steps, max_trials = int(D[dp.MAX_STEPS]), int(D[dp.MAX_TRIALS])
    ico_on, ac_on = P[S.ICO_ON] != 0.0, P[S.AC_ON] != 0.0
    zeta[0] = zeta[1] = mp.zeta
    switched = False
    mem = ac_mem(0.0)
    total = trial = longest = 0
    n_rec = rec.shape[0]
    while trial < max_trials:
        ico_act = ico_on and trial >= P[S.ICO_START]
        ac_active = ac_on and trial >= P[S.AC_START]
        if mp.comb == SEQUENTIAL:
            if not switched and trial >= mp.switch:
                handover(D, lr.ip.raw, lr.hp.actor_raw, rho, w)
                switched = True
            ico_act = ico_act and not switched
            ac_active = ac_active and switched
        g = Gates(ico_act, ac_active, mp.comb == ADAPTIVE and ico_act and ac_active, True, True, 1.0)
        s = initial_state(D, init, seed, run, trial)
        x0[0] = observe(s, D, obs[0], obs[1])
        mem = learners_begin(lr, g, b, obs, mem)
        steps, ok, diverged = 0, True, False
        while True:
            o_com, o_ico, o_rl, mem = learners_act(lr, g, b, obs, mem, key, total)
            F = gain * o_com
            if not math.isfinite(F):
                diverged = True
                break
            s, R, fail, fin = step(s, F, pl)
            total += 1
            steps += 1
            x0_n[0] = observe(s, D, obs[0], obs[1])
            _, mem = learners_learn(lr, g, b, obs, mem, R, fail, (o_ico, o_rl))
            if not fin:
                diverged = True
                break
            if fail:
                ok = False
                break
            if steps >= max_steps:
                break
        if trial < n_rec:
            record_weights(rec[trial], steps, rho, w, zeta)
        trial += 1
        longest = max(longest, steps)
        diverged = diverged or not finite_weights(rho, w)
        status = trial_result(diverged, ok, trial, max_trials)
        if status != RUNNING:
            return status, trial, total, longest
    return TRIAL_LIMIT, trial, total, longest


@njit(cache=True, inline="always")
def handover(D, ico_raw, actor_raw, rho, w):
    """The sequential combination's switch: ICO's weights become the actor's (core.mixer.ico_to_actor)."""
    s_ico, s_act = np.empty(N_STATE), np.empty(N_STATE)
    input_scales(D, ico_raw, s_ico)
    input_scales(D, actor_raw, s_act)
    ico_to_actor(rho, s_ico, s_act, w)


@njit(cache=True, nogil=True)
def run_many(P, D, grid, refl, seed, runs, inits, out):
    """Runs i = 0..n-1 from inits[i] = (x, theta1, theta2 [rad]) with run index runs[i], into the
    row i of each of out's arrays (a Results)."""
    status, trials, steps, weights, recs, zetas, longest = out
    Mb = n_bases(grid.counts)
    for i in range(runs.shape[0]):
        rho, w = np.zeros(N_STATE), np.zeros(N_STATE)
        status[i], trials[i], steps[i], longest[i] = run_one(P, D, grid, refl, (seed, runs[i]), (inits[i, 0], inits[i, 1], inits[i, 2]),
                                                             Learned(rho, w, np.zeros(Mb), zetas[i]), recs[i])
        weights[i, :N_STATE] = rho
        weights[i, N_STATE:] = w
