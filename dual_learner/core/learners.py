"""One learner step each, composed from the equations; the batch kernels and the nodes both call
these, so the graph and the engine perform the same floating-point operations in the same order."""
import math
from collections import namedtuple

from numba import njit

from ..simd.generic import any_of, both, select, zero_like
from .actor import EXPLORATION_DOYA, actor_output, actor_update, doya_factor, learned_sigma, learned_sigma_update, lowpass, reset_large
from .critic import add_basis, exponentials, keep_next, update_value_kept, value_after_update, value_of, with_extras
from .ico import ico_output, ico_update
from .mixer import combine
from .noise import unit_draw
from .td import TIMING_PROGRAM, td_error

# The exploration's constants as exploration_noise and ac_act take them (one record): the rule
# (Eq. 4 or the learned sigma), xi, V_max, V_min, the low-pass factor beta, the cap of Eq. 4's
# factor, whether Eq. 5's eps uses the unfiltered draw, and the unit draw (noise.DRAW_*).
ExplParams = namedtuple("ExplParams", "exploration xi v_max v_min beta cap draw unit")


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
def ac_act(key, counter, V, w, ua, e_filt, s, scale, xp):
    """The draw, its exploration (`exploration_noise`) and O_RL (Eq. 3): (o_rl, eps, n, e_filt, sigma)."""
    applied, eps, n, e_filt, sigma = exploration_noise(unit_draw(key, counter, xp.unit), V, e_filt, s, scale, xp)
    return actor_output(applied, w, ua), eps, n, e_filt, sigma


@njit(cache=True, inline="always")
def act(rho0, x0, rho, z, ico_act, key, counter, V, w, ua, e_filt, s, scale, ac_active, xp, mx, weighted, zeta):
    """One step's outputs for the plant, as a kernel composes them: O_ICO (Eq. 1) if ico_act,
    O_RL with its exploration (`ac_act`) if ac_active, O_COM (core.mixer.combine: Eq. 10 with
    mx = (zeta, zeta_alone), or the weighted sum with zeta). Returns (o_com, o_ico, o_rl, eps, n,
    e_filt, sigma)."""
    o_ico = ico_output(rho0, x0, rho, z) if ico_act else 0.0
    o_rl, eps, n, sigma = 0.0, 0.0, 0.0, 0.0
    if ac_active:
        o_rl, eps, n, e_filt, sigma = ac_act(key, counter, V, w, ua, e_filt, s, scale, xp)
    return combine(o_ico, o_rl, ico_act, ac_active, mx, weighted, zeta), o_ico, o_rl, eps, n, e_filt, sigma


@njit(cache=True, inline="always")
def ac_observe(v, uc, centres, inv_widths, offsets, counts, prune, e, y, ext=None):
    """Critic factors of a state into e; returns (1/Z, V). ext: the bases added while learning
    (critic.Extras), or None."""
    inv_z = with_extras(ext, uc, exponentials(uc, centres, inv_widths, offsets, counts, e), e, y, offsets, counts,
                        prune)
    return inv_z, value_of(v, e, inv_z, offsets, counts, prune, y)


@njit(cache=True, inline="always")
def ac_begin(v, uc, centres, inv_widths, offsets, counts, prune, e, y, timing, ext=None):
    """A trial's first state: `ac_observe`, and the V(x) its first TD error uses, which the
    program's timing sets to 0 at every trial's start."""
    inv_z, V = ac_observe(v, uc, centres, inv_widths, offsets, counts, prune, e, y, ext)
    return inv_z, select(timing == TIMING_PROGRAM, zero_like(V), V)


# The actor-critic's constants as ac_learn takes them (one record, not ten arguments).
AcParams = namedtuple("AcParams", "exploration alpha lam gamma terminal_rule td_clip sigma_rate xi timing w_reset")


@njit(cache=True, inline="always")
def ac_learn(v, w, e_old, inv_z_old, e_new, y_old, y_new, uc_next, centres, inv_widths, offsets,
             counts, prune, ua, R, terminal, V, eps, sigma, s, learn, on, hp, ext=None):
    """Critic factors of x' (into e_new), TD error (Eq. 9), actor (Eq. 5) and critic (Eq. 8)
    updates. e_old, inv_z_old hold the factors of x, and y_old what `ac_observe` (or the previous
    call) wrote for x; on return e_old and y_old hold those of x', the next call's x. ua: the
    actor's inputs the update uses (those of x; of x' under the program's timing). Returns
    (delta, V(x') for the next step's TD error, s, 1/Z of x'); e_new, y_new are scratch.

    timing TIMING_PAPER: the critic learns at x and V(x') is re-read after the update;
    TIMING_PROGRAM (the authors' program): it learns at x' and the next step keeps V(x') as it
    was before the update. learn: whether the learners learn at this step; on: where the actor
    does (True, or a lane mask). hp: the learner's AcParams. Floats, or Lanes with (n, WIDTH)
    arrays (the critic's and the actor's) and tuples of Lanes (uc_next, ua). ext: the bases added
    while learning (critic.Extras, the program's timing: a new one at x' after the update), or None."""
    lam, timing = hp.lam, hp.timing
    inv_z_new, V_next = ac_observe(v, uc_next, centres, inv_widths, offsets, counts, prune, e_new, y_new, ext)
    delta = td_error(R, V, V_next, hp.gamma, terminal, hp.terminal_rule, hp.td_clip)
    if learn:
        s = actor_learn(w, ua, delta, eps, sigma, s, on, hp)
        if timing == TIMING_PROGRAM:
            update_value_kept(v, e_new, inv_z_new, lam * delta, e_new, inv_z_new, V_next, offsets,
                              counts, prune, y_new, y_new)
            add_basis(ext, uc_next, delta, counts)
        else:
            V_next = update_value_kept(v, e_old, inv_z_old, lam * delta, e_new, inv_z_new, V_next, offsets,
                                       counts, prune, y_old, y_new)
    keep_next(e_new, y_new, e_old, y_old, counts, prune)
    return delta, V_next, s, inv_z_new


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
def ac_learn_deferred(v, w, e_old, inv_z_old, e_new, y_new, uc_next, centres, inv_widths, offsets,
                      counts, ua, R, terminal, V, eps, sigma, s, on, hp):
    """`ac_learn` under the paper's timing, without pruning, learning, with the critic's weight
    update left to the caller: returns (delta, V(x'), s, 1/Z of x', g), and
    `critic.critic_update(v, g, y_old, counts, 0.0)` must run before v is next read (V(x') already
    includes it, as in `ac_learn`). e_old, y_old are left as they are, so that the caller can
    keep the factors for that update and swap buffers instead of copying (keep_next)."""
    inv_z_new, V_next = ac_observe(v, uc_next, centres, inv_widths, offsets, counts, 0.0, e_new, y_new)
    delta = td_error(R, V, V_next, hp.gamma, terminal, hp.terminal_rule, hp.td_clip)
    s = actor_learn(w, ua, delta, eps, sigma, s, on, hp)
    g = hp.lam * delta
    return (delta, value_after_update(V_next, g, e_old, inv_z_old, e_new, inv_z_new, offsets, counts), s,
            inv_z_new, g)


@njit(cache=True, inline="always")
def ico_learn(rho, z, x0, x0_next, mask, mu, rule, threshold):
    ico_update(rho, z, x0, x0_next, mask, mu, rule, threshold, True)


@njit(cache=True, inline="always")
def ico_learn_seen(rho, z, seen, x0, mask, mu, rule, threshold, learn):
    """reflex_timing before_step (the authors' program): at a state before its step, Eq. 2 from
    the reflex seen at the state before (seen) to this state's (x0), with this state's inputs z,
    where `learn`; then x0 is the reflex seen."""
    if learn:
        ico_update(rho, z, seen, x0, mask, mu, rule, threshold, True)
    for r in range(x0.shape[0]):
        seen[r] = x0[r]


@njit(cache=True, inline="always")
def decay_scale(count, decay):
    """The robot task's exploration factor exp(-count / decay) (count: goal arrivals); decay <= 0
    means no decay."""
    return 1.0 if decay <= 0.0 else math.exp(-count / decay)


def exploration_decay(count, decay):
    return decay_scale(count, float(decay))
