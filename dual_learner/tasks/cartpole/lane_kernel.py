"""Four cart-pole learning runs side by side in one thread, one per SIMD lane.

The runs are independent, so their RK4 steps and critic updates can share vector instructions.
Each lane performs exactly the operations of `kernel._run` for its run, in the same order (but
for the critic's weight update under the paper's timing, which waits until the next step's RK4
and still comes before v is next read): the
scalar kernel's functions run on `simd.lanes` values (written with `simd.generic`, where a
float's branch is a lane's select). RK4, the scaling, the reflex and the failure test
(`dynamics`); Eqs. 1 to 10 and the learner's step (`core`), the critic's arrays holding one row
per entry and one lane per run, the updates of Eqs. 2 and 5 masked lane by lane; the trial's
result. So every result is bitwise that of `kernel.run_many`; `test/test_lanes.py` checks it.
The exploration noise is drawn lane by lane (`core.noise`), and the ends of trials and runs are
handled lane by lane. A lane whose run ends takes the next run of the batch; at the end of a
batch lanes stand idle.

Covered: learners switched on from the first trial, one reflex, a four-dimensional critic grid
with a static shape (every option of the learners, the authors' program's included). `eligible`
says whether a configuration is; the sweep runs the others (Fig. 12's late starts) with
`kernel.run_many`.
"""
import math
from collections import namedtuple

import numpy as np
from numba import literally, njit

from ... import slots as S
from ...core.critic import CriticGrid, critic_update, n_bases, scratch_size
from ...core.ico import Reflexes
from ...core.learners import AcBufs, AcMem, Critic, ac_act, ac_begin, ac_learn, ac_learn_deferred, ico_act, ico_learn, mixer_out
from ...core.noise import DRAW_SUM12, STREAM_EXPLORATION, box_muller, stream_key, sum12, uniform_pair
from ...core.td import TIMING_PROGRAM
from ...packing import ac_params, ico_params, mixer_params
from ...simd import lanes
from ...simd.borrow import borrowed, static_counts, static_offsets
from ...simd.generic import put_weight, weight
from ..common import RUNNING
from .dynamics import RULE_SECOND_SUCCESS, plant_params, reflex, scale, step, trial_result
from .kernel import REC_RHO, REC_STEPS, REC_W, REC_ZETA, Results, initial_velocities

W = lanes.WIDTH


def eligible(P, counts, code, rho0):
    """Whether run_lanes covers this configuration (else use kernel.run_many)."""
    return (code != 0 and len(counts) == 4 and P[S.ICO_START] == 0.0 and P[S.AC_START] == 0.0
            and len(rho0) == 1 and P[S.COMB] == 0.0  # the parallel combination only
            and P[S.ADD_BASES] == 0.0)  # per-run basis counts: one run at a time


# The four lanes' scratch: the critic's weights (a row per basis, a lane per run), the
# exponentials (old, new, of new trials' first states), the factors (old, new, of new trials'
# first states, and those of the deferred update), ICO's and the actor's weights, the per-lane
# integers (rows I_*) and the noise keys.
LaneScratch = namedtuple("LaneScratch", "v e_old e_new e_tmp f_old f_new f_tmp f_pend rho w ist keys")
# Per lane from step to step: the state, its scaled observation, the reflex, the actor-critic's
# values (core.learners.AcMem), the exploration switch, 1.0 outside the second trial of the
# two-trial rule, 1.0 for a lane with a run, the reflex ICO saw last (before_step).
LaneState = namedtuple("LaneState", "x xd th thd s0 s1 s2 s3 x0 mem explore notcheck active seen")
# The run's constants the three stages read, from P once: the plant's, the learners'
# (core.learners.IcoParams, AcParams, MixParams) and the lanes' own.
LaneConsts = namedtuple("LaneConsts", "pl gain ref_x ref_th r_x r_xd r_th r_thd clip max_steps max_trials ico_on "
                                      "ac_on ip hp mp two_trial for_good program deferred n_kept")


@njit(cache=True, nogil=True)
def run_lanes(P, C, grid, refl, seed, runs, inits, out, busy, code):
    """`kernel.run_many` with the same arguments and results (but zetas and bases, which the
    parallel sum leaves as they are), four runs at a time; busy[0] gains the lane steps that
    stepped a run, busy[1] the lane steps there were (WIDTH a step)."""
    literally(code)
    Mb = n_bases(grid.counts)
    n_e = grid.centres.shape[0]
    n_f = scratch_size(grid.counts, 0)
    # Per-entry arrays hold one row per entry, one lane per run. Scratch, allocated and kept alive
    # here so that _lanes may use views without an owner.
    sc = LaneScratch(np.zeros((Mb, W)), np.zeros((n_e, W)), np.zeros((n_e, W)), np.zeros((n_e, W)),
                     np.zeros((n_f, W)), np.zeros((n_f, W)), np.zeros((n_f, W)), np.zeros((n_f, W)),
                     np.zeros((4, W)), np.zeros((4, W)), np.zeros((5, W), np.int64), np.zeros(W, np.uint64))
    _lanes(P, C, grid, refl, (seed, runs, inits), out, sc, busy, code)


# Rows of the per-lane integers.
I_RUN, I_TRIAL, I_STEPS, I_TOTAL, I_CHECK = range(5)
ENDS_FAILED, ENDS_DIVERGED, ENDS_LIMIT = 1, 2, 3
PARK = (0.1, 0.1, 0.01, 0.1)


@njit(cache=True, inline="always")
def _observe(x, xd, th, thd, r_x, r_xd, r_th, r_thd, clip):
    """kernel.observe's scaled inputs on Lanes (the raw ones are the state itself)."""
    return scale(x, r_x, clip), scale(xd, r_xd, clip), scale(th, r_th, clip), scale(thd, r_thd, clip)


@njit(cache=True, inline="always")
def _consts(P, C, counts, Mb):
    hp = ac_params(P)
    program = hp.timing == TIMING_PROGRAM
    # What value_of of a state leaves in f for the next step: the factors, or with pruning all M
    # activations.
    n_kept = Mb if hp.prune > 0.0 else counts[0] * counts[1] + counts[2] * counts[3]
    # The paper's timing without pruning: the critic's update of each step waits (g_pend, the
    # factors in f_pend) until the next step's RK4, which it does not feed, and the factor
    # buffers are swapped rather than copied. It runs before v is next read: the next value of
    # x', or a new trial's first value, or a new run's v = 0.
    deferred = hp.prune == 0.0 and not program
    return LaneConsts(plant_params(C), C[S.C_GAIN], C[S.C_REF_X], C[S.C_REF_TH], C[S.C_R_X], C[S.C_R_XD], C[S.C_R_TH], C[S.C_R_THD],
                      C[S.C_CLIP] != 0.0, int(C[S.C_MAX_STEPS]), int(C[S.C_MAX_TRIALS]), P[S.ICO_ON] != 0.0,
                      P[S.AC_ON] != 0.0, ico_params(P), hp, mixer_params(P), C[S.C_TWO_TRIAL] != 0.0,
                      int(C[S.C_TWO_TRIAL]) == RULE_SECOND_SUCCESS, program, deferred, n_kept)


@njit(cache=True, inline="always")
def _refill(C, batch, c, st, sc, nxt, n_active):
    """Free lanes take the next run of batch = (seed, runs, inits); lanes between trials start one.
    Returns the lanes' state, the lanes that start a trial, the next run to take and the lanes
    with a run."""
    seed, runs, inits = batch
    vL, rhoA, wA, ist, keys = sc.v, sc.rho, sc.w, sc.ist, sc.keys
    zero = lanes.splat(0.0)
    starting = zero
    x, xd, th, thd, x0, mem = st.x, st.xd, st.th, st.thd, st.x0, st.mem
    V, e_filt, s_sig = mem.V, mem.e_filt, mem.s
    explore, notcheck, active, seen = st.explore, st.notcheck, st.active, st.seen
    n_runs = runs.shape[0]
    Mb = vL.shape[0]
    for k in range(W):
        if ist[I_RUN, k] < 0 and nxt < n_runs:
            i = nxt
            nxt += 1
            n_active += 1
            ist[I_RUN, k] = i
            ist[I_TRIAL, k] = 0
            ist[I_TOTAL, k] = 0
            ist[I_CHECK, k] = 0
            ist[I_STEPS, k] = -1
            keys[k] = stream_key(seed, runs[i], STREAM_EXPLORATION)
            for q in range(4):
                rhoA[q, k] = 0.0
                wA[q, k] = 0.0
            for j in range(Mb):
                vL[j, k] = 0.0
            s_sig = lanes.with_lane(s_sig, k, 0.0)
            seen = lanes.with_lane(seen, k, 0.0)
            active = lanes.with_lane(active, k, 1.0)
        if ist[I_RUN, k] >= 0 and ist[I_STEPS, k] < 0:
            i = ist[I_RUN, k]
            xd0, thd0 = initial_velocities(C, seed, runs[i], ist[I_TRIAL, k])
            x = lanes.with_lane(x, k, inits[i, 0])
            xd = lanes.with_lane(xd, k, xd0)
            th = lanes.with_lane(th, k, inits[i, 1])
            thd = lanes.with_lane(thd, k, thd0)
            x0 = lanes.with_lane(x0, k, reflex(inits[i, 0], inits[i, 1], c.ref_x, c.ref_th))
            V = lanes.with_lane(V, k, 0.0)
            e_filt = lanes.with_lane(e_filt, k, 0.0)
            check = ist[I_CHECK, k] != 0
            explore = lanes.with_lane(explore, k, 0.0 if check else 1.0)
            notcheck = lanes.with_lane(notcheck, k, 0.0 if check else 1.0)
            ist[I_STEPS, k] = 0
            starting = lanes.with_lane(starting, k, 1.0)
    mem = AcMem(V, mem.inv_z, e_filt, s_sig, mem.eps, mem.sigma, mem.n)
    st = LaneState(x, xd, th, thd, st.s0, st.s1, st.s2, st.s3, x0, mem, explore, notcheck, active, seen)
    return st, starting, nxt, n_active


@njit(cache=True, inline="always")
def _retire(st, c, stepping, fail, fin, rhoA, wA, ist, out):
    """Ends of trials and runs, lane by lane: the trial's record, the run's result; a lane whose
    run ended is parked. Returns the lanes' state, whether a trial ended, and the lanes with a run
    less those that ended."""
    x, xd, th, thd, active = st.x, st.xd, st.th, st.thd, st.active
    status, trials, steps, weights, recs = out.status, out.trials, out.steps, out.weights, out.recs
    n_rec = recs.shape[1]
    ended = False
    retired = 0
    for k in range(W):
        if ist[I_RUN, k] < 0:
            continue
        if lanes.lane(stepping, k) == 0.0:
            ends = ENDS_DIVERGED
        else:
            ist[I_TOTAL, k] += 1
            ist[I_STEPS, k] += 1
            if lanes.lane(fin, k) == 0.0:
                ends = ENDS_DIVERGED
            elif lanes.lane(fail, k) != 0.0:
                ends = ENDS_FAILED
            elif ist[I_STEPS, k] >= c.max_steps:
                ends = ENDS_LIMIT
            else:
                continue
        ended = True
        i = ist[I_RUN, k]
        trial = ist[I_TRIAL, k]
        if trial < n_rec:
            recs[i, trial, REC_STEPS] = ist[I_STEPS, k]
            for q in range(4):
                recs[i, trial, REC_RHO + q] = rhoA[q, k]
                recs[i, trial, REC_W + q] = wA[q, k]
            recs[i, trial, REC_ZETA] = recs[i, trial, REC_ZETA + 1] = c.mp.zeta  # the parallel sum's zeta
        trial += 1
        ist[I_TRIAL, k] = trial
        ist[I_STEPS, k] = -1
        diverged = ends == ENDS_DIVERGED
        for q in range(4):
            if not (math.isfinite(rhoA[q, k]) and math.isfinite(wA[q, k])):
                diverged = True
        result, chk = trial_result(diverged, ends == ENDS_LIMIT, ist[I_CHECK, k] != 0, c.two_trial, c.for_good,
                                   trial, c.max_trials)
        ist[I_CHECK, k] = 1 if chk else 0
        if result != RUNNING:
            status[i] = result
            trials[i] = trial
            steps[i] = ist[I_TOTAL, k]
            for q in range(4):
                weights[i, q] = rhoA[q, k]
                weights[i, 4 + q] = wA[q, k]
            ist[I_RUN, k] = -1
            retired += 1
            active = lanes.with_lane(active, k, 0.0)
            x, xd = lanes.with_lane(x, k, PARK[0]), lanes.with_lane(xd, k, PARK[1])
            th, thd = lanes.with_lane(th, k, PARK[2]), lanes.with_lane(thd, k, PARK[3])
    st = LaneState(x, xd, th, thd, st.s0, st.s1, st.s2, st.s3, st.x0, st.mem, st.explore, st.notcheck, active,
                   st.seen)
    return st, ended, retired


@njit(cache=True, inline="always")
def _step(c, grid, refl, sc, st, starting, pending, g_pend):
    """One step of every lane: a new trial's first value (ac_begin), ICO's, the actor-critic's and
    the mixer's step at the state (core.learners: ico_act, ac_act, mixer_out), the plant's step,
    the learners' steps over the transition (ac_learn or ac_learn_deferred, ico_learn). Returns
    the scratch (the deferred update's buffers swapped), the lanes' state, the lanes that stepped,
    failed and stayed finite, and the deferred critic update (pending, g_pend)."""
    vL, e_old, e_new, e_tmp, f_old, f_new, f_tmp, f_pend, rhoA, wA, ist, keys = sc
    ip, hp, mp = c.ip, c.hp, c.mp
    cr = Critic(vL, grid, None)
    zero = lanes.splat(0.0)
    x, xd, th, thd, s0, s1, s2, s3 = st.x, st.xd, st.th, st.thd, st.s0, st.s1, st.s2, st.s3
    x0, mem, seen = st.x0, st.mem, st.seen
    explore, notcheck, active = st.explore, st.notcheck, st.active
    if lanes.any_set(starting):
        s0, s1, s2, s3 = _observe(x, xd, th, thd, c.r_x, c.r_xd, c.r_th, c.r_thd, c.clip)
        if c.ac_on:
            # ac_begin of the new trials' first states, kept only in their lanes.
            uc = (x, xd, th, thd) if hp.critic_raw else (s0, s1, s2, s3)
            m = ac_begin(hp, cr, uc, e_tmp, f_tmp, mem)
            for j in range(grid.centres.shape[0]):
                put_weight(e_old, j, lanes.where(starting, weight(e_tmp, j), weight(e_old, j)))
            for j in range(c.n_kept):
                put_weight(f_old, j, lanes.where(starting, weight(f_tmp, j), weight(f_old, j)))
            mem = AcMem(lanes.where(starting, m.V, mem.V), lanes.where(starting, m.inv_z, mem.inv_z), mem.e_filt,
                        mem.s, mem.eps, mem.sigma, mem.n)
    # Inputs of ICO (z) and of the actor (ua).
    z = (x, xd, th, thd) if ip.raw else (s0, s1, s2, s3)
    ua = (x, xd, th, thd) if hp.actor_raw else (s0, s1, s2, s3)
    o_ico = zero
    if c.ico_on:
        o_ico, seen = ico_act(ip, refl, rhoA, z, (x0,), (seen,), True, lanes.where(notcheck, active, 0.0))
        seen = seen[0]
    o_rl = zero
    if c.ac_on:
        o_rl, mem = ac_act(hp, wA, ua, mem, _draws(hp, ist, keys), explore)
    F = c.gain * mixer_out(mp, o_ico, o_rl, c.ico_on, c.ac_on, False, (mp.zeta, mp.zeta))  # the parallel sum only
    # A lane whose F is not finite ends its run before the step (as kernel._run).
    stepping = lanes.where(active, lanes.finite(F), 0.0)
    F = lanes.where(stepping, F, 0.0)
    x, xd, th, thd, R, fail, fin = step(x, xd, th, thd, F, c.pl, stepping)
    if pending:
        critic_update(vL, g_pend, f_pend, grid.counts, hp.prune)
        pending = False
    s0, s1, s2, s3 = _observe(x, xd, th, thd, c.r_x, c.r_xd, c.r_th, c.r_thd, c.clip)
    if c.ac_on:
        # The actor learns in the lanes that stepped; with the inputs of x' under the program's timing.
        uc = (x, xd, th, thd) if hp.critic_raw else (s0, s1, s2, s3)
        if c.program:
            ua = (x, xd, th, thd) if hp.actor_raw else (s0, s1, s2, s3)
        if c.deferred:
            _, mem, g_pend = ac_learn_deferred(hp, cr, wA, AcBufs(e_old, e_new, f_old, f_new, uc, ua), mem, R, fail,
                                               stepping)
            pending = True
            f_pend, f_old, f_new = f_old, f_new, f_pend
            e_old, e_new = e_new, e_old
        else:
            _, mem = ac_learn(hp, cr, wA, AcBufs(e_old, e_new, f_old, f_new, uc, ua), mem, R, fail, True, stepping)
    x0n = reflex(x, th, c.ref_x, c.ref_th)
    if c.ico_on:
        # Eq. 2 where the rule lets it learn, outside two-trial checks.
        ico_learn(ip, refl, rhoA, z, (x0,), (x0n,), lanes.where(notcheck, stepping, 0.0))
    sc = LaneScratch(vL, e_old, e_new, e_tmp, f_old, f_new, f_tmp, f_pend, rhoA, wA, ist, keys)
    # eps, sigma and the draw live within a step: not carried to the next (fewer values in registers).
    mem = AcMem(mem.V, mem.inv_z, mem.e_filt, mem.s, zero, zero, zero)
    st = LaneState(x, xd, th, thd, s0, s1, s2, s3, x0n, mem, explore, notcheck, active, seen)
    return sc, st, stepping, fail, fin, pending, g_pend


@njit(cache=True, inline="always")
def _draws(hp, ist, keys):
    """Each lane's unit draw (idle lanes: arguments inside log's and cos's inline ranges): the
    uniforms lane by lane and Box-Muller on the four at once, or the program's sum of twelve lane
    by lane."""
    if hp.xp.unit == DRAW_SUM12:
        n = lanes.splat(0.0)
        for k in range(W):
            if ist[I_RUN, k] >= 0:
                n = lanes.with_lane(n, k, sum12(keys[k], ist[I_TOTAL, k]))
        return n
    u1, u2 = lanes.splat(1.0), lanes.splat(0.25)
    for k in range(W):
        if ist[I_RUN, k] >= 0:
            a, b = uniform_pair(keys[k], ist[I_TOTAL, k])
            u1, u2 = lanes.with_lane(u1, k, a), lanes.with_lane(u2, k, b)
    return box_muller(u1, u2)


@njit(cache=True, nogil=True)
def _lanes(P, C, grid, refl, batch, out, sc, busy, code):
    # batch: (seed, the runs' indices, their initial conditions)
    literally(code)
    # Every array as a view without an owner (simd.borrow); with a shape code, the grid's counts
    # and offsets are constants.
    centres, inv_widths, offsets, counts = grid
    grid = CriticGrid(borrowed(centres), borrowed(inv_widths), static_offsets(code, offsets),
                      static_counts(code, counts))
    refl = Reflexes(borrowed(refl.rho0), borrowed(refl.mask))
    seed, runs, inits = batch
    P, C, runs, inits = borrowed(P), borrowed(C), borrowed(runs), borrowed(inits)
    out = Results(borrowed(out.status), borrowed(out.trials), borrowed(out.steps), borrowed(out.weights),
                  borrowed(out.recs), out.zetas, out.bases)
    sc = LaneScratch(borrowed(sc.v), borrowed(sc.e_old), borrowed(sc.e_new), borrowed(sc.e_tmp), borrowed(sc.f_old),
                     borrowed(sc.f_new), borrowed(sc.f_tmp), borrowed(sc.f_pend), borrowed(sc.rho), borrowed(sc.w),
                     borrowed(sc.ist), borrowed(sc.keys))
    # The arrays written here are bound to names: a store through the record's field
    # (`sc.ist[i, k] = x`) was lost in this function as compiled (the lanes never started).
    vL, rhoA, wA, ist = sc.v, sc.rho, sc.w, sc.ist
    c = _consts(P, C, grid.counts, vL.shape[0])
    pending = False
    ended = True  # a lane has ended a trial (or has no run yet): lanes to start or refill
    g_pend = lanes.splat(0.0)
    zero = lanes.splat(0.0)
    # Idle lanes keep a parked state (not stepped; its values avoid the arguments, such as sin(0)
    # and exp(-0), that send exp, sin and cos to libm).
    st = LaneState(lanes.splat(PARK[0]), lanes.splat(PARK[1]), lanes.splat(PARK[2]), lanes.splat(PARK[3]),
                   zero, zero, zero, zero, zero, AcMem(zero, zero, zero, zero, zero, zero, zero), zero, zero, zero, zero)
    nxt = 0
    n_active = 0
    lane_steps = loops = 0
    for k in range(W):
        ist[I_RUN, k] = -1
    while True:
        starting = zero
        if ended:
            # Refill, after the pending update: a new trial's first value reads v, a new run sets it to 0.
            if pending:
                critic_update(vL, g_pend, sc.f_pend, grid.counts, c.hp.prune)
                pending = False
            st, starting, nxt, n_active = _refill(C, (seed, runs, inits), c, st, sc, nxt, n_active)
            ended = False
        if n_active == 0:
            break
        lane_steps += n_active
        loops += 1
        sc, st, stepping, fail, fin, pending, g_pend = _step(c, grid, refl, sc, st, starting, pending, g_pend)
        st, ended, retired = _retire(st, c, stepping, fail, fin, rhoA, wA, ist, out)
        n_active -= retired
    busy[0] += lane_steps
    busy[1] += W * loops
