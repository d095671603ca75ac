"""Four runs in SIMD lanes: the four-lane kernel gives bitwise the one-run-at-a-time kernel's
results, and Lanes arithmetic is the scalar arithmetic lane by lane."""
import math

import numpy as np
import pytest
from numba import njit

from dual_learner import slots as S
from dual_learner.core import actor, ico, learners, mixer, td
from dual_learner.packing import pack
from dual_learner.simd import generic, lanes
from dual_learner.simd.borrow import shape_code
from dual_learner.simd.lanes import WIDTH as W
from dual_learner.tasks.cartpole import dynamics
from dual_learner.tasks.cartpole.batch import run_batch
from dual_learner.tasks.cartpole.lane_kernel import eligible
from dual_learner.tasks.common import DIVERGED, SUCCESS, TRIAL_LIMIT, learner_cfg

INITS = [(1.0, -1.0), (-1.8, -5.0), (2.1, 11.0), (0.0, 0.0), (-2.2, 8.0), (0.5, 3.0), (1.5, -9.0)]

CASES = {
    "combined": {},
    "two_trial_rule": {"cartpole_sim.success_rule": "two_trial", "cartpole_sim.max_trial_steps": 800},
    "onset_bootstrap_clip_filter": {"ico_learner.rule": "onset", "actor_critic.td_terminal": "bootstrap",
                                    "actor_critic.td_clip": 0.5, "actor_critic.noise_filter": 0.3},
    "literal_absorbing_scaled": {"ico_learner.rule": "literal", "actor_critic.td_terminal": "absorbing",
                                 "cartpole_sim.input_clip": False, "actor_critic.critic_inputs": "scaled",
                                 "actor_critic.actor_inputs": "scaled", "ico_learner.inputs": "raw",
                                 "mixer.zeta_alone": False, "cartpole_sim.init_noise_per_trial": True,
                                 "cartpole_sim.init_noise": "uniform", "cartpole_sim.friction": False},
    # A reflex weight of 1e300 makes the force infinite at the first reflex (huge exploration no
    # longer does: a state far outside the critic's grid is silent, not NaN).
    "diverging": {"ico_learner.rho0": [1e300], "actor_critic.xi": 1e3},
    "cap_draw_filter_no_terminal_delta": {"actor_critic.exploration_cap": 0.3, "actor_critic.eligibility_noise": "draw",
                                          "actor_critic.noise_filter": 0.2, "actor_critic.td_terminal": "none"},
    "weight_reset_second_success": {"actor_critic.w_reset": 2.0, "cartpole_sim.success_rule": "second_success",
                                    "cartpole_sim.max_trial_steps": 800},
    # The authors' program's timing of ICO: the reflex seen at each state before its step.
    "reflex_before_step": {"ico_learner.reflex_timing": "before_step", "cartpole_sim.max_trial_steps": 800},
    # The authors' program's unit draw, lane by lane.
    "sum12_draw": {"actor_critic.unit_draw": "sum12", "cartpole_sim.max_trial_steps": 800},
}


def _cfg(paper_cfg, over, learner="combined"):
    base = {"cartpole_sim.max_trial_steps": 2000, "cartpole_sim.max_trials": 25}
    base.update(over)
    return learner_cfg(paper_cfg.with_overrides(base), learner)


def _same(a, b):
    for k in a:
        assert a[k].dtype == b[k].dtype and np.array_equal(a[k].view(np.uint8), b[k].view(np.uint8)), k


@pytest.mark.parametrize("case", sorted(CASES))
def test_lanes_equal_one_run_at_a_time(paper_cfg, case):
    cfg = _cfg(paper_cfg, CASES[case])
    assert eligible(pack(cfg).P, pack(cfg).counts, shape_code(pack(cfg).counts), pack(cfg).rho0)
    inits = INITS + INITS[:3]  # 10 runs: lanes take new runs, and stand idle at the end
    kw = dict(record_trials=True, threads=1, progress=False)
    a = run_batch(cfg, inits, np.arange(len(inits)), kernel="lanes", **kw)
    b = run_batch(cfg, inits, np.arange(len(inits)), kernel="scalar", **kw)
    _same(a, b)
    if case == "diverging":
        assert (a["status"] == DIVERGED).any()
    else:
        assert (a["status"] == SUCCESS).any() or (a["status"] == TRIAL_LIMIT).any()
        assert len(set(a["steps"].tolist())) > 3  # the runs differ: no lane copies another


def test_the_unit_draw_reaches_the_runs(paper_cfg):
    """unit_draw sum12 changes the actor-critic's runs (the same seeds, another draw)."""
    a, b = (run_batch(_cfg(paper_cfg, {"actor_critic.unit_draw": d, "cartpole_sim.max_trial_steps": 800},
                           "actor_critic"), INITS, np.arange(len(INITS)), kernel="scalar", progress=False)
            for d in ("normal", "sum12"))
    assert not np.array_equal(a["steps"], b["steps"])


@pytest.mark.parametrize("learner", ["actor_critic", "ico"])
def test_lanes_equal_for_each_learner_alone(paper_cfg, learner):
    cfg = _cfg(paper_cfg, {}, learner)
    a = run_batch(cfg, INITS, np.arange(len(INITS)), kernel="lanes", record_trials=True, progress=False)
    b = run_batch(cfg, INITS, np.arange(len(INITS)), kernel="scalar", record_trials=True, progress=False)
    _same(a, b)


@pytest.mark.parametrize("learner", ["combined", "actor_critic", "ico"])
def test_lanes_equal_for_the_authors_program(authors_cfg, learner):
    """The authors' program's conventions (learned sigma, pruned critic, its update timing, the
    weight reset, the second_success rule, velocities drawn per trial, ICO's reflex before the
    step) in four lanes; only the bases added while learning run one run at a time."""
    assert authors_cfg["actor_critic"]["add_bases"]
    assert not eligible(pack(authors_cfg).P, pack(authors_cfg).counts, shape_code(pack(authors_cfg).counts),
                        pack(authors_cfg).rho0)
    cfg = _cfg(authors_cfg, {"cartpole_sim.max_trial_steps": 1500, "actor_critic.add_bases": False}, learner)
    pk = pack(cfg)
    assert pk.P[S.PRUNE] > 0.0 and int(pk.P[S.EXPL]) == actor.EXPLORATION_LEARNED
    assert int(pk.P[S.ICO_TIMING]) == ico.BEFORE_STEP
    assert eligible(pk.P, pk.counts, shape_code(pk.counts), pk.rho0)
    inits = INITS + INITS[:3]
    kw = dict(record_trials=True, threads=1, progress=False)
    a = run_batch(cfg, inits, np.arange(len(inits)), kernel="lanes", **kw)
    b = run_batch(cfg, inits, np.arange(len(inits)), kernel="scalar", **kw)
    _same(a, b)
    assert len(set(a["steps"].tolist())) > 3


def test_single_run_and_uncovered_configurations(paper_cfg):
    cfg = _cfg(paper_cfg, {})
    a = run_batch(cfg, INITS[:1], [3], kernel="lanes", progress=False)
    b = run_batch(cfg, INITS[:1], [3], kernel="scalar", progress=False)
    _same(a, b)
    # A learner switched on late (Fig. 12) is not covered: "auto" runs it one at a time,
    # "lanes" refuses before any work.
    late = _cfg(paper_cfg, {"actor_critic.start_trial": 5})
    for c in (late,):
        pk = pack(c)
        assert not eligible(pk.P, pk.counts, shape_code(pk.counts), pk.rho0)
        with pytest.raises(ValueError, match="four-lane"):
            run_batch(c, INITS[:2], [0, 1], kernel="lanes", progress=False)
        _same(run_batch(c, INITS[:2], [0, 1], progress=False),
              run_batch(c, INITS[:2], [0, 1], kernel="scalar", progress=False))
    with pytest.raises(ValueError, match="kernel"):
        run_batch(cfg, INITS[:1], [0], kernel="vector", progress=False)


@njit(cache=True)
def _lane_ops(a, b, out):
    x, y = lanes.load(a, 0), lanes.load(b, 0)
    res = (x + y, x - y, x * y, x / y, -x, 2.5 * x, x - 1.5, 3.0 / y, x > y, x < 0.0, x >= y, x <= 0.5,
           lanes.where(x > y, x, y), lanes.fabs(x), lanes.finite(x), x != y)
    for i in range(len(res)):
        lanes.store(out, W * i, res[i])
    return lanes.any_set(x > 1e300)


def _scalar_ops(x, y):
    """The same operations on float64 scalars (numpy: IEEE results for 0, inf, NaN operands)."""
    x, y = np.float64(x), np.float64(y)
    return [x + y, x - y, x * y, x / y, -x, 2.5 * x, x - 1.5, 3.0 / y, float(x > y), float(x < 0.0),
            float(x >= y), float(x <= 0.5), x if x > y else y, abs(x), float(np.isfinite(x)), float(x != y)]


def test_lane_arithmetic_is_scalar_arithmetic():
    rng = np.random.default_rng(5)
    special = [0.0, -0.0, math.inf, -math.inf, math.nan, 5e-324, 1e308]
    for _ in range(50):
        a = rng.choice(np.concatenate([rng.normal(0, 10, 8), special]), W)
        b = rng.choice(np.concatenate([rng.normal(0, 10, 8), special]), W)
        out = np.empty(W * 16)
        big = _lane_ops(a, b, out)
        assert big == bool((a > 1e300).any())
        got = out.reshape(16, W)
        for k in range(W):
            with np.errstate(all="ignore"):
                want = np.array(_scalar_ops(float(a[k]), float(b[k])))
            for i in range(16):
                g, w = got[i, k], want[i]
                assert (math.isnan(g) and math.isnan(w)) or np.float64(g).view(np.uint64) == np.float64(w).view(np.uint64), (i, a[k], b[k], g, w)


@njit(cache=True)
def _generic_on_lanes(a, b, out):
    x, y = lanes.load(a, 0), lanes.load(b, 0)
    res = (generic.select(x > y, x, y), generic.either(x < 0.0, y > 1.0), generic.absolute(x),
           generic.zero_like(x) + y, td.td_error(x, y, 2.0 * y, 0.95, x > 0.0, td.TERMINAL_ZERO, 0.5),
           td.td_error(x, y, y, 0.95, x > 0.0, td.TERMINAL_ABSORBING, 0.0), actor.doya_factor(x, 1.0, -1.0),
           mixer.mix(x, y, True, True, 0.5, True), mixer.mix(x, y, False, True, 0.5, False),
           dynamics.reflex(x, y, 2.35, 0.2), dynamics.scale(x, 2.4, True), dynamics.failed(x, y, 2.4, 0.2))
    for i in range(len(res)):
        lanes.store(out, W * i, res[i])


@njit(cache=True)
def _generic_on_floats(x, y):
    return (generic.select(x > y, x, y), 1.0 if generic.either(x < 0.0, y > 1.0) else 0.0, generic.absolute(x),
            generic.zero_like(x) + y, td.td_error(x, y, 2.0 * y, 0.95, x > 0.0, td.TERMINAL_ZERO, 0.5),
            td.td_error(x, y, y, 0.95, x > 0.0, td.TERMINAL_ABSORBING, 0.0), actor.doya_factor(x, 1.0, -1.0),
            mixer.mix(x, y, True, True, 0.5, True), mixer.mix(x, y, False, True, 0.5, False),
            dynamics.reflex(x, y, 2.35, 0.2), dynamics.scale(x, 2.4, True), 1.0 if dynamics.failed(x, y, 2.4, 0.2) else 0.0)


def test_generic_equations_on_lanes_equal_them_on_floats():
    """The functions the scalar and the four-lane kernels share (simd.generic's helpers, Eq. 4's
    factor, Eq. 9, Eq. 10, the reflex, scaling and failure test) give in each lane, bit for bit,
    what they give on that lane's floats, for ordinary and special values."""
    rng = np.random.default_rng(11)
    special = [0.0, -0.0, 3.0, -3.0, 0.3, -0.3, math.inf, -math.inf, math.nan]
    for _ in range(40):
        a = rng.choice(np.concatenate([rng.normal(0, 3, 8), special]), W)
        b = rng.choice(np.concatenate([rng.normal(0, 1, 8), special]), W)
        out = np.empty(W * 12)
        _generic_on_lanes(a, b, out)
        got = out.reshape(12, W)
        for k in range(W):
            want = _generic_on_floats(float(a[k]), float(b[k]))
            for i in range(12):
                g, w = got[i, k], want[i]
                assert (math.isnan(g) and math.isnan(w)) or np.float64(g).view(np.uint64) == np.float64(w).view(np.uint64), (i, a[k], b[k], g, w)


@njit(cache=True)
def _updates_on_lanes(a, b, rhoA, wA, mask, rule, expl, draw, out):
    x, y = lanes.load(a, 0), lanes.load(b, 0)
    on = x > -1.0
    z = (x, y, x * y, y - x)
    ico.ico_update(rhoA, z, (y,), (x,), mask, 0.1, rule, 0.05, on)
    actor.actor_update(wA, z, 0.5, y, x, on)
    res = learners.exploration_noise(x, y, 0.5 * x, y, x > 0.0, learners.ExplParams(expl, 2.0, 0.5, -1.0, 0.3, 0.7, draw, 0))
    for i in range(5):
        lanes.store(out, W * i, res[i])


@njit(cache=True)
def _updates_on_floats(x, y, rho, w, mask, rule, expl, draw):
    on = x > -1.0
    z = np.array([x, y, x * y, y - x])
    ico.ico_update(rho, z, np.array([y]), np.array([x]), mask, 0.1, rule, 0.05, on)
    actor.actor_update(w, z, 0.5, y, x, on)
    return learners.exploration_noise(x, y, 0.5 * x, y, 1.0 if x > 0.0 else 0.0,
                                      learners.ExplParams(expl, 2.0, 0.5, -1.0, 0.3, 0.7, draw, 0))


@pytest.mark.parametrize("rule", sorted(ico.RULES.values()))
@pytest.mark.parametrize("expl", sorted(actor.EXPLORATIONS.values()))
def test_updates_and_exploration_on_lanes_equal_them_on_floats(rule, expl):
    """Eq. 2 and Eq. 5 (masked by a lane's `on`) and the exploration (Eq. 4 filtered and capped,
    or the learned sigma) give in each lane, bit for bit, what they give on that lane's floats."""
    rng = np.random.default_rng(12 + rule)
    bits = lambda v: np.asarray(v, np.float64).view(np.uint64)  # noqa: E731
    learnt = held = 0
    for trial in range(30):
        a, b = rng.normal(0, 1.5, W), rng.normal(0, 0.8, W)
        rho0, w0 = rng.normal(0, 1, (4, W)), rng.normal(0, 1, (4, W))
        mask = np.array([[1, 0, 1, 1]], np.int64)
        rhoA, wA, out = rho0.copy(), w0.copy(), np.empty(5 * W)
        draw = trial % 2 == 1
        _updates_on_lanes(a, b, rhoA, wA, mask, rule, expl, draw, out)
        got = out.reshape(5, W)
        for k in range(W):
            rho, w = rho0[:, k].copy(), w0[:, k].copy()
            want = _updates_on_floats(float(a[k]), float(b[k]), rho, w, mask, rule, expl, draw)
            assert (bits(rhoA[:, k]) == bits(rho)).all() and (bits(wA[:, k]) == bits(w)).all()
            assert (bits(got[:, k]) == bits(np.array(want))).all(), (k, got[:, k], want)
        learnt += int((rhoA != rho0).any(axis=0).sum())
        held += int(((rhoA == rho0).all(axis=0) & (wA == w0).all(axis=0)).sum())
    assert learnt > 10 and held > 10  # lanes that learn and lanes left as they were, side by side


@njit(cache=True)
def _plant_step_on_lanes(s, F, on, pl, out):
    r = dynamics.step(lanes.load(s, 0), lanes.load(s, W), lanes.load(s, 2 * W), lanes.load(s, 3 * W),
                      lanes.load(F, 0), pl, lanes.load(on, 0))
    for i in range(7):
        lanes.store(out, W * i, r[i])


def test_the_plant_step_on_lanes_equals_it_on_floats_and_keeps_the_lanes_that_do_not_step(paper_cfg):
    """dynamics.step, the one plant step of both kernels and the simulator role: in each lane what
    it gives on that lane's floats (state, reward, failure, finiteness), and a lane that does not
    step keeps its state and is judged on it."""
    pl = dynamics.plant_params(dynamics.pack_plant(paper_cfg))
    rng = np.random.default_rng(5)
    bits = lambda v: np.asarray(v, np.float64).view(np.uint64)  # noqa: E731
    seen = set()
    for trial in range(40):
        s = np.concatenate([rng.normal(0, 2.0, W), rng.normal(0, 1, W), rng.normal(0, 0.25, W), rng.normal(0, 1, W)])
        F = rng.normal(0, 10, W)
        if trial % 5 == 4:
            F[trial % W] = np.nan
        on = np.array([1.0, 0.0, 1.0, 1.0])
        out = np.empty(7 * W)
        _plant_step_on_lanes(s, F, on, pl, out)
        got = out.reshape(7, W)
        for k in range(W):
            x, xd, th, thd = s[k], s[W + k], s[2 * W + k], s[3 * W + k]
            if on[k]:
                want = dynamics.step(x, xd, th, thd, F[k], pl, True)
            else:
                want = (x, xd, th, thd) + dynamics.step(x, xd, th, thd, F[k], pl, False)[4:]
            assert all(bits(got[i, k]) == bits(want[i]) or (math.isnan(got[i, k]) and math.isnan(want[i]))
                       for i in range(4)), (trial, k)
            assert got[4, k] == want[4] and bool(got[5, k]) == want[5] and bool(got[6, k]) == want[6]
            fail = abs(want[0]) > pl.x_lim or abs(want[2]) > pl.th_lim
            assert want[5] == fail and want[4] == (-1.0 if fail else 0.0)  # the failure and its reward
            assert want[6] == all(math.isfinite(v) for v in want[:4])
            seen.add((bool(on[k]), bool(want[5]), bool(want[6])))
    assert {(True, True, True), (True, False, True), (False, False, True), (True, False, False)} <= seen
