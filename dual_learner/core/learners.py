"""One step per learner, composed from the equations: ICO's (`ico_act`, `ico_learn`), the
actor-critic's (`ac_begin`, `ac_act`, `ac_learn`) and the mixer's (`mixer_out`, `mixer_learn`),
each on records (the learner's constants, its weights, its scratch) and on floats or Lanes. The
scalar kernels compose them in `learners_act` and `learners_learn`, the lane kernel and the roles
call them one by one; so the graph and the engine perform the same floating-point operations in
the same order, and the order of a step is written here once (docs/DESIGN.md, "One step")."""
import math
from collections import namedtuple

from numba import njit
from numba.core import types
from numba.extending import overload

from ..simd.generic import any_of, both, select, zero_like
from .actor import EXPLORATION_DOYA, actor_output, actor_update, doya_factor, learned_sigma, learned_sigma_update, lowpass, reset_large
from .critic import add_basis, exponentials, keep_next, update_value_kept, value_after_update, value_of, with_extras
from .ico import ico_output, ico_update
from .mixer import adapt_signal, adapt_zeta, combine, zeta_total
from .noise import unit_draw
from .td import TIMING_PROGRAM, td_error

# ICO's constants: Eq. 2's rate, rule and threshold, whether it sees the reflex before each step
# (the authors' program), whether it reads the raw state.
IcoParams = namedtuple("IcoParams", "mu rule thresh before raw")
# The exploration's constants: the rule (Eq. 4 or the learned sigma), xi, V_max, V_min, the
# low-pass factor beta, the cap of Eq. 4's factor, whether Eq. 5's eps uses the unfiltered draw,
# and the unit draw (noise.DRAW_*).
ExplParams = namedtuple("ExplParams", "exploration xi v_max v_min beta cap draw unit")
# The actor-critic's constants: its update's (alpha, lambda, gamma, the TD error's terminal rule
# and clip, the learned sigma's rate, xi, the timing, the weight reset), the critic's pruning,
# which state the actor and the critic read, and the exploration's (xp).
AcParams = namedtuple("AcParams", "exploration alpha lam gamma terminal_rule td_clip sigma_rate xi timing w_reset "
                                  "prune actor_raw critic_raw xp")
# The mixer's constants: Eq. 10's zeta and zeta_alone, the combination with its switch trial, the
# adaptive combination's rate and signal (core.mixer's codes).
MixParams = namedtuple("MixParams", "zeta zeta_alone comb switch rate signal")
# The critic: its weights v, its grid (critic.CriticGrid) and the bases added while learning
# (critic.Extras, or None).
Critic = namedtuple("Critic", "v grid ext")
# The actor-critic's scratch: the critic's exponentials and factors of x and of x', the critic's
# inputs of x' and the actor's inputs its update uses.
AcBufs = namedtuple("AcBufs", "e_old e_new y_old y_new uc ua")
# The actor-critic's values from step to step: V(x), 1/Z(x), the filtered noise, the learned
# sigma's s, Eq. 5's eps, sigma and the unit draw of the last act.
AcMem = namedtuple("AcMem", "V inv_z e_filt s eps sigma n")


@njit(cache=True, inline="always")
def ac_mem(s):
    """A run's first AcMem: everything 0 but the learned sigma's s."""
    return AcMem(0.0, 0.0, 0.0, s, 0.0, 0.0, 0.0)


# ---- ICO (Eq. 1-2) -------------------------------------------------------------------------

@njit(cache=True, inline="always")
def ico_act(ip, refl, rho, z, x0, seen, on, learn):
    """ICO's step at a state: O_ICO (Eq. 1) of the inputs z and reflexes x0 where `on` (else 0);
    under before_step (the authors' program) then Eq. 2 from the reflex seen at the state before
    (seen) to this one's, with this state's inputs, where `learn`, and x0 becomes the reflex seen.
    Returns (O_ICO, the reflex seen): seen itself for arrays, x0 for Lanes."""
    o = zero_like(x0[0])
    if on:
        o = ico_output(refl.rho0, x0, rho, z)
    if ip.before:
        if any_of(learn):
            ico_update(rho, z, seen, x0, refl.mask, ip.mu, ip.rule, ip.thresh, learn)
        seen = remember(seen, x0)
    return o, seen


@njit(cache=True, inline="always")
def ico_learn(ip, refl, rho, z, x0, x0_next, learn):
    """ICO's step over a transition (after_step): Eq. 2 from the reflexes x0 to x0_next with the
    inputs z of the state stepped from, where `learn`; under before_step nothing (`ico_act`)."""
    if not ip.before and any_of(learn):
        ico_update(rho, z, x0, x0_next, refl.mask, ip.mu, ip.rule, ip.thresh, learn)


def remember(seen, x0):
    """The reflex seen becomes x0: copied into seen (arrays), or x0 itself (tuples of Lanes)."""


@overload(remember, inline="always")
def _ov_remember(seen, x0):
    if isinstance(seen, types.Array):
        def into(seen, x0):
            for r in range(x0.shape[0]):
                seen[r] = x0[r]
            return seen
        return into
    return lambda seen, x0: x0


# ---- The actor-critic (Eq. 3-9) --------------------------------------------------------------

@njit(cache=True, inline="always")
def exploration_noise(n, V, e_filt, s, scale, xp):
    """Eq. 4 (or the learned sigma) for a standard-normal draw n; floats or Lanes.

    Returns (the applied noise, Eq. 5's eps, the draw eps uses, e_filt, sigma): the draw is low-pass
    filtered when beta < 1 and Eq. 5's eps uses the filtered one unless draw; scale multiplies the
    exploration (0 switches it off, the robot's decay lowers it); cap caps Eq. 4's factor. xp: the
    learner's ExplParams."""
    exploration, xi, v_max, v_min, beta, cap, draw, _ = xp
    n_applied = n
    if beta < 1.0:
        e_filt = lowpass(e_filt, n, beta)
        n_applied = e_filt
        if not draw:
            n = e_filt
    if exploration == EXPLORATION_DOYA:
        f = doya_factor(V, v_max, v_min)
        sigma = xi * select(f < cap, f, cap)
    else:
        sigma = learned_sigma(s, xi)
    return scale * sigma * n_applied, scale * sigma * n, n, e_filt, sigma


@njit(cache=True, inline="always")
def ac_draw(hp, key, counter):
    """The unit draw number `counter` of the exploration stream `key` (one run's; the lane kernel
    draws lane by lane)."""
    return unit_draw(key, counter, hp.xp.unit)


@njit(cache=True, inline="always")
def ac_act(hp, w, ua, mem, n, scale):
    """The actor-critic's step at a state: the exploration of the unit draw n (`exploration_noise`,
    scaled by `scale`) and O_RL (Eq. 3) of the actor's inputs ua. Returns (O_RL, mem with the
    draw's eps, sigma, n and the filtered noise)."""
    applied, eps, n, e_filt, sigma = exploration_noise(n, mem.V, mem.e_filt, mem.s, scale, hp.xp)
    return actor_output(applied, w, ua), AcMem(mem.V, mem.inv_z, e_filt, mem.s, eps, sigma, n)


@njit(cache=True, inline="always")
def ac_observe(cr, uc, prune, e, y):
    """Critic factors of a state into e (and what value_of leaves in y); returns (1/Z, V)."""
    v, grid, ext = cr
    centres, inv_widths, offsets, counts = grid
    inv_z = with_extras(ext, uc, exponentials(uc, centres, inv_widths, offsets, counts, e), e, y, offsets, counts,
                        prune)
    return inv_z, value_of(v, e, inv_z, offsets, counts, prune, y)


@njit(cache=True, inline="always")
def ac_begin(hp, cr, uc, e, y, mem):
    """A trial's first state uc: its factors into e and y (`ac_observe`), and mem with its 1/Z, the
    V(x) its first TD error uses (which the program's timing sets to 0 at every trial's start) and
    the filtered noise reset."""
    inv_z, V = ac_observe(cr, uc, hp.prune, e, y)
    V = select(hp.timing == TIMING_PROGRAM, zero_like(V), V)
    return AcMem(V, inv_z, zero_like(V), mem.s, mem.eps, mem.sigma, mem.n)


@njit(cache=True, inline="always")
def ac_learn(hp, cr, w, buf, mem, R, terminal, learn, on):
    """The actor-critic's step over a transition: critic factors of x' (buf.uc, into e_new), TD
    error (Eq. 9), actor (Eq. 5) and critic (Eq. 8) updates. e_old, y_old hold the factors of x and
    what `ac_observe` (or the previous call) wrote for x; on return they hold those of x', the next
    call's x. buf.ua: the actor's inputs the update uses (those of x; of x' under the program's
    timing). Returns (delta, mem with V(x') for the next TD error, 1/Z of x' and s).

    timing TIMING_PAPER: the critic learns at x and V(x') is re-read after the update;
    TIMING_PROGRAM (the authors' program): it learns at x' and the next step keeps V(x') as it
    was before the update. learn: whether the learners learn at this step; on: where the actor
    does (True, or a lane mask). Floats, or Lanes with (n, WIDTH) arrays (the critic's and the
    actor's) and tuples of Lanes (uc, ua). cr.ext: the bases added while learning (the program's
    timing: a new one at x' after the update), or None."""
    e_old, e_new, y_old, y_new, uc, ua = buf
    prune, lam = hp.prune, hp.lam
    inv_z_new, V_next = ac_observe(cr, uc, prune, e_new, y_new)
    delta = td_error(R, mem.V, V_next, hp.gamma, terminal, hp.terminal_rule, hp.td_clip)
    s = mem.s
    offsets, counts = cr.grid.offsets, cr.grid.counts
    if learn:
        s = actor_learn(w, ua, delta, mem.eps, mem.sigma, s, on, hp)
        new = (e_new, inv_z_new, y_new)
        if hp.timing == TIMING_PROGRAM:
            update_value_kept(cr.v, lam * delta, new, new, V_next, offsets, counts, prune)
            add_basis(cr.ext, uc, delta, counts)
        else:
            V_next = update_value_kept(cr.v, lam * delta, (e_old, mem.inv_z, y_old), new, V_next, offsets, counts,
                                       prune)
    keep_next(e_new, y_new, e_old, y_old, counts, prune)
    return delta, AcMem(V_next, inv_z_new, mem.e_filt, s, mem.eps, mem.sigma, mem.n)


@njit(cache=True, inline="always")
def actor_learn(w, ua, delta, eps, sigma, s, on, hp):
    """The actor's update (Eq. 5, or the learned sigma's) and the weight reset; returns s."""
    if hp.exploration == EXPLORATION_DOYA:
        actor_update(w, ua, hp.alpha, delta, eps, on)
    elif any_of(both(sigma > 0.0, eps != 0.0)):
        s = learned_sigma_update(w, ua, s, eps, sigma, hp.alpha, hp.sigma_rate, hp.xi, delta, on)
    reset_large(w, hp.w_reset, on)
    return s


@njit(cache=True, inline="always")
def ac_learn_deferred(hp, cr, w, buf, mem, R, terminal, on):
    """`ac_learn` under the paper's timing, without pruning, learning, with the critic's weight
    update left to the caller: returns (delta, mem, g), and `critic.critic_update(v, g, y_old,
    counts, 0.0)` must run before v is next read (mem's V(x') already includes it, as in
    `ac_learn`). e_old, y_old are left as they are, so that the caller can keep the factors for
    that update and swap buffers instead of copying (keep_next)."""
    e_old, e_new, _, y_new, uc, ua = buf
    inv_z_new, V_next = ac_observe(cr, uc, 0.0, e_new, y_new)
    delta = td_error(R, mem.V, V_next, hp.gamma, terminal, hp.terminal_rule, hp.td_clip)
    s = actor_learn(w, ua, delta, mem.eps, mem.sigma, mem.s, on, hp)
    g = hp.lam * delta
    V_next = value_after_update(V_next, g, e_old, mem.inv_z, e_new, inv_z_new, cr.grid.offsets, cr.grid.counts)
    return delta, AcMem(V_next, inv_z_new, mem.e_filt, s, mem.eps, mem.sigma, mem.n), g


@njit(cache=True, inline="always")
def decay_scale(count, decay):
    """The robot task's exploration factor exp(-count / decay) (count: goal arrivals); decay <= 0
    means no decay."""
    return 1.0 if decay <= 0.0 else math.exp(-count / decay)


def exploration_decay(count, decay):
    return decay_scale(count, float(decay))


# ---- The mixer (Eq. 10, the sequential and adaptive combinations) ----------------------------

@njit(cache=True, inline="always")
def mixer_out(mp, o_ico, o_rl, use_ico, use_rl, weighted, zeta):
    """The mixer's step at a state: O_COM (core.mixer.combine: the adaptive combination's weighted
    sum where `weighted`, else Eq. 10)."""
    return combine(o_ico, o_rl, use_ico, use_rl, (mp.zeta, mp.zeta_alone), weighted, zeta)


@njit(cache=True, inline="always")
def mixer_learn(mp, zeta, o_ico, o_rl, R, x0_next, delta):
    """The mixer's step over a weighted transition: the adaptive output weights (zeta, in place)
    from the outputs it mixed and the signal of the transition (R, the reflexes of x', delta)."""
    zeta[0], zeta[1] = adapt_zeta(zeta[0], zeta[1], o_ico, o_rl, adapt_signal(mp.signal, R, x0_next, delta), mp.rate,
                                  zeta_total(mp.zeta))


# ---- The three composed, for a scalar kernel --------------------------------------------------

# A run's learners for the scalar kernels: the constants (IcoParams, AcParams, MixParams), ICO's
# reflexes (ico.Reflexes) and weights rho, the actor's w, the critic (Critic) and the adaptive
# combination's zeta.
Learners = namedtuple("Learners", "ip hp mp refl rho w cr zeta")
# What a trial switches on: ICO's output, the actor-critic, the weighted sum, ICO's learning (and
# the adaptive weights'), the actor-critic's learning, and the exploration's scale.
Gates = namedtuple("Gates", "ico ac weighted learn_ico learn_ac scale")
# The kernels' per-step arrays: ICO's inputs z, the reflexes of x and x', the reflex ICO saw last,
# and the actor-critic's AcBufs.
StepBufs = namedtuple("StepBufs", "z x0 x0_n seen ac")


@njit(cache=True, inline="always")
def pick(raw, scaled, use_raw, out):
    src = raw if use_raw else scaled
    for k in range(out.shape[0]):
        out[k] = src[k]


@njit(cache=True, inline="always")
def learners_begin(lr, g, b, obs, mem):
    """A trial's first state obs = (raw, scaled): the actor-critic's `ac_begin` if it is on, else
    V = 0; the filtered noise reset either way."""
    if g.ac:
        pick(obs[0], obs[1], lr.hp.critic_raw, b.ac.uc)
        return ac_begin(lr.hp, lr.cr, b.ac.uc, b.ac.e_old, b.ac.y_old, mem)
    return AcMem(0.0, mem.inv_z, 0.0, mem.s, mem.eps, mem.sigma, mem.n)


@njit(cache=True, inline="always")
def learners_act(lr, g, b, obs, mem, key, counter):
    """The learners' step at a state obs = (raw, scaled) with the reflexes b.x0: ICO's (`ico_act`),
    the actor-critic's (`ac_act` of the draw `counter` of the stream `key`, if on), the mixer's
    (`mixer_out`). Returns (O_COM, O_ICO, O_RL, mem)."""
    raw, sc = obs
    pick(raw, sc, lr.ip.raw, b.z)
    pick(raw, sc, lr.hp.actor_raw, b.ac.ua)
    o_ico, _ = ico_act(lr.ip, lr.refl, lr.rho, b.z, b.x0, b.seen, g.ico, g.ico and g.learn_ico)
    o_rl = 0.0
    if g.ac:
        o_rl, mem = ac_act(lr.hp, lr.w, b.ac.ua, mem, ac_draw(lr.hp, key, counter), g.scale)
    return mixer_out(lr.mp, o_ico, o_rl, g.ico, g.ac, g.weighted, lr.zeta), o_ico, o_rl, mem


@njit(cache=True, inline="always")
def learners_learn(lr, g, b, obs, mem, R, terminal, outs):
    """The learners' step over the transition to obs = (raw, scaled) of x' with its reward R and
    reflexes b.x0_n: the actor-critic's (`ac_learn`, if on), ICO's (`ico_learn`), the adaptive
    weights' (`mixer_learn`, from outs = (O_ICO, O_RL) of x), then x''s reflexes become x's.
    Returns (delta, mem)."""
    raw, sc = obs
    delta = 0.0
    if g.ac:
        pick(raw, sc, lr.hp.critic_raw, b.ac.uc)
        if lr.hp.timing == TIMING_PROGRAM:  # the actor learns with the inputs of x'
            pick(raw, sc, lr.hp.actor_raw, b.ac.ua)
        delta, mem = ac_learn(lr.hp, lr.cr, lr.w, b.ac, mem, R, terminal, g.learn_ac, True)
    if g.ico and g.learn_ico:
        ico_learn(lr.ip, lr.refl, lr.rho, b.z, b.x0, b.x0_n, True)
    if g.weighted and g.learn_ico:
        mixer_learn(lr.mp, lr.zeta, outs[0], outs[1], R, b.x0_n, delta)
    # Stored through names: a store through a record's field (b.x0[r] = ...) can be lost as compiled.
    x0, x0_n = b.x0, b.x0_n
    for r in range(x0.shape[0]):
        x0[r] = x0_n[r]
    return delta, mem


@njit(cache=True, inline="always")
def finite_weights(rho, w):
    """Whether ICO's and the actor's weights are all finite (a kernel's run ends as diverged if not)."""
    for k in range(rho.shape[0]):
        if not (math.isfinite(rho[k]) and math.isfinite(w[k])):
            return False
    return True


@njit(cache=True, inline="always")
def record_weights(row, steps, rho, w, zeta):
    """A trial's row of a kernel's per-trial record: its steps, then rho, w (n each) and the
    combination's (zeta_ICO, zeta_RL)."""
    n = rho.shape[0]
    row[0] = steps
    for k in range(n):
        row[1 + k] = rho[k]
        row[1 + n + k] = w[k]
    row[1 + 2 * n] = zeta[0]
    row[2 + 2 * n] = zeta[1]
