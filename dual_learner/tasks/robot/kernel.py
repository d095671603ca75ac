"""The compiled mobile-robot learning run (Sec. 5.2): learning trials from the start point with a
random heading, each followed (by the rule check_after) by the success test, trials at fixed
headings with exploration and learning off that must all reach the goal."""
import math
from collections import namedtuple

import numpy as np
from numba import njit

from ... import params as L
from ...core.critic import n_bases, scratch_size
from ...core.ico import BEFORE_STEP
from ...core.learners import ac_begin, ac_learn, act, decay_scale, ico_learn, ico_learn_seen
from ...core.mixer import ADAPTIVE, SEQUENTIAL, adapt_signal, adapt_zeta, ico_to_actor, zeta_total
from ...core.noise import STREAM_EXPLORATION, STREAM_INITIAL, stream_key, uniform_pair
from ...core.td import TIMING_PROGRAM
from ...params import ac_params, combination_params, explore_params, mixer_params
from ..common import DIVERGED, RUNNING, TRIAL_LIMIT, Learned, copy, pick
from .world import (
    END_GOAL,
    END_INVALID,
    END_NONE,
    advance,
    bearing,
    drive,
    learning_trial_done,
    proximity,
    reflex_of,
    reward_step,
    run_status,
    terminal_end,
    touches_wall,
    trial_end,
)

# Columns of the per-learning-trial record (R_ZETA: the combination's output weights).
R_STEPS, R_END, R_TOTAL, R_CHECKS, R_RHO, R_W, R_ZETA = 0, 1, 2, 3, 4, 6, 8
R_COLS = 10
# What run_many_robot fills, a row per run: status, the learning trials at the first passed
# success test, steps, learning trials, goal arrivals, weights (rho, w), records, zetas.
RobotResults = namedtuple("RobotResults", "status success_trial steps trials arrivals weights recs zetas")
# Columns of a trajectory trace.
T_T, T_X, T_Y, T_A, T_PHI_G, T_PHI_B, T_U = range(7)
T_COLS = 7


@njit(cache=True, inline="always")
def sense(x, y, a, W, raw, sc, x0):
    """phi_G, phi_B [rad] into raw, phi / pi into sc, the two reflexes into x0; returns (D_G, D_B)."""
    pg = bearing(x, y, a, W[L.W_GX], W[L.W_GY])
    pb = bearing(x, y, a, W[L.W_BX], W[L.W_BY])
    dg = proximity(x, y, W[L.W_GX], W[L.W_GY], W[L.W_SENSE])
    db = proximity(x, y, W[L.W_BX], W[L.W_BY], W[L.W_SENSE])
    raw[0] = pg
    raw[1] = pb
    sc[0] = pg / math.pi
    sc[1] = pb / math.pi
    x0[0] = reflex_of(pg, dg, W[L.W_REWARD_D], W[L.W_REFLEX_GAIN])
    x0[1] = reflex_of(pb, db, W[L.W_REWARD_D], W[L.W_REFLEX_GAIN])
    return dg, db


@njit(cache=True, inline="always")
def trace_row(trace, steps, dt, x, y, a, raw, u):
    """Row `steps` of a trajectory trace (if the trace has one): time, pose, phi_G, phi_B, command."""
    if steps < trace.shape[0]:
        trace[steps, T_T] = steps * dt
        trace[steps, T_X] = x
        trace[steps, T_Y] = y
        trace[steps, T_A] = a
        trace[steps, T_PHI_G] = raw[0]
        trace[steps, T_PHI_B] = raw[1]
        trace[steps, T_U] = u


@njit(cache=True)
def start_heading(W, seed, run, trial):
    """A learning trial's start heading, uniform within +-heading_range of the mean."""
    u1, _ = uniform_pair(stream_key(seed, run, STREAM_INITIAL), trial)
    return W[L.W_HEAD] + W[L.W_HRANGE] * (2.0 * u1 - 1.0)


@njit(cache=True, nogil=True)
def robot_trial(P, W, grid, refl, key, heading, learned, total, arrivals, s_sig, ico_act, ac_active, check, scratch,
                trace):
    """One trial from the start point at `heading`. check: exploration and ICO learning off, and the
    actor-critic learns only if learn_in_check. trace (steps x T_COLS, or 0 rows) receives the path.
    Returns (end, steps, total, s_sig, arrived): arrived if the trial ended at a terminal step with
    positive reward (a goal arrival, which lowers the exploration). zeta: (zeta_ICO, zeta_RL) of the
    adaptive combination, learned in place outside check trials."""
    centres, inv_widths, offsets, counts = grid
    rho0, mask = refl
    rho, w, v, zeta = learned
    y_old, y_new, e_old, e_new, raw, sc, z, ua, uc, x0, x0_n, seen = scratch
    before = int(P[L.ICO_TIMING]) == BEFORE_STEP
    dt = P[L.DT]
    ico_raw, actor_raw, critic_raw = P[L.ICO_RAW] != 0.0, P[L.ACTOR_RAW] != 0.0, P[L.CRITIC_RAW] != 0.0
    prune = P[L.PRUNE]
    hp, xp, mx = ac_params(P), explore_params(P), mixer_params(P)
    program = hp.timing == TIMING_PROGRAM
    comb, _, eta, signal = combination_params(P)
    weighted = comb == ADAPTIVE and ico_act and ac_active
    learn_ac = (not check) or P[L.LEARN_CHECK] != 0.0
    scale = 0.0 if check else decay_scale(arrivals, P[L.DECAY])
    speed, base, uclip, half, radius = W[L.W_SPEED], W[L.W_BASE], W[L.W_UCLIP], W[L.W_HALF], W[L.W_RADIUS]
    max_steps = int(W[L.W_MAX_STEPS])
    x, y, a = W[L.W_SX], W[L.W_SY], heading
    dg_prev, db_prev = sense(x, y, a, W, raw, sc, x0)
    reward_mode = int(W[L.W_REWARD_MODE])
    V = 0.0
    inv_z = 0.0
    if ac_active:
        pick(raw, sc, critic_raw, uc)
        inv_z, V = ac_begin(v, uc, centres, inv_widths, offsets, counts, prune, e_old, y_old, hp.timing)
    e_filt = 0.0
    steps = 0
    end = END_NONE
    arrived = False
    while True:
        pick(raw, sc, ico_raw, z)
        pick(raw, sc, actor_raw, ua)
        u, o_ico, o_rl, eps, n, e_filt, sigma = act(rho0, x0, rho, z, ico_act, key, total, V, w, ua, e_filt, s_sig,
                                                    scale, ac_active, xp, mx, weighted, zeta)
        if before:  # Eq. 2 at this state, before its step (ico_learner.reflex_timing)
            ico_learn_seen(rho, z, seen, x0, mask, P[L.MU], int(P[L.RULE]), P[L.THRESH], ico_act and not check)
        trace_row(trace, steps, dt, x, y, a, raw, u)
        if not math.isfinite(u):
            end = END_INVALID
            break
        vf, om = drive(u, speed, base, uclip)
        x, y, a = advance(x, y, a, vf, om, dt)
        total += 1
        steps += 1
        dg, db = sense(x, y, a, W, raw, sc, x0_n)
        end = trial_end(dg, db, touches_wall(x, y, half, radius), steps, max_steps, W[L.W_RESET_D])
        R = reward_step(dg, db, dg_prev, db_prev, W[L.W_REWARD_D], reward_mode)
        dg_prev, db_prev = dg, db
        terminal = terminal_end(end)
        arrived = terminal and R > 0.0
        delta = 0.0
        if ac_active:
            pick(raw, sc, critic_raw, uc)
            if program:
                pick(raw, sc, actor_raw, ua)
            delta, V, s_sig, inv_z = ac_learn(
                v, w, e_old, inv_z, e_new, y_old, y_new, uc, centres, inv_widths, offsets, counts, prune, ua,
                R, terminal, V, eps, sigma, s_sig, learn_ac, True, hp)
        if ico_act and not check and not before:
            ico_learn(rho, z, x0, x0_n, mask, P[L.MU], int(P[L.RULE]), P[L.THRESH])
        if weighted and not check:
            zeta[0], zeta[1] = adapt_zeta(zeta[0], zeta[1], o_ico, o_rl, adapt_signal(signal, R, x0_n, delta), eta,
                                          zeta_total(mx[0]))
        copy(x0_n, x0)
        if end != END_NONE:
            break
    trace_row(trace, steps, dt, x, y, a, raw, 0.0)
    return end, steps, total, s_sig, arrived


@njit(cache=True, inline="always")
def input_scales(raw):
    """The divisors of the inputs a learner reads: 1 for the raw bearings, pi for phi / pi (`sense`)."""
    return np.full(2, 1.0 if raw else math.pi)


@njit(cache=True)
def make_scratch(n_centres, counts):
    n_f = scratch_size(counts, 0)
    return (np.empty(n_f), np.empty(n_f), np.empty(n_centres), np.empty(n_centres),
            np.empty(2), np.empty(2), np.empty(2), np.empty(2), np.empty(2), np.zeros(2), np.zeros(2), np.zeros(2))


@njit(cache=True, nogil=True)
def run_robot(P, W, checks, grid, refl, seed, run, learned, rec):
    """One learning run from the weights `learned` (a Learned, which receives the final ones). rec
    (max_trials x R_COLS, or 0 rows) receives the per-learning-trial record. Returns (status,
    learning trials at the first passed success test (0: none), total steps, learning trials, goal
    arrivals)."""
    rho, w, zeta = learned.rho, learned.w, learned.zeta
    scratch = make_scratch(grid.centres.shape[0], grid.counts)
    no_trace = np.empty((0, 7))
    key = stream_key(seed, run, STREAM_EXPLORATION)
    ico_on, ac_on = P[L.ICO_ON] != 0.0, P[L.AC_ON] != 0.0
    check_after, test, need = int(W[L.W_CHECK_AFTER]), int(W[L.W_SUCCESS_TEST]), int(W[L.W_STREAK])
    streak = 0
    max_trials = int(W[L.W_MAX_TRIALS])
    n_rec = rec.shape[0]
    # Typed int64 and boolean from the start, not as literals: numba compiles robot_trial once per
    # literal it sees (also for the literal types of an unfinished inference), about 27 s each.
    total = np.int64(0)
    arrivals = np.int64(0)
    learning, checking = np.bool_(False), np.bool_(True)
    s_sig = 0.0
    n_all = 0  # learning and check trials: the start_trial gates count both, as the graph's do
    first_pass = 0
    trial = 0
    comb, switch, _, _ = combination_params(P)
    zeta[0] = zeta[1] = P[L.ZETA]
    switched = False
    while trial < max_trials:
        ico_act = ico_on and n_all >= P[L.ICO_START]
        ac_active = ac_on and n_all >= P[L.AC_START]
        if comb == SEQUENTIAL:
            if n_all >= switch and not switched:
                # ICO's weights become the actor's (inputs phi, or phi / pi); the actor-critic goes on alone.
                ico_to_actor(rho, input_scales(P[L.ICO_RAW] != 0.0), input_scales(P[L.ACTOR_RAW] != 0.0), w)
                switched = True
            ico_act = ico_act and not switched
            ac_active = ac_active and switched
        end, steps, total, s_sig, arrived = robot_trial(
            P, W, grid, refl, key, start_heading(W, seed, run, trial), learned, total, arrivals, s_sig, ico_act,
            ac_active, learning, scratch, no_trace)
        trial += 1
        n_all += 1
        if ac_active and arrived:
            arrivals += 1
        bad = end == END_INVALID
        for k in range(rho.shape[0]):
            bad = bad or not (math.isfinite(rho[k]) and math.isfinite(w[k]))
        passed = -1
        checks_next, streak, first_pass = learning_trial_done(end, first_pass, streak, trial, check_after, test, need)
        if not bad and checks_next:
            passed = 0
            for j in range(checks.shape[0]):
                ico_act = ico_on and n_all >= P[L.ICO_START] and not (comb == SEQUENTIAL and switched)
                ac_active = ac_on and n_all >= P[L.AC_START] and not (comb == SEQUENTIAL and not switched)
                c_end, _, total, s_sig, _ = robot_trial(
                    P, W, grid, refl, key, W[L.W_HEAD] + checks[j], learned, total, arrivals, s_sig, ico_act,
                    ac_active, checking, scratch, no_trace)
                n_all += 1
                if c_end != END_GOAL:
                    break
                passed += 1
            if passed == checks.shape[0]:
                first_pass = trial
        if trial - 1 < n_rec:
            r = rec[trial - 1]
            r[R_STEPS] = steps
            r[R_END] = end
            r[R_TOTAL] = total
            r[R_CHECKS] = passed
            for k in range(2):
                r[R_RHO + k] = rho[k]
                r[R_W + k] = w[k]
                r[R_ZETA + k] = zeta[k]
        if bad:
            return DIVERGED, first_pass, total, trial, arrivals
        status = run_status(first_pass, W[L.W_STOP] != 0.0, trial, max_trials)
        if status != RUNNING:
            return status, first_pass, total, trial, arrivals
    return TRIAL_LIMIT, first_pass, total, trial, arrivals


@njit(cache=True, nogil=True)
def run_many_robot(P, W, checks, grid, refl, seed, runs, out):
    """Runs runs[i] into row i of each of out's arrays (a RobotResults)."""
    # Written through names, not through the record's fields (see cartpole/lane_kernel._lanes).
    status, first, steps, trials, arrivals, weights, recs, zetas = out
    Mb = n_bases(grid.counts)
    for i in range(runs.shape[0]):
        rho, w = np.zeros(2), np.zeros(2)
        status[i], first[i], steps[i], trials[i], arrivals[i] = run_robot(
            P, W, checks, grid, refl, seed, runs[i], Learned(rho, w, np.zeros(Mb), zetas[i]), recs[i])
        weights[i, :2] = rho
        weights[i, 2:] = w


@njit(cache=True)
def rollout_robot(P, W, grid, refl, rho, w, heading, use_ico, use_rl, trace):
    """Fixed weights, no exploration, no learning (Figs. 17-20): one trial from the start at
    `heading` [rad]; trace receives the path. Returns (end, steps)."""
    Q = P.copy()
    Q[L.LEARN_CHECK] = 0.0
    learned = Learned(rho.copy(), w.copy(), np.zeros(n_bases(grid.counts)), np.full(2, P[L.ZETA]))
    end, steps, _, _, _ = robot_trial(Q, W, grid, refl, np.uint64(0), heading, learned, np.int64(0), np.int64(0),
                                      0.0, use_ico, use_rl, np.bool_(True),
                                      make_scratch(grid.centres.shape[0], grid.counts), trace)
    return end, steps
