"""The compiled cart-pole learning run: trials from one initial condition until success or the
trial limit (Sec. 5.1), built from the core's equations."""
import math
from collections import namedtuple

import numpy as np
from numba import literally, njit

from ... import params as L
from ...core.actor import actor_output
from ...core.critic import Extras, n_bases, scratch_size
from ...core.ico import BEFORE_STEP, ico_output
from ...core.learners import ac_begin, ac_learn, act, ico_learn, ico_learn_seen
from ...core.mixer import ADAPTIVE, SEQUENTIAL, adapt_signal, adapt_zeta, ico_to_actor, mix, zeta_total
from ...core.noise import STREAM_EXPLORATION, STREAM_INITIAL, normal, stream_key, uniform_pair
from ...core.td import TIMING_PROGRAM
from ...params import ac_params, combination_params, explore_params, mixer_params
from ...simd.borrow import borrowed, static_counts, static_offsets
from ..common import RUNNING, TRIAL_LIMIT, Learned, pick
from .dynamics import failed, plant_params, reflex, scale, step, trial_result

# Columns of the per-trial record: steps, rho, w, and the combination's output weights.
REC_STEPS, REC_RHO, REC_W, REC_ZETA = 0, 1, 5, 9
REC_COLS = 11


@njit(cache=True, inline="always")
def observe(x, xd, th, thd, P, raw, scaled):
    raw[0] = x
    raw[1] = xd
    raw[2] = th
    raw[3] = thd
    clip = P[L.CLIP] != 0.0
    scaled[0] = scale(x, P[L.R_X], clip)
    scaled[1] = scale(xd, P[L.R_XD], clip)
    scaled[2] = scale(th, P[L.R_TH], clip)
    scaled[3] = scale(thd, P[L.R_THD], clip)


@njit(cache=True)
def initial_velocities(P, seed, run, trial):
    """Initial (x_dot, theta_dot): Gaussian or uniform noise, once per run or per trial."""
    key = stream_key(seed, run, STREAM_INITIAL)
    c = trial if P[L.INIT_PER_TRIAL] != 0.0 else 0
    if P[L.INIT_UNIFORM] != 0.0:
        u1, u2 = uniform_pair(key, c)
        return P[L.INIT_SD_XD] * (2.0 * u1 - 1.0), P[L.INIT_SD_THD] * (2.0 * u2 - 1.0)
    return P[L.INIT_SD_XD] * normal(key, 2 * c), P[L.INIT_SD_THD] * normal(key, 2 * c + 1)


# What run_many fills, a row per run: status, trials, steps, weights (rho, w), the per-trial
# records (n, n_trials, REC_COLS; or 0 trials), zetas, and the critic's bases at the end.
Results = namedtuple("Results", "status trials steps weights recs zetas bases")
# The scalar run's scratch: the critic's factors (outer and inner blocks and the added bases'
# activations) of the old and new state, the exponentials (old, new), the inputs (raw, scaled,
# ICO's, the actor's, the critic's), the reflex now and next, and the one ICO saw last.
Scratch = namedtuple("Scratch", "y_old y_new e_old e_new raw sc z ua uc x0 x0_n seen")


@njit(cache=True, nogil=True)
def run_one(P, grid, refl, seed, run, x_init, th_init, learned, rec, code):
    """One learning run from (x_init [m], th_init [rad]) with the weights `learned` (a Learned of
    the starting weights, which receives the final ones; v has room for the bases added while
    learning, `n_added(P, counts)`). rec (n_trials x REC_COLS, or 0 rows)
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
        inv_w[d] = inv_widths[offsets[d]] / P[L.ADD_WIDTH]
    ext = Extras(np.zeros((K, D)), inv_w, np.zeros(1, np.int64), np.zeros(1), P[L.ADD_ACT], P[L.ADD_TD])
    # Allocated and kept alive here, so that _run may use views of them without an owner.
    n_f = scratch_size(counts, K)
    scratch = Scratch(np.empty(n_f), np.empty(n_f), np.empty(n_e), np.empty(n_e), np.empty(4), np.empty(4),
                      np.empty(4), np.empty(4), np.empty(4), np.zeros(1), np.zeros(1), np.zeros(1))
    status, trials, total = _run(P, grid, refl, seed, run, x_init, th_init, learned, rec, scratch, ext, code)
    return status, trials, total, Mb + ext.n[0]


@njit(cache=True, inline="always")
def n_added(P, counts):
    """Room for the bases the critic adds while learning (actor_critic.add_bases): max_bases - M."""
    return max(0, int(P[L.MAX_BASES]) - n_bases(counts)) if P[L.ADD_BASES] != 0.0 else 0


@njit(cache=True, inline="always")
def input_scales(P, raw, out):
    """The divisors of the inputs a learner reads: the scaling ranges, or 1 for raw states."""
    out[0], out[1], out[2], out[3] = (1.0, 1.0, 1.0, 1.0) if raw else (P[L.R_X], P[L.R_XD], P[L.R_TH], P[L.R_THD])


@njit(cache=True, nogil=True)
def _run(P, grid, refl, seed, run, x_init, th_init, learned, rec, scratch, ext, code):
    # Every array as a view without an owner (simd.borrow): no atomic reference counting in
    # the step loop. The caller keeps each array alive. With a shape code, the grid's counts
    # and offsets are constants.
    literally(code)
    centres, inv_widths, offsets, counts = grid
    rho0, mask = refl
    rho, w, v, zeta = learned
    offsets, counts = static_offsets(code, offsets), static_counts(code, counts)
    P, centres, inv_widths = borrowed(P), borrowed(centres), borrowed(inv_widths)
    rho0, mask, rho, w, v, rec = (borrowed(rho0), borrowed(mask), borrowed(rho), borrowed(w),
                                  borrowed(v), borrowed(rec))
    y_old, y_new, e_old, e_new, raw, sc, z, ua, uc, x0, x0_n, seen = scratch
    y_old, y_new, e_old, e_new = borrowed(y_old), borrowed(y_new), borrowed(e_old), borrowed(e_new)
    raw, sc, z, ua, uc = borrowed(raw), borrowed(sc), borrowed(z), borrowed(ua), borrowed(uc)
    x0, x0_n, seen = borrowed(x0), borrowed(x0_n), borrowed(seen)
    ext = Extras(borrowed(ext.c), borrowed(ext.inv_w), borrowed(ext.n), borrowed(ext.amax), ext.act, ext.td)
    inv_z = 0.0
    key = stream_key(seed, run, STREAM_EXPLORATION)
    pl = plant_params(P)
    gain, ref_x, ref_th = P[L.GAIN], P[L.REF_X], P[L.REF_TH]
    max_steps = int(P[L.MAX_STEPS])
    max_trials = int(P[L.MAX_TRIALS])
    ico_on, ac_on = P[L.ICO_ON] != 0.0, P[L.AC_ON] != 0.0
    ico_raw, actor_raw, critic_raw = P[L.ICO_RAW] != 0.0, P[L.ACTOR_RAW] != 0.0, P[L.CRITIC_RAW] != 0.0
    mu, rule, thresh = P[L.MU], int(P[L.RULE]), P[L.THRESH]
    before = int(P[L.ICO_TIMING]) == BEFORE_STEP
    prune = P[L.PRUNE]
    xp, mx = explore_params(P), mixer_params(P)
    two_trial, for_good = P[L.TWO_TRIAL] != 0.0, int(P[L.TWO_TRIAL]) == L.RULE_SECOND_SUCCESS
    hp = ac_params(P)
    program = hp.timing == TIMING_PROGRAM
    comb, switch, eta, signal = combination_params(P)
    zeta[0] = zeta[1] = mx[0]
    z_total = zeta_total(mx[0])
    switched = False
    s_sig = 0.0
    total = 0
    trial = 0
    checking = False  # the two-trial rules' second trial: exploration and ICO learning off
    n_rec = rec.shape[0]
    while trial < max_trials:
        ico_act = ico_on and trial >= P[L.ICO_START]
        ac_active = ac_on and trial >= P[L.AC_START]
        if comb == SEQUENTIAL:
            if not switched and not checking and trial >= switch:
                # ICO's weights become the actor's; from here the actor-critic learns alone.
                s_ico, s_act = np.empty(4), np.empty(4)
                input_scales(P, ico_raw, s_ico)
                input_scales(P, actor_raw, s_act)
                ico_to_actor(rho, s_ico, s_act, w)
                switched = True
            ico_act = ico_act and not switched
            ac_active = ac_active and switched
        weighted = comb == ADAPTIVE and ico_act and ac_active
        xd0, thd0 = initial_velocities(P, seed, run, trial)
        x, xd, th, thd = x_init, xd0, th_init, thd0
        observe(x, xd, th, thd, P, raw, sc)
        x0[0] = reflex(x, th, ref_x, ref_th)
        V = 0.0
        if ac_active:
            pick(raw, sc, critic_raw, uc)
            inv_z, V = ac_begin(v, uc, centres, inv_widths, offsets, counts, prune, e_old, y_old,
                                hp.timing, ext)
        e_filt = 0.0
        steps = 0
        ok = True
        diverged = False
        explore = 0.0 if checking else 1.0
        # No array variable is rebound inside the step loop: rebinding costs reference counting.
        while True:
            pick(raw, sc, ico_raw, z)
            pick(raw, sc, actor_raw, ua)
            o_com, o_ico, o_rl, eps, n, e_filt, sigma = act(rho0, x0, rho, z, ico_act, key, total, V, w, ua, e_filt,
                                                            s_sig, explore, ac_active, xp, mx, weighted, zeta)
            if before:  # the authors' program: Eq. 2 at this state, before its step, after O_ICO
                ico_learn_seen(rho, z, seen, x0, mask, mu, rule, thresh, ico_act and not checking)
            F = gain * o_com
            if not math.isfinite(F):
                diverged = True
                break
            x, xd, th, thd, R, fail, fin = step(x, xd, th, thd, F, pl, True)
            total += 1
            steps += 1
            observe(x, xd, th, thd, P, raw, sc)
            delta = 0.0
            if ac_active:
                pick(raw, sc, critic_raw, uc)
                if program:
                    pick(raw, sc, actor_raw, ua)
                delta, V, s_sig, inv_z = ac_learn(
                    v, w, e_old, inv_z, e_new, y_old, y_new, uc, centres, inv_widths, offsets,
                    counts, prune, ua, R, fail, V, eps, sigma, s_sig, True, True, hp, ext)
            x0_n[0] = reflex(x, th, ref_x, ref_th)
            if ico_act and not checking and not before:
                ico_learn(rho, z, x0, x0_n, mask, mu, rule, thresh)
            if weighted and not checking:
                zeta[0], zeta[1] = adapt_zeta(zeta[0], zeta[1], o_ico, o_rl, adapt_signal(signal, R, x0_n, delta),
                                              eta, z_total)
            x0[0] = x0_n[0]
            if not fin:
                diverged = True
                break
            if fail:
                ok = False
                break
            if steps >= max_steps:
                break
        if trial < n_rec:
            rec[trial, REC_STEPS] = steps
            for k in range(4):
                rec[trial, REC_RHO + k] = rho[k]
                rec[trial, REC_W + k] = w[k]
            rec[trial, REC_ZETA] = zeta[0]
            rec[trial, REC_ZETA + 1] = zeta[1]
        trial += 1
        for k in range(4):
            if not (math.isfinite(rho[k]) and math.isfinite(w[k])):
                diverged = True
        status, checking = trial_result(diverged, ok, checking, two_trial, for_good, trial, max_trials)
        if status != RUNNING:
            return status, trial, total
    return TRIAL_LIMIT, trial, total


@njit(cache=True, nogil=True)
def run_many(P, grid, refl, seed, runs, inits, out, code):
    """Runs i = 0..n-1 from inits[i] = (x, theta [rad]) with run index runs[i], into the row i of
    each of out's arrays (a Results). code: shape_code(grid.counts)."""
    literally(code)
    # Written through names, not through the record's fields (see lane_kernel._lanes).
    status, trials, steps, weights, recs, zetas, bases = out
    Mb = n_bases(grid.counts) + n_added(P, grid.counts)
    for i in range(runs.shape[0]):
        rho, w = np.zeros(4), np.zeros(4)
        status[i], trials[i], steps[i], bases[i] = run_one(P, grid, refl, seed, runs[i], inits[i, 0], inits[i, 1],
                                                           Learned(rho, w, np.zeros(Mb), zetas[i]), recs[i], code)
        weights[i, :4] = rho
        weights[i, 4:] = w


@njit(cache=True)
def rollout(P, rho, w, rho0, x_init, th_init, steps, use_ico, use_rl, trace):
    """Fixed weights, no exploration, no learning, zero initial velocities (Figs. 9-11).
    trace[i] = (t, x, x_dot, theta, theta_dot, F applied from there); returns the number of steps
    taken (fewer than `steps` if the system failed)."""
    raw = np.empty(4)
    sc = np.empty(4)
    x0 = np.zeros(1)
    x, xd, th, thd = x_init, 0.0, th_init, 0.0
    dt = P[L.DT]
    pl = plant_params(P)
    for i in range(steps + 1):
        observe(x, xd, th, thd, P, raw, sc)
        x0[0] = reflex(x, th, P[L.REF_X], P[L.REF_TH])
        o_ico = ico_output(rho0, x0, rho, raw if P[L.ICO_RAW] != 0.0 else sc)
        o_rl = actor_output(0.0, w, raw if P[L.ACTOR_RAW] != 0.0 else sc)
        F = P[L.GAIN] * mix(o_ico, o_rl, use_ico, use_rl, P[L.ZETA], P[L.ZETA_ALONE] != 0.0)
        trace[i, 0] = i * dt
        trace[i, 1] = x
        trace[i, 2] = xd
        trace[i, 3] = th
        trace[i, 4] = thd
        trace[i, 5] = F
        if i == steps or (i > 0 and failed(x, th, P[L.X_LIM], P[L.TH_LIM])):
            trace[i, 5] = 0.0
            return i
        x, xd, th, thd, _, _, _ = step(x, xd, th, thd, F, pl, True)
    return steps
