"""The compiled cart-pole learning run: trials from one initial condition until success or the
trial limit (Sec. 5.1), built from the core's equations."""
import math
from collections import namedtuple

import numpy as np
from numba import literally, njit

from ... import slots as S
from ...core.actor import actor_output
from ...core.critic import CriticGrid, Extras, n_bases, scratch_size
from ...core.ico import Reflexes, ico_output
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
from ...core.mixer import ADAPTIVE, SEQUENTIAL, ico_to_actor, mix
from ...core.noise import STREAM_EXPLORATION, STREAM_INITIAL, normal, stream_key, uniform_pair
from ...packing import ac_params, ico_params, mixer_params
from ...simd.borrow import borrowed, static_counts, static_offsets
from ..common import RUNNING, TRIAL_LIMIT, Learned
from .dynamics import RULE_SECOND_SUCCESS, failed, plant_params, reflex, scale, step, trial_result

# Columns of the per-trial record: steps, rho, w, and the combination's output weights.
REC_STEPS, REC_RHO, REC_W, REC_ZETA = 0, 1, 5, 9
REC_COLS = 11


@njit(cache=True, inline="always")
def observe(x, xd, th, thd, C, raw, scaled):
    raw[0] = x
    raw[1] = xd
    raw[2] = th
    raw[3] = thd
    clip = C[S.C_CLIP] != 0.0
    scaled[0] = scale(x, C[S.C_R_X], clip)
    scaled[1] = scale(xd, C[S.C_R_XD], clip)
    scaled[2] = scale(th, C[S.C_R_TH], clip)
    scaled[3] = scale(thd, C[S.C_R_THD], clip)


@njit(cache=True)
def initial_velocities(C, seed, run, trial):
    """Initial (x_dot, theta_dot): Gaussian or uniform noise, once per run or per trial."""
    key = stream_key(seed, run, STREAM_INITIAL)
    c = trial if C[S.C_INIT_PER_TRIAL] != 0.0 else 0
    if C[S.C_INIT_UNIFORM] != 0.0:
        u1, u2 = uniform_pair(key, c)
        return C[S.C_INIT_SD_XD] * (2.0 * u1 - 1.0), C[S.C_INIT_SD_THD] * (2.0 * u2 - 1.0)
    return C[S.C_INIT_SD_XD] * normal(key, 2 * c), C[S.C_INIT_SD_THD] * normal(key, 2 * c + 1)


# What run_many fills, a row per run: status, trials, steps, weights (rho, w), the per-trial
# records (n, n_trials, REC_COLS; or 0 trials), zetas, and the critic's bases at the end.
Results = namedtuple("Results", "status trials steps weights recs zetas bases")
# The scalar run's scratch: the critic's factors (outer and inner blocks and the added bases'
# activations) of the old and new state, the exponentials (old, new), the inputs (raw, scaled,
# ICO's, the actor's, the critic's), the reflex now and next, and the one ICO saw last.
Scratch = namedtuple("Scratch", "y_old y_new e_old e_new raw sc z ua uc x0 x0_n seen ext")


@njit(cache=True, nogil=True)
def run_one(P, C, grid, refl, ids, init, learned, rec, code):
    """One learning run (ids: (seed, run index)) from init = (x [m], theta [rad]) with the weights
    `learned` (a Learned of the starting weights, which receives the final ones; v has room for the
    bases added while learning, `n_added(P, counts)`). rec (n_trials x REC_COLS, or 0 rows)
    receives the per-trial record. Returns (status, trials, total_steps, the critic's bases at
    the end). code: the grid's shape_code (simd.borrow), or 0."""
    literally(code)
    centres, inv_widths, offsets, counts = grid
    v = learned.v
    Mb = n_bases(counts)
    K = v.shape[0] - Mb
    n_e = centres.shape[0]
    D = counts.shape[0]
    # The added bases' record (critic.Extras): their widths are the grid's at each dimension's
    # first centre, times add_width_scale.
    inv_w = np.empty(D)
    for d in range(D):
        inv_w[d] = inv_widths[offsets[d]] / P[S.ADD_WIDTH]
    ext = Extras(np.zeros((K, D)), inv_w, np.zeros(1, np.int64), np.zeros(1), P[S.ADD_ACT], P[S.ADD_TD])
    # Allocated and kept alive here, so that _run may use views of them without an owner.
    n_f = scratch_size(counts, K)
    scratch = Scratch(np.empty(n_f), np.empty(n_f), np.empty(n_e), np.empty(n_e), np.empty(4), np.empty(4),
                      np.empty(4), np.empty(4), np.empty(4), np.zeros(1), np.zeros(1), np.zeros(1), ext)
    status, trials, total = _run(P, C, grid, refl, ids, init, learned, rec, scratch, code)
    return status, trials, total, Mb + ext.n[0]


@njit(cache=True, inline="always")
def n_added(P, counts):
    """Room for the bases the critic adds while learning (actor_critic.add_bases): max_bases - M."""
    return max(0, int(P[S.MAX_BASES]) - n_bases(counts)) if P[S.ADD_BASES] != 0.0 else 0


@njit(cache=True, inline="always")
def input_scales(C, raw, out):
    """The divisors of the inputs a learner reads: the scaling ranges, or 1 for raw states."""
    out[0], out[1], out[2], out[3] = (1.0, 1.0, 1.0, 1.0) if raw else (C[S.C_R_X], C[S.C_R_XD], C[S.C_R_TH], C[S.C_R_THD])


@njit(cache=True, nogil=True)
def _run(P, C, grid, refl, ids, init, learned, rec, scratch, code):
    # ids: (seed, run index); init: (x, theta [rad]); scratch: a Scratch with the added bases' Extras.
    # Every array as a view without an owner (simd.borrow): no atomic reference counting in the step
    # loop (the caller keeps each array alive). With a shape code, the grid's shape is constant.
    literally(code)
    centres, inv_widths, offsets, counts = grid
    grid = CriticGrid(borrowed(centres), borrowed(inv_widths), static_offsets(code, offsets),
                      static_counts(code, counts))
    refl = Reflexes(borrowed(refl.rho0), borrowed(refl.mask))
    rho, w, v, zeta = learned
    P, C, rho, w, v, rec = borrowed(P), borrowed(C), borrowed(rho), borrowed(w), borrowed(v), borrowed(rec)
    y_old, y_new, e_old, e_new, raw, sc, z, ua, uc, x0, x0_n, seen, ext = scratch
    b = StepBufs(borrowed(z), borrowed(x0), borrowed(x0_n), borrowed(seen),
                 AcBufs(borrowed(e_old), borrowed(e_new), borrowed(y_old), borrowed(y_new), borrowed(uc), borrowed(ua)))
    obs = (borrowed(raw), borrowed(sc))
    # Stored through these names, not through b's fields (which a compiled store can lose).
    x0, x0_n = b.x0, b.x0_n
    ext = Extras(borrowed(ext.c), borrowed(ext.inv_w), borrowed(ext.n), borrowed(ext.amax), ext.act, ext.td)
    mp = mixer_params(P)
    lr = Learners(ico_params(P), ac_params(P), mp, refl, rho, w, Critic(v, grid, ext), zeta)
    seed, run = ids
    key = stream_key(seed, run, STREAM_EXPLORATION)
    pl = plant_params(C)
    gain, ref_x, ref_th = C[S.C_GAIN], C[S.C_REF_X], C[S.C_REF_TH]
    max_steps, max_trials = int(C[S.C_MAX_STEPS]), int(C[S.C_MAX_TRIALS])
    ico_on, ac_on = P[S.ICO_ON] != 0.0, P[S.AC_ON] != 0.0
    two_trial, for_good = C[S.C_TWO_TRIAL] != 0.0, int(C[S.C_TWO_TRIAL]) == RULE_SECOND_SUCCESS
    zeta[0] = zeta[1] = mp.zeta
    switched = False
    mem = ac_mem(0.0)
    total = trial = 0
    checking = False  # the two-trial rules' second trial: exploration and ICO learning off
    n_rec = rec.shape[0]
    while trial < max_trials:
        ico_act = ico_on and trial >= P[S.ICO_START]
        ac_active = ac_on and trial >= P[S.AC_START]
        if mp.comb == SEQUENTIAL:
            if not switched and not checking and trial >= mp.switch:
                handover(C, lr.ip.raw, lr.hp.actor_raw, rho, w)
                switched = True
            ico_act = ico_act and not switched
            ac_active = ac_active and switched
        g = Gates(ico_act, ac_active, mp.comb == ADAPTIVE and ico_act and ac_active, not checking, True,
                  0.0 if checking else 1.0)
        xd0, thd0 = initial_velocities(C, seed, run, trial)
        x, xd, th, thd = init[0], xd0, init[1], thd0
        observe(x, xd, th, thd, C, obs[0], obs[1])
        x0[0] = reflex(x, th, ref_x, ref_th)
        mem = learners_begin(lr, g, b, obs, mem)
        steps, ok, diverged = 0, True, False
        # No array variable is rebound inside the step loop: rebinding costs reference counting.
        while True:
            o_com, o_ico, o_rl, mem = learners_act(lr, g, b, obs, mem, key, total)
            F = gain * o_com
            if not math.isfinite(F):
                diverged = True
                break
            x, xd, th, thd, R, fail, fin = step(x, xd, th, thd, F, pl, True)
            total += 1
            steps += 1
            observe(x, xd, th, thd, C, obs[0], obs[1])
            x0_n[0] = reflex(x, th, ref_x, ref_th)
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
        diverged = diverged or not finite_weights(rho, w)
        status, checking = trial_result(diverged, ok, checking, two_trial, for_good, trial, max_trials)
        if status != RUNNING:
            return status, trial, total
    return TRIAL_LIMIT, trial, total


@njit(cache=True, inline="always")
def handover(C, ico_raw, actor_raw, rho, w):
    """The sequential combination's switch: ICO's weights become the actor's (core.mixer.ico_to_actor);
    from here the actor-critic learns alone."""
    s_ico, s_act = np.empty(4), np.empty(4)
    input_scales(C, ico_raw, s_ico)
    input_scales(C, actor_raw, s_act)
    ico_to_actor(rho, s_ico, s_act, w)


@njit(cache=True, nogil=True)
def run_many(P, C, grid, refl, seed, runs, inits, out, code):
    """Runs i = 0..n-1 from inits[i] = (x, theta [rad]) with run index runs[i], into the row i of
    each of out's arrays (a Results). code: shape_code(grid.counts)."""
    literally(code)
    # Written through names, not through the record's fields (see lane_kernel._lanes).
    status, trials, steps, weights, recs, zetas, bases = out
    Mb = n_bases(grid.counts) + n_added(P, grid.counts)
    for i in range(runs.shape[0]):
        rho, w = np.zeros(4), np.zeros(4)
        status[i], trials[i], steps[i], bases[i] = run_one(P, C, grid, refl, (seed, runs[i]), (inits[i, 0], inits[i, 1]),
                                                           Learned(rho, w, np.zeros(Mb), zetas[i]), recs[i], code)
        weights[i, :4] = rho
        weights[i, 4:] = w


@njit(cache=True)
def rollout(P, C, rho, w, rho0, init, steps, use_ico, use_rl, trace):
    """Fixed weights, no exploration, no learning, zero initial velocities (Figs. 9-11).
    trace[i] = (t, x, x_dot, theta, theta_dot, F applied from there); returns the number of steps
    taken (fewer than `steps` if the system failed)."""
    raw = np.empty(4)
    sc = np.empty(4)
    x0 = np.zeros(1)
    x, xd, th, thd = init[0], 0.0, init[1], 0.0
    dt = C[S.C_DT]
    pl = plant_params(C)
    for i in range(steps + 1):
        observe(x, xd, th, thd, C, raw, sc)
        x0[0] = reflex(x, th, C[S.C_REF_X], C[S.C_REF_TH])
        o_ico = ico_output(rho0, x0, rho, raw if P[S.ICO_RAW] != 0.0 else sc)
        o_rl = actor_output(0.0, w, raw if P[S.ACTOR_RAW] != 0.0 else sc)
        F = C[S.C_GAIN] * mix(o_ico, o_rl, use_ico, use_rl, P[S.ZETA], P[S.ZETA_ALONE] != 0.0)
        trace[i, 0] = i * dt
        trace[i, 1] = x
        trace[i, 2] = xd
        trace[i, 3] = th
        trace[i, 4] = thd
        trace[i, 5] = F
        if i == steps or (i > 0 and failed(x, th, C[S.C_X_LIM], C[S.C_TH_LIM])):
            trace[i, 5] = 0.0
            return i
        x, xd, th, thd, _, _, _ = step(x, xd, th, thd, F, pl, True)
    return steps
