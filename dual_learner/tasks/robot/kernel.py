"""The compiled mobile-robot learning run (Sec. 5.2): learning trials from the start point with a
random heading, each followed (by the rule check_after) by the success test, trials at fixed
headings with exploration and learning off that must all reach the goal."""
import math
from collections import namedtuple

import numpy as np
from numba import njit

from ... import slots as S
from ...core.critic import n_bases, scratch_size
from ...core.learners import AcBufs, Critic, Gates, Learners, StepBufs, ac_mem, decay_scale, learners_act, learners_begin, learners_learn
from ...core.mixer import ADAPTIVE, SEQUENTIAL, ico_to_actor
from ...core.noise import STREAM_EXPLORATION, STREAM_INITIAL, stream_key, uniform_pair
from ...packing import ac_params, ico_params, mixer_params
from ..common import DIVERGED, RUNNING, TRIAL_LIMIT, Learned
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
    pg = bearing(x, y, a, W[S.W_GX], W[S.W_GY])
    pb = bearing(x, y, a, W[S.W_BX], W[S.W_BY])
    dg = proximity(x, y, W[S.W_GX], W[S.W_GY], W[S.W_SENSE])
    db = proximity(x, y, W[S.W_BX], W[S.W_BY], W[S.W_SENSE])
    raw[0] = pg
    raw[1] = pb
    sc[0] = pg / math.pi
    sc[1] = pb / math.pi
    x0[0] = reflex_of(pg, dg, W[S.W_REWARD_D], W[S.W_REFLEX_GAIN])
    x0[1] = reflex_of(pb, db, W[S.W_REWARD_D], W[S.W_REFLEX_GAIN])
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
    return W[S.W_HEAD] + W[S.W_HRANGE] * (2.0 * u1 - 1.0)


@njit(cache=True, nogil=True)
def robot_trial(P, W, lr, g, b, obs, key, heading, state, trace):
    """One trial from the start point at `heading`, with the learners lr (core.learners.Learners),
    the trial's gates g (`gates`), the per-step arrays b (core.learners.StepBufs) and obs = (raw,
    scaled). state: (total steps, the actor-critic's AcMem). trace (steps x T_COLS, or 0 rows)
    receives the path. Returns (end, steps, total, mem, arrived): arrived if the trial ended at a
    terminal step with positive reward (a goal arrival, which lowers the exploration)."""
    total, mem = state
    raw, sc = obs
    dt = P[S.DT]
    speed, base, uclip, half, radius = W[S.W_SPEED], W[S.W_BASE], W[S.W_UCLIP], W[S.W_HALF], W[S.W_RADIUS]
    max_steps = int(W[S.W_MAX_STEPS])
    x, y, a = W[S.W_SX], W[S.W_SY], heading
    dg_prev, db_prev = sense(x, y, a, W, raw, sc, b.x0)
    reward_mode = int(W[S.W_REWARD_MODE])
    mem = learners_begin(lr, g, b, obs, mem)
    steps = 0
    end = END_NONE
    arrived = False
    while True:
        u, o_ico, o_rl, mem = learners_act(lr, g, b, obs, mem, key, total)
        trace_row(trace, steps, dt, x, y, a, raw, u)
        if not math.isfinite(u):
            end = END_INVALID
            break
        vf, om = drive(u, speed, base, uclip)
        x, y, a = advance(x, y, a, vf, om, dt)
        total += 1
        steps += 1
        dg, db = sense(x, y, a, W, raw, sc, b.x0_n)
        end = trial_end(dg, db, touches_wall(x, y, half, radius), steps, max_steps, W[S.W_RESET_D])
        R = reward_step(dg, db, dg_prev, db_prev, W[S.W_REWARD_D], reward_mode)
        dg_prev, db_prev = dg, db
        terminal = terminal_end(end)
        arrived = terminal and R > 0.0
        _, mem = learners_learn(lr, g, b, obs, mem, R, terminal, (o_ico, o_rl))
        if end != END_NONE:
            break
    trace_row(trace, steps, dt, x, y, a, raw, 0.0)
    return end, steps, total, mem, arrived


@njit(cache=True, inline="always")
def gates(P, mp, ico_act, ac_active, check, arrivals):
    """A trial's gates (core.learners.Gates): in a check trial exploration and ICO learning are off
    and the actor-critic learns only if learn_in_check; the exploration decays with the arrivals."""
    return Gates(ico_act, ac_active, mp.comb == ADAPTIVE and ico_act and ac_active, not check,
                 (not check) or P[S.LEARN_CHECK] != 0.0, 0.0 if check else decay_scale(arrivals, P[S.DECAY]))


@njit(cache=True, inline="always")
def learners_of(P, grid, refl, learned):
    """The run's learners (core.learners.Learners) from P and the weights `learned`."""
    return Learners(ico_params(P), ac_params(P), mixer_params(P), refl, learned.rho, learned.w,
                    Critic(learned.v, grid, None), learned.zeta)


@njit(cache=True, inline="always")
def input_scales(raw):
    """The divisors of the inputs a learner reads: 1 for the raw bearings, pi for phi / pi (`sense`)."""
    return np.full(2, 1.0 if raw else math.pi)


@njit(cache=True)
def make_bufs(n_centres, counts):
    """The per-step arrays (core.learners.StepBufs) and the observation (raw, scaled) of a run."""
    n_f = scratch_size(counts, 0)
    ac = AcBufs(np.empty(n_centres), np.empty(n_centres), np.empty(n_f), np.empty(n_f), np.empty(2), np.empty(2))
    return StepBufs(np.empty(2), np.zeros(2), np.zeros(2), np.zeros(2), ac), (np.empty(2), np.empty(2))


@njit(cache=True, nogil=True)
def run_robot(P, W, checks, grid, refl, seed, run, learned, rec):
    """One learning run from the weights `learned` (a Learned, which receives the final ones). rec
    (max_trials x R_COLS, or 0 rows) receives the per-learning-trial record. Returns (status,
    learning trials at the first passed success test (0: none), total steps, learning trials, goal
    arrivals)."""
    rho, w, zeta = learned.rho, learned.w, learned.zeta
    lr = learners_of(P, grid, refl, learned)
    b, obs = make_bufs(grid.centres.shape[0], grid.counts)
    no_trace = np.empty((0, 7))
    key = stream_key(seed, run, STREAM_EXPLORATION)
    ico_on, ac_on = P[S.ICO_ON] != 0.0, P[S.AC_ON] != 0.0
    check_after, test, need = int(W[S.W_CHECK_AFTER]), int(W[S.W_SUCCESS_TEST]), int(W[S.W_STREAK])
    streak = 0
    max_trials = int(W[S.W_MAX_TRIALS])
    n_rec = rec.shape[0]
    # Typed int64 and boolean from the start, not as literals: numba compiles robot_trial once per
    # literal it sees (also for the literal types of an unfinished inference), about 27 s each.
    total = np.int64(0)
    arrivals = np.int64(0)
    learning, checking = np.bool_(False), np.bool_(True)
    mem = ac_mem(0.0)
    n_all = 0  # learning and check trials: the start_trial gates count both, as the graph's do
    first_pass = 0
    trial = 0
    mp = lr.mp
    comb, switch = mp.comb, mp.switch
    zeta[0] = zeta[1] = P[S.ZETA]
    switched = False
    while trial < max_trials:
        ico_act = ico_on and n_all >= P[S.ICO_START]
        ac_active = ac_on and n_all >= P[S.AC_START]
        if comb == SEQUENTIAL:
            if n_all >= switch and not switched:
                # ICO's weights become the actor's (inputs phi, or phi / pi); the actor-critic goes on alone.
                ico_to_actor(rho, input_scales(P[S.ICO_RAW] != 0.0), input_scales(P[S.ACTOR_RAW] != 0.0), w)
                switched = True
            ico_act = ico_act and not switched
            ac_active = ac_active and switched
        end, steps, total, mem, arrived = robot_trial(
            P, W, lr, gates(P, mp, ico_act, ac_active, learning, arrivals), b, obs, key,
            start_heading(W, seed, run, trial), (total, mem), no_trace)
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
                ico_act = ico_on and n_all >= P[S.ICO_START] and not (comb == SEQUENTIAL and switched)
                ac_active = ac_on and n_all >= P[S.AC_START] and not (comb == SEQUENTIAL and not switched)
                c_end, _, total, mem, _ = robot_trial(
                    P, W, lr, gates(P, mp, ico_act, ac_active, checking, arrivals), b, obs, key,
                    W[S.W_HEAD] + checks[j], (total, mem), no_trace)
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
        status = run_status(first_pass, W[S.W_STOP] != 0.0, trial, max_trials)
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
    Q[S.LEARN_CHECK] = 0.0
    learned = Learned(rho.copy(), w.copy(), np.zeros(n_bases(grid.counts)), np.full(2, P[S.ZETA]))
    lr = learners_of(Q, grid, refl, learned)
    b, obs = make_bufs(grid.centres.shape[0], grid.counts)
    g = gates(Q, lr.mp, use_ico, use_rl, np.bool_(True), np.int64(0))
    end, steps, _, _, _ = robot_trial(Q, W, lr, g, b, obs, np.uint64(0), heading, (np.int64(0), ac_mem(0.0)), trace)
    return end, steps
