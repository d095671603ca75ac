"""Each equation against values computed by hand."""
import math

import numpy as np
import pytest

from dual_learner.core import actor, critic, ico, learners, mixer, noise, td
from dual_learner.tasks.cartpole import dynamics as cartpole


def test_reflex_signs_and_thresholds():
    r = lambda x, th_deg: cartpole.reflex(x, math.radians(th_deg), 2.35, math.radians(11.5))
    assert r(0.0, 0.0) == 0.0
    assert r(-2.36, 0.0) == 1.0 and r(0.0, 11.6) == 1.0
    assert r(2.36, 0.0) == -1.0 and r(0.0, -11.6) == -1.0
    assert r(-2.34, 11.4) == 0.0


def test_failure_limits():
    assert not cartpole.failed(2.4, math.radians(12.0), 2.4, math.radians(12.0))
    assert cartpole.failed(2.4001, 0.0, 2.4, math.radians(12.0))
    assert cartpole.failed(0.0, -math.radians(12.01), 2.4, math.radians(12.0))


def test_scaling_and_clip():
    assert cartpole.scale(1.2, 2.4, True) == 0.5
    assert cartpole.scale(-7.0, 3.5, True) == -1.0
    assert cartpole.scale(-7.0, 3.5, False) == -2.0


def test_ico_output_eq1():
    o = ico.ico_output(np.array([1.0]), np.array([-1.0]), np.array([2.0, 0.5]), np.array([0.25, -1.0]))
    assert o == pytest.approx(-1.0 + 0.5 - 0.5)


def _seq(rule, x0_seq, x, mu=0.1, thr=0.0, rho_start=(0.0, 0.0)):
    rho = np.array(rho_start, float)
    mask = np.ones((1, 2), np.int64)
    for a, b in zip(x0_seq[:-1], x0_seq[1:]):
        ico.ico_update(rho, np.array(x, float), np.array([a]), np.array([b]), mask, mu, rule, thr, True)
    return rho


def test_ico_literal_rule_only_positive_derivative():
    x = (0.5, -0.8)
    # 0 -> +1 (dx0 = +1) counts; +1 -> 0 (offset, dx0 = -1) does not.
    assert _seq(ico.RULE_LITERAL, [0, 1, 0], x) == pytest.approx([0.05, -0.08])
    # 0 -> -1 is a negative derivative: no change; -1 -> 0 has dx0 = +1 and counts.
    assert _seq(ico.RULE_LITERAL, [0, -1], x) == pytest.approx([0.0, 0.0])
    assert _seq(ico.RULE_LITERAL, [-1, 0], x) == pytest.approx([0.05, -0.08])


def test_ico_onset_rule_signed():
    x = (0.5, -0.8)
    assert _seq(ico.RULE_ONSET, [0, -1, 0], x) == pytest.approx([-0.05, 0.08])
    assert _seq(ico.RULE_ONSET, [0, 1, 0], x) == pytest.approx([0.05, -0.08])


def test_ico_authors_rule_absolute_values():
    x = (0.5, -0.8)
    assert _seq(ico.RULE_AUTHORS, [0, -1, 0, 1], x) == pytest.approx([0.1, 0.16])


def test_ico_threshold_and_mask():
    x = (0.5, -0.8)
    # A change of 0.4 below the threshold 0.5 is ignored, 0.6 above it is not.
    assert _seq(ico.RULE_AUTHORS, [0.0, 0.4], x, thr=0.5) == pytest.approx([0, 0])
    assert _seq(ico.RULE_AUTHORS, [0.0, 0.6], x, thr=0.5) == pytest.approx([0.03, 0.048])
    # Two reflexes, each training only its own input.
    rho = np.zeros(2)
    mask = np.array([[1, 0], [0, 1]], np.int64)
    ico.ico_update(rho, np.array([0.5, -0.8]), np.array([0.0, 0.0]), np.array([0.6, 0.0]), mask, 0.1,
                   ico.RULE_AUTHORS, 0.0, True)
    assert rho == pytest.approx([0.03, 0.0])
    ico.ico_update(rho, np.array([0.5, -0.8]), np.array([0.0, 0.0]), np.array([0.6, 0.0]), mask, 0.1,
                   ico.RULE_AUTHORS, 0.0, False)  # switched off
    assert rho == pytest.approx([0.03, 0.0])


def test_actor_eq3_eq4_eq5():
    # Eq. 4 with Vmax = 0, Vmin = -1: factor clip(-V, 0, 1)
    assert actor.doya_factor(0.0, 0.0, -1.0) == 0.0
    assert actor.doya_factor(-0.25, 0.0, -1.0) == 0.25
    assert actor.doya_factor(-3.0, 0.0, -1.0) == 1.0
    # Eq. 4 as the kernels run it (core/learners.exploration_noise), by hand: xi = 5, V = -0.25
    # gives sigma = 5 * 0.25 = 1.25 and, for the draw n = 2, eps = 2.5.
    from dual_learner.core.learners import ExplParams, exploration_noise
    doya = ExplParams(actor.EXPLORATION_DOYA, 5.0, 0.0, -1.0, 1.0, 1.0, False, 0)
    assert exploration_noise(2.0, -0.25, 0.0, 0.0, 1.0, doya) == pytest.approx((2.5, 2.5, 2.0, 0.0, 1.25))
    # low-pass (beta 0.5, e_prev 1): e = 1.5 steers and is Eq. 5's eps; half the exploration (scale 0.5)
    filt = doya._replace(beta=0.5)
    assert exploration_noise(2.0, -0.25, 1.0, 0.0, 0.5, filt) == pytest.approx((0.9375, 0.9375, 1.5, 1.5, 1.25))
    # draw: Eq. 5's eps from the unfiltered draw, the filtered one still steers
    assert exploration_noise(2.0, -0.25, 1.0, 0.0, 0.5, filt._replace(draw=True)) == pytest.approx(
        (0.9375, 1.25, 2.0, 1.5, 1.25))
    # Eq. 4's factor capped (0.5 -> 0.2): sigma = 1
    assert exploration_noise(2.0, -0.5, 0.0, 0.0, 1.0, doya._replace(cap=0.2)) == pytest.approx((2.0, 2.0, 2.0, 0.0, 1.0))
    # the authors' learned sigma: s = 0 gives xi / 2
    learned = doya._replace(exploration=actor.EXPLORATION_LEARNED)
    assert exploration_noise(2.0, -0.25, 0.0, 0.0, 1.0, learned) == pytest.approx((5.0, 5.0, 2.0, 0.0, 2.5))
    w = np.array([1.0, -2.0])
    x = np.array([0.5, 0.25])
    assert actor.actor_output(0.3, w, x) == pytest.approx(0.3 + 0.5 - 0.5)
    actor.actor_update(w, x, 0.5, -0.4, 2.0, True)
    assert w == pytest.approx([1.0 - 0.2, -2.0 - 0.1])
    actor.actor_update(w, x, 0.5, -0.4, 2.0, False)
    assert w == pytest.approx([1.0 - 0.2, -2.0 - 0.1])


def test_lowpass_and_learned_sigma():
    assert actor.lowpass(1.0, 3.0, 0.01) == pytest.approx(0.99 + 0.03)
    assert actor.learned_sigma(0.0, 5.0) == pytest.approx(2.5)
    # One step by hand: sigma = 2.5, unit draw n = 0.4, applied noise eps = sigma n = 1.0,
    # alpha = sigma_rate = 0.5, delta = 0.8, x = 2.
    w = np.zeros(1)
    s = actor.learned_sigma_update(w, np.array([2.0]), 0.0, 2.5 * 0.4, 2.5, 0.5, 0.5, 5.0, 0.8, True)
    assert w[0] == pytest.approx(0.5 * 0.8 * (1.0 / 6.25) * 2.0)
    assert s == pytest.approx(0.5 * 0.8 * ((1.0 - 6.25) * 0.5 / 6.25))
    # Clipping of both gradients at +-1: eps = 10 gives eps / sigma^2 = 1.6 and a sigma term of 7.5.
    w = np.zeros(1)
    s = actor.learned_sigma_update(w, np.array([1.0]), 0.0, 10.0, 2.5, 0.5, 0.5, 5.0, 1.0, True)
    assert w[0] == pytest.approx(0.5) and s == pytest.approx(0.5)


def test_learned_sigma_step_is_unbiased():
    """With eps = sigma n the sigma step's mean over unit draws n is zero: (n^2 - 1)(1 - sigma/5)
    has mean 0 (sigma = 4.5 keeps the clipping's share below 1e-4). Writing n for eps in the
    step, as an earlier reading did, gives a mean of (1/sigma^2 - 1)(1 - sigma/5) = -0.095."""
    n = noise.normals(7, 0, noise.STREAM_EXPLORATION, 0, 200_000)
    sigma = 4.5
    s0 = math.log(sigma / (5.0 - sigma))
    assert actor.learned_sigma(s0, 5.0) == pytest.approx(sigma)
    w, x = np.zeros(1), np.zeros(1)
    steps = np.array([actor.learned_sigma_update(w, x, s0, sigma * k, sigma, 0.5, 1.0, 5.0, 1.0, True) - s0 for k in n])
    se = steps.std() / math.sqrt(steps.size)
    assert abs(steps.mean()) < 3.0 * se, (steps.mean(), se)
    biased = np.clip((n * n - sigma * sigma) * (1.0 - sigma / 5.0) / sigma ** 2, -1.0, 1.0)
    assert biased.mean() < -20.0 * se
    # The actor step clip(eps / sigma^2) has mean zero as well.
    g = np.clip(sigma * n / sigma ** 2, -1.0, 1.0)
    assert abs(g.mean()) < 3.0 * g.std() / math.sqrt(g.size)


def test_actor_reset_large_weights():
    w = np.array([50.9, -51.0, 3.0, 60.0])
    actor.reset_large(w, 51.0, True)
    assert list(w) == [50.9, 0.0, 3.0, 0.0]
    w = np.array([1e6])
    actor.reset_large(w, 0.0, True)
    assert w[0] == 1e6


def test_td_error_variants():
    g = td.gamma_of(0.01, 0.2)
    assert g == pytest.approx(0.95)
    assert td.td_error(0.0, -0.2, -0.4, g, False, td.TERMINAL_ZERO, 0.0) == pytest.approx(0.95 * -0.4 + 0.2)
    assert td.td_error(-1.0, -0.2, -0.4, g, True, td.TERMINAL_ZERO, 0.0) == pytest.approx(-0.8)
    assert td.td_error(-1.0, -0.2, -0.4, g, True, td.TERMINAL_BOOTSTRAP, 0.0) == pytest.approx(-1.18)
    assert td.td_error(-1.0, 0.5, 0.0, g, True, td.TERMINAL_ZERO, 1.0) == -1.0
    # Absorbing: the terminal state keeps its reward forever, R / (1 - gamma) = 20 R here.
    assert td.td_error(1.0, 3.0, 7.0, g, True, td.TERMINAL_ABSORBING, 0.0) == pytest.approx(17.0)
    assert td.td_error(1.0, 3.0, 7.0, g, False, td.TERMINAL_ABSORBING, 0.0) == pytest.approx(1.0 + 0.95 * 7.0 - 3.0)
    # None (the group's robot controller): nothing learns at a trial's last step; other steps as Eq. 9.
    assert td.td_error(1.0, 3.0, 7.0, g, True, td.TERMINAL_NONE, 0.0) == 0.0
    assert td.td_error(1.0, 3.0, 7.0, g, False, td.TERMINAL_NONE, 0.0) == pytest.approx(1.0 + 0.95 * 7.0 - 3.0)


def test_exploration_cap_and_eligibility_noise():
    """ac_act by hand: Eq. 4's factor capped, and Eq. 5's epsilon from the filtered or the unit draw."""
    key = noise.stream_key(3, 0, noise.STREAM_EXPLORATION)
    n = noise.normal(key, 5)
    w, x = np.array([0.5]), np.array([2.0])
    # V = 25 between V_min 0 and V_max 50: factor 0.5, capped at 0.1; xi 5, scale 0.8; e_filt 0.3.
    mem = learners.AcMem(25.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0)

    def act(beta, cap, draw):
        xp = learners.ExplParams(actor.EXPLORATION_DOYA, 5.0, 50.0, 0.0, beta, cap, draw, 0)
        hp = learners.AcParams(actor.EXPLORATION_DOYA, 0.0, 0.0, 0.0, 0, 0.0, 0.0, 5.0, 0, 0.0, 0.0, False, False, xp)
        assert learners.ac_draw(hp, key, 5) == n
        o, m = learners.ac_act(hp, w, x, mem, n, 0.8)
        assert (m.V, m.inv_z, m.s) == (mem.V, mem.inv_z, mem.s)
        return o, m.eps, m.n, m.e_filt, m.sigma
    o, eps, n_used, e_filt, sigma = act(1.0, 1.0, False)  # white noise
    assert sigma == pytest.approx(2.5) and n_used == n and e_filt == 0.3
    assert eps == pytest.approx(0.8 * 2.5 * n) and o == pytest.approx(eps + 1.0)
    o, eps, _, _, sigma = act(1.0, 0.1, False)
    assert sigma == pytest.approx(0.5) and eps == pytest.approx(0.8 * 0.5 * n)
    # Low-pass filter 0.01: the plant gets the filtered noise; Eq. 5 gets it (applied) or the draw.
    filt = 0.99 * 0.3 + 0.01 * n
    o, eps, n_used, e_filt, _ = act(0.01, 1.0, False)
    assert e_filt == pytest.approx(filt) and n_used == e_filt and eps == pytest.approx(0.8 * 2.5 * filt)
    assert o == pytest.approx(0.8 * 2.5 * filt + 1.0)
    o2, eps, n_used, e_filt, _ = act(0.01, 1.0, True)
    assert o2 == o and e_filt == pytest.approx(filt) and n_used == n and eps == pytest.approx(0.8 * 2.5 * n)


def test_mixer_eq10():
    assert mixer.mix(1.0, 3.0, True, True, 0.5, True) == 2.0
    assert mixer.mix(1.0, 3.0, False, True, 0.5, True) == 1.5
    assert mixer.mix(1.0, 3.0, True, False, 0.5, False) == 1.0


def test_nearest_widths():
    c = [-9.0, -3.5, -0.5, 0.5, 3.5, 9.0]
    assert critic.nearest_widths(c) == pytest.approx([11.0, 6.0, 2.0, 2.0, 6.0, 11.0])
    assert critic.nearest_widths([-1.6, 0.0, 1.6]) == pytest.approx([3.2, 3.2, 3.2])


@pytest.mark.parametrize("preset", ["paper_cfg", "authors_cfg"])
def test_separable_critic_equals_direct_162_terms(preset, request):
    from dual_learner.config import critic_grid
    g = critic_grid(request.getfixturevalue(preset))
    assert g.M == 162
    C, S = g.dense()
    rng = np.random.default_rng(3)
    v = rng.normal(size=162)
    e = np.empty(g.centres.size)
    y = np.empty(162)
    f = np.empty(critic.scratch_size(g.counts, 0))
    assert f.size >= 162
    for _ in range(50):
        u = rng.uniform([-2.4, -2, -0.21, -2], [2.4, 2, 0.21, 2])
        ref = critic.features_direct(u, C, S)
        critic.features(u, g.centres, g.inv_widths, g.offsets, g.counts, 0.0, y, e)
        assert np.allclose(y, ref, rtol=1e-12, atol=1e-15)
        assert y.sum() == pytest.approx(1.0)
        inv_z = critic.exponentials(u, g.centres, g.inv_widths, g.offsets, g.counts, e)
        assert critic.value_of(v, e, inv_z, g.offsets, g.counts, 0.0, f) == pytest.approx(ref @ v, rel=1e-12)
        assert critic.value_of(v, e, inv_z, g.offsets, g.counts, 0.01, f) == pytest.approx(
            np.where(ref >= 0.01, ref, 0.0) @ v, rel=1e-12)


def test_critic_far_outside_the_grid_is_silent(authors_cfg):
    """A failed state with large velocities (seen in an authors'-code run: x_dot 17 m/s, theta_dot
    -25 rad/s) makes Z a subnormal whose inverse overflows: no basis speaks, V = 0, nothing is
    updated (an infinite 1/Z once turned the critic's weights into NaN)."""
    from dual_learner.config import critic_grid
    g = critic_grid(authors_cfg)
    e, f = np.empty(g.centres.size), np.empty(critic.scratch_size(g.counts, 0))
    v = np.ones(g.M)
    u = np.array([-2.15671991, 16.99047493, -0.27588829, -25.04677407])
    C, S = g.dense()
    a = np.exp(-np.sum(((u - C) / S) ** 2, axis=1))
    assert 0.0 < a.sum() < critic.Z_MIN or a.sum() == 0.0  # the case: 1 / Z is not finite
    inv_z = critic.exponentials(u, g.centres, g.inv_widths, g.offsets, g.counts, e)
    assert inv_z == 0.0
    for prune in (0.0, 0.001):
        assert critic.value_of(v, e, inv_z, g.offsets, g.counts, prune, f) == 0.0
    # Just inside the range the inverse is used as it is.
    assert 1.0 / np.nextafter(critic.Z_MIN, 1.0) < np.inf and not np.isfinite(1.0 / critic.Z_MIN)


def test_fused_update_equals_update_then_value():
    from dual_learner import config
    g = config.critic_grid(config.defaults())
    rng = np.random.default_rng(5)
    v = rng.normal(size=g.M)
    u0, u1 = np.array([0.3, -0.1, 0.02, 0.4]), np.array([0.31, -0.12, 0.025, 0.38])
    C, S = g.dense()
    y0, y1 = critic.features_direct(u0, C, S), critic.features_direct(u1, C, S)
    e0, e1 = np.empty(15), np.empty(15)
    z0 = critic.exponentials(u0, g.centres, g.inv_widths, g.offsets, g.counts, e0)
    z1 = critic.exponentials(u1, g.centres, g.inv_widths, g.offsets, g.counts, e1)
    f0, f1 = np.empty(critic.scratch_size(g.counts, 0)), np.empty(critic.scratch_size(g.counts, 0))
    v2 = v.copy()
    V1 = critic.value_of(v, e1, z1, g.offsets, g.counts, 0.0, f1)
    V = critic.update_value_of(v2, 0.25, (e0, z0, f0), (e1, z1, f1), V1, g.offsets, g.counts, 0.0)
    assert v2 == pytest.approx(v + 0.25 * y0, rel=1e-12)
    assert V == pytest.approx((v + 0.25 * y0) @ y1, rel=1e-12)


@pytest.mark.parametrize("prune", [0.0, 0.004])
@pytest.mark.parametrize("centres", [
    [[-1.6, 0, 1.6], [-2.3, 0, 2.3], [-0.15, -0.06, -0.01, 0.01, 0.06, 0.15], [-1.3, 0, 1.3]],
    [[-3, -1, 1, 3], [-3, -1, 1, 3]],
    [[-1, 0, 1], [-1, 1], [-2, 0, 2]],
])
def test_kept_factors_equal_recomputed(centres, prune):
    """The learner step keeps x''s factors for the next step (value_of, then keep_next) instead
    of forming them again: v and V(x') must be bitwise those of update_value_of, over a chain of
    states (the cart-pole, robot and an odd-dimensional grid)."""
    g = critic.Grid(centres)
    rng = np.random.default_rng(11)
    n = critic.scratch_size(g.counts, 0)
    v_ref = rng.normal(size=g.M)
    v_kept = v_ref.copy()
    e_old, e_new = np.empty(g.centres.size), np.empty(g.centres.size)
    f_old_ref, f_new_ref, f_old, f_new = (np.empty(n) for _ in range(4))
    u = rng.normal(size=g.D)
    z_old = critic.exponentials(u, g.centres, g.inv_widths, g.offsets, g.counts, e_old)
    critic.value_of(v_kept, e_old, z_old, g.offsets, g.counts, prune, f_old)
    for _ in range(20):
        u = u + 0.3 * rng.normal(size=g.D)
        z_new = critic.exponentials(u, g.centres, g.inv_widths, g.offsets, g.counts, e_new)
        V_ref = critic.value_of(v_ref, e_new, z_new, g.offsets, g.counts, prune, f_new_ref)
        V_kept = critic.value_of(v_kept, e_new, z_new, g.offsets, g.counts, prune, f_new)
        gl = rng.normal()
        V_ref = critic.update_value_of(v_ref, gl, (e_old, z_old, f_old_ref), (e_new, z_new, f_new_ref), V_ref,
                                       g.offsets, g.counts, prune)
        V_kept = critic.update_value_kept(v_kept, gl, (e_old, z_old, f_old), (e_new, z_new, f_new), V_kept,
                                          g.offsets, g.counts, prune)
        critic.keep_next(e_new, f_new, e_old, f_old, g.counts, prune)
        assert V_kept == V_ref
        assert np.array_equal(v_kept, v_ref)
        z_old = z_new


def test_critic_general_dimensions():
    """The two-dimensional robot critic (4 x 4) through the general path."""
    g = critic.Grid([[-3, -1, 1, 3], [-3, -1, 1, 3]])
    C, S = g.dense()
    u = np.array([0.4, -2.2])
    y = np.empty(16)
    e = np.empty(8)
    critic.features(u, g.centres, g.inv_widths, g.offsets, g.counts, 0.0, y, e)
    assert np.allclose(y, critic.features_direct(u, C, S), rtol=1e-12)


def test_noise_is_a_pure_function_and_standard_normal():
    a = noise.normals(7, 3, noise.STREAM_EXPLORATION, 0, 200000)
    b = noise.normals(7, 3, noise.STREAM_EXPLORATION, 0, 200000)
    assert np.array_equal(a, b)
    # Any window of the stream is the same numbers: a pure function of the counter.
    assert np.array_equal(noise.normals(7, 3, noise.STREAM_EXPLORATION, 1000, 10), a[1000:1010])
    c = noise.normals(7, 4, noise.STREAM_EXPLORATION, 0, 200000)
    d = noise.normals(7, 3, noise.STREAM_INITIAL, 0, 200000)
    assert not np.array_equal(a, c) and not np.array_equal(a, d)
    # Moments: the standard errors at n = 2e5 are 0.0022 (mean) and 0.0032 (variance).
    for s in (a, c, d):
        assert abs(s.mean()) < 0.011
        assert abs(s.var() - 1.0) < 0.016
    assert abs(np.corrcoef(a[:-1], a[1:])[0, 1]) < 0.011
    assert abs(np.corrcoef(a, c)[0, 1]) < 0.011


def test_the_programs_unit_draw_is_a_sum_of_twelve_uniforms():
    """unit_draw sum12 (the authors' gauss()): mean 0, variance 1, within +-6, and the lighter tails
    of a sum of twelve uniforms: kurtosis 3 - 1.2 / 12 = 2.9, against the normal's 3 (the
    standard error of either at n = 2e5 is about 0.011, so 0.04 tells them apart)."""
    n = 200_000
    a = noise.normals(7, 3, noise.STREAM_EXPLORATION, 0, n, noise.DRAW_SUM12)
    b = noise.normals(7, 3, noise.STREAM_EXPLORATION, 0, n)
    assert np.array_equal(a[50:60], noise.normals(7, 3, noise.STREAM_EXPLORATION, 50, 10, noise.DRAW_SUM12))
    assert abs(a.mean()) < 0.011 and abs(a.var() - 1.0) < 0.016 and np.abs(a).max() < 6.0

    def kurtosis(v):
        return float(np.mean((v - v.mean()) ** 4) / v.var() ** 2)
    assert abs(kurtosis(a) - 2.9) < 0.04 and abs(kurtosis(b) - 3.0) < 0.04
    assert abs(np.corrcoef(a[:-1], a[1:])[0, 1]) < 0.011


def test_exploration_decay_factor():
    from dual_learner.core.learners import exploration_decay
    assert exploration_decay(0, 200.0) == 1.0
    assert exploration_decay(200, 200.0) == pytest.approx(math.exp(-1.0))
    assert exploration_decay(500, 0.0) == 1.0  # no decay


def test_reflex_seen_before_the_step_as_the_authors_program():
    """reflex_timing before_step: Eq. 2 at each state before its step, from the reflex seen at the
    state before, with this state's inputs; the reflex seen last carries over. A failing step that
    jumps past the reflex band in one step (0 at the last state seen, the failed state never seen)
    teaches nothing."""
    mask = np.ones((1, 2), np.int64)
    rho, seen = np.zeros(2), np.zeros(1)
    ip, refl = learners.IcoParams(0.1, ico.RULE_AUTHORS, 0.0, True, False), ico.Reflexes(np.zeros(1), mask)

    def ico_learn_seen(rho, z, seen, x0, learn):
        learners.ico_act(ip, refl, rho, z, x0, seen, False, learn)
    # States seen before their steps: 0, 0, then -1 (into the band) with inputs (0.5, -0.8).
    for x0, z in ((0.0, (0.1, 0.1)), (0.0, (0.2, 0.2)), (-1.0, (0.5, -0.8))):
        ico_learn_seen(rho, np.array(z), seen, np.array([x0]), True)
    assert rho == pytest.approx([0.05, 0.08]) and seen[0] == -1.0  # |dx0| |z| of the state in the band
    # The next trial's first state (outside the band): -1 -> 0, no onset; a second onset counts again.
    ico_learn_seen(rho, np.array([0.3, 0.3]), seen, np.array([0.0]), True)
    assert rho == pytest.approx([0.05, 0.08])
    ico_learn_seen(rho, np.array([1.0, 1.0]), seen, np.array([1.0]), False)
    assert rho == pytest.approx([0.05, 0.08]) and seen[0] == 1.0  # learning off (a check trial): only seen


def test_a_failing_step_past_the_reflex_band_teaches_before_step_nothing(paper_cfg):
    """The ICO role on a trial whose last step jumps from outside the reflex band to the failed
    state: after_step learns from that transition, before_step (the program) never sees it."""
    from dual_learner.roles import IcoLearner, Observation

    def obs(reflex, first=False, last=False, step=0):
        z = np.array([0.5, -0.2, 0.9, 0.4])
        return Observation(z, z, np.array([reflex]), -1.0 if last else 0.0, first, last, last, False, 0, step)
    trial = [obs(0.0, first=True), obs(0.0, step=1), obs(0.0, step=2), obs(1.0, last=True, step=3)]
    got = {}
    for timing in ("after_step", "before_step"):
        ico_role = IcoLearner(paper_cfg.with_overrides({"ico_learner.reflex_timing": timing}))
        for o in trial:
            ico_role.on_observation(o)
        got[timing] = ico_role.rho.copy()
    assert got["after_step"] == pytest.approx(0.1 * np.array([0.5, 0.2, 0.9, 0.4]))  # mu |dx0| |z of x|
    assert not got["before_step"].any()
    # Entering the band at a state that is then stepped from: before_step learns with its inputs.
    ico_role = IcoLearner(paper_cfg.with_overrides({"ico_learner.reflex_timing": "before_step"}))
    for o in [obs(0.0, first=True), obs(1.0, step=1), obs(1.0, last=True, step=2)]:
        ico_role.on_observation(o)
    assert ico_role.rho == pytest.approx(0.1 * np.array([0.5, 0.2, 0.9, 0.4]))


def test_the_critic_adds_a_basis_where_none_is_active_and_the_error_is_large(authors_cfg):
    """add_bases (NGnet.c): at a state where every basis's activation is below 0.6 and |delta| > 0.1,
    a basis (weight 0) is centred there; it joins Z and its weight learns from then on."""
    from numba import njit

    from dual_learner.config import critic_grid
    with_extras = njit(lambda ext, u, iz, e, y, o, c, p: critic.with_extras(ext, u, iz, e, y, o, c, p))
    add_basis = njit(lambda ext, u, d, c: critic.add_basis(ext, u, d, c))
    g = critic_grid(authors_cfg)  # the program's narrow bases
    K, D = 3, 4
    inv_w = np.array([g.inv_widths[g.offsets[d]] for d in range(D)])
    ext = critic.Extras(np.zeros((K, D)), inv_w, np.zeros(1, np.int64), np.zeros(1), 0.6, 0.1)
    M = g.M
    e, y = np.empty(g.centres.size), np.zeros(M + K)
    u = np.array([0.8, 1.2, 0.07, 0.7])  # between the grid's centres
    inv_z0 = critic.exponentials(u, g.centres, g.inv_widths, g.offsets, g.counts, e)
    C, S = g.dense()
    a = np.exp(-np.sum(((u - C) / S) ** 2, axis=1))
    assert with_extras(ext, u, inv_z0, e, y, g.offsets, g.counts, 0.001) == inv_z0  # none added yet
    assert ext.amax[0] == pytest.approx(a.max(), rel=1e-12) and a.max() < 0.6
    add_basis(ext, u, 0.05, g.counts)  # |delta| too small
    assert ext.n[0] == 0
    add_basis(ext, u, -0.5, g.counts)
    assert ext.n[0] == 1 and ext.c[0] == pytest.approx(u)
    inv_z = with_extras(ext, u, inv_z0, e, y, g.offsets, g.counts, 0.001)
    assert inv_z == pytest.approx(1.0 / (a.sum() + 1.0), rel=1e-12)  # the new basis's activation there is 1
    assert y[M] == pytest.approx(inv_z) and ext.amax[0] == 1.0
    add_basis(ext, u, -0.5, g.counts)  # active enough now: nothing more
    assert ext.n[0] == 1


def test_the_summaries_statistics_against_scipy():
    from scipy import stats as sps

    from dual_learner import stats
    s = stats.share(36, 50)
    lo, hi = sps.binomtest(36, 50).proportion_ci(method="wilson")
    assert s["ci95"] == pytest.approx([lo, hi], rel=1e-9) and s["se"] == pytest.approx((0.72 * 0.28 / 50) ** 0.5)
    rng = np.random.default_rng(5)
    a, b = rng.integers(1, 40, 30), rng.integers(5, 60, 45)  # with ties
    u, p = stats.mann_whitney(a, b)
    ref = sps.mannwhitneyu(a, b, alternative="two-sided", method="asymptotic", use_continuity=False)
    assert u == pytest.approx(ref.statistic) and p == pytest.approx(ref.pvalue, rel=1e-9)
    d, se, p = stats.two_shares(99, 200, 95, 200)
    z = (99 / 200 - 95 / 200) / ((194 / 400) * (206 / 400) * (2 / 200)) ** 0.5
    assert d == pytest.approx(0.02) and p == pytest.approx(2 * sps.norm.sf(abs(z)))
    assert stats.quartiles([None, 1, 2, 3, 4]) == [1.75, 2.5, 3.25]
