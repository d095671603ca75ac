"""The double pole (tasks/double_pole): its dynamics checked independently (energy, a symbolic
Lagrangian derivation, the linear model's eigenvalues, MuJoCo's InvertedDoublePendulum), its
simulator role against its kernel, its commands and its bad input."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from dual_learner import config, roles
from dual_learner.presets import preset_paths
from dual_learner.tasks.common import learner_cfg
from dual_learner.tasks.double_pole import dynamics as dp
from dual_learner.tasks.double_pole.batch import run_batch

from .conftest import ROOT

BOGDANOV = dict(g=9.8, m0=1.5, m1=0.5, m2=0.75, L1=0.5, L2=0.75)


def _cfg(**over):
    return config.load(preset_paths("double_pole")).with_overrides(over)


def _plant(dt=0.01, **over):
    """The packed plant of the preset (no failure limits) with `over` in double_pole_sim."""
    over = {f"double_pole_sim.{k}": v for k, v in {"dt": dt, "x_limit": 100.0, "theta_limit_deg": 90.0,
                                                     "reflex_x": 100.0, "reflex_theta_deg": 90.0, **over}.items()}
    return dp.plant_params(dp.pack_plant(_cfg(**over)))


def _free(pl, s, n):
    """n unforced steps from s, no failure test: the states."""
    out = [s]
    for _ in range(n):
        s = dp.rk4(*s, 0.0, pl)
        out.append(s)
    return np.array(out)


def test_energy_is_conserved_without_force():
    # No friction in the model: the mechanical energy is constant up to RK4's error. Small swings
    # about the hanging rest, 10^5 steps of the paper's dt: drift below 1e-4 J (of 7.7 J).
    tr = _free(_plant(), (0.0, 0.0, math.pi - 0.05, 0.0, math.pi + 0.03, 0.0), 100_000)
    e = dp.energy(tr.T, **BOGDANOV)
    assert np.abs(e - e[0]).max() < 1e-4
    # A fall from near the upright through full turns (speeds of 15 rad/s), 10 s: RK4's fourth
    # order shows (dt / 10 cuts the error by more than 10^3), and at dt = 1 ms it is below 1e-5 J.
    s0 = (0.0, 0.0, 0.3, 0.0, -0.2, 0.5)
    err = {}
    for dt in (0.01, 0.001):
        tr = _free(_plant(dt), s0, int(round(10.0 / dt)))
        e = dp.energy(tr.T, **BOGDANOV)
        err[dt] = np.abs(e - e[0]).max()
    assert err[0.001] < 1e-5 and err[0.01] / err[0.001] > 1e3, err
    # The horizontal momentum is conserved too (no horizontal force on the system).
    p = (1.5 + 0.5 + 0.75) * tr[:, 1] + (0.5 * 0.25 + 0.75 * 0.5) * np.cos(tr[:, 2]) * tr[:, 3] \
        + 0.75 * 0.375 * np.cos(tr[:, 4]) * tr[:, 5]
    assert np.abs(p - p[0]).max() < 1e-6


def test_the_equations_agree_with_a_symbolic_lagrangian_derivation():
    sp = pytest.importorskip("sympy")
    t = sp.symbols("t")
    g, m0, m1, m2, L1, L2, F = sp.symbols("g m0 m1 m2 L1 L2 F", positive=True)
    x, a, b = (sp.Function(n)(t) for n in ("x", "a", "b"))
    l1, l2 = L1 / 2, L2 / 2
    I1, I2 = m1 * L1 ** 2 / 12, m2 * L2 ** 2 / 12
    # The bodies' centres: the cart at x, each pole's halfway up it, angles from the upright.
    p1 = (x + l1 * sp.sin(a), l1 * sp.cos(a))
    p2 = (x + L1 * sp.sin(a) + l2 * sp.sin(b), L1 * sp.cos(a) + l2 * sp.cos(b))

    def v2(p):
        return sp.diff(p[0], t) ** 2 + sp.diff(p[1], t) ** 2
    T = (m0 * sp.diff(x, t) ** 2 + m1 * v2(p1) + m2 * v2(p2) + I1 * sp.diff(a, t) ** 2 + I2 * sp.diff(b, t) ** 2) / 2
    V = g * (m1 * p1[1] + m2 * p2[1])
    Lg = T - V
    q = (x, a, b)
    eqs = [sp.diff(sp.diff(Lg, sp.diff(qi, t)), t) - sp.diff(Lg, qi) - (F if qi is x else 0) for qi in q]
    # The equations are linear in the accelerations: with numbers for everything else, a 3 x 3
    # linear system (solving it symbolically first takes minutes).
    acc = [sp.diff(qi, t, 2) for qi in q]
    A_, B_, C_ = sp.symbols("A_ B_ C_")
    eqs = [e.subs(dict(zip(acc, (A_, B_, C_)))) for e in eqs]
    vel = [sp.diff(qi, t) for qi in q]
    P_ = sp.symbols("p0:6")
    eqs = [e.subs(dict(zip(vel, P_[1::2]))).subs(dict(zip(q, P_[0::2]))) for e in eqs]
    rng = np.random.default_rng(3)
    pl = _plant()
    consts = {g: 9.8, m0: 1.5, m1: 0.5, m2: 0.75, L1: 0.5, L2: 0.75}
    for _ in range(5):
        s = rng.uniform(-2, 2, 6)
        f = float(rng.uniform(-20, 20))
        num = [e.subs({**consts, F: f, **dict(zip(P_, s))}) for e in eqs]
        sol = sp.solve(num, (A_, B_, C_))
        ref = [float(sol[v]) for v in (A_, B_, C_)]
        ours = dp.accelerations(s[2], s[3], s[4], s[5], f, pl)
        assert np.allclose(ours, ref, rtol=1e-10, atol=1e-10), (ours, ref)


def _jacobian(pl):
    def f(s, F):
        a, b, c = dp.accelerations(s[2], s[3], s[4], s[5], F, pl)
        return np.array([s[1], a, s[3], b, s[5], c])
    e = 1e-6
    A = np.column_stack([(f(z, 0.0) - f(-z, 0.0)) / (2 * e) for z in np.eye(6) * e])
    B = (f(np.zeros(6), e) - f(np.zeros(6), -e)) / (2 * e)
    return A, B


def test_the_small_angle_linearisation_has_the_linear_models_eigenvalues():
    # The linear model about the upright: D(0) q'' = K q + H F with K = diag(0, f1, f2), so the
    # eigenvalues are +-sqrt of eig(D(0)^-1 K): two zeros (the cart) and two real pairs.
    pl = _plant()
    A, B = _jacobian(pl)
    D0 = np.array([[pl.d1, pl.d2, pl.d3], [pl.d2, pl.d4, pl.d5], [pl.d3, pl.d5, pl.d6]])
    K = np.diag([0.0, pl.f1, pl.f2])
    mu = np.linalg.eigvals(np.linalg.solve(D0, K)).real
    lin = np.sort(np.concatenate([np.sqrt(np.abs(mu)) * np.sign(mu), -np.sqrt(np.abs(mu)) * np.sign(mu)]))
    ours = np.sort(np.linalg.eigvals(A).real)
    assert np.allclose(ours, lin, atol=1e-5), (ours, lin)
    assert np.allclose(B, np.concatenate([[0.0], np.linalg.solve(D0, [1.0, 0.0, 0.0])])[[0, 1, 0, 2, 0, 3]] * [0, 1, 0, 1, 0, 1])
    # Bogdanov's plant: two unstable modes, the fast one at 10.38 1/s (a time constant of 0.1 s,
    # which is why a trial from a few degrees ends within tenths of a second without control).
    assert np.allclose(ours[-2:], [4.0988, 10.3827], atol=1e-3)
    # And the plant is controllable from the cart's force (a linear state feedback can hold it).
    C = np.column_stack([np.linalg.matrix_power(A, k) @ B for k in range(6)])
    assert np.linalg.matrix_rank(C) == 6


def test_the_plant_agrees_with_mujocos_inverted_double_pendulum_where_the_models_agree():
    gym = pytest.importorskip("gymnasium")
    pytest.importorskip("mujoco")
    import mujoco
    env = gym.make("InvertedDoublePendulum-v5")
    m, d = env.unwrapped.model, env.unwrapped.data
    # The same bodies (its capsules' masses, lengths and inertias about the hinge axis), no
    # damping, gravity straight down; both integrate with RK4 at 0.01 s.
    m.dof_damping[:] = 0.0
    m.opt.gravity[:] = (0.0, 0.0, -9.81)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 and m.opt.timestep == 0.01
    pl = _plant(gravity=9.81, cart_mass=float(m.body_mass[1]), pole1_mass=float(m.body_mass[2]),
                pole2_mass=float(m.body_mass[3]), pole1_length=0.6, pole2_length=0.6,
                pole_inertias=[float(m.body_inertia[2][1]), float(m.body_inertia[3][1])])
    gear = float(m.actuator_gear[0, 0])
    mujoco.mj_resetData(m, d)
    s = (0.1, 0.0, 0.05, 0.0, -0.03, 0.0)
    # MuJoCo's second hinge is relative to the first pole; ours are absolute angles.
    d.qpos[:] = (s[0], s[2], s[4] - s[2])
    d.qvel[:] = (s[1], s[3], s[5] - s[3])
    rng = np.random.default_rng(0)
    for _ in range(50):
        F = float(rng.uniform(-0.2, 0.2)) * gear
        d.ctrl[:] = F / gear
        mujoco.mj_step(m, d)
        s = dp.rk4(*s, F, pl)
        theirs = (d.qpos[0], d.qvel[0], d.qpos[1], d.qvel[1], d.qpos[1] + d.qpos[2], d.qvel[1] + d.qvel[2])
        assert np.allclose(s, theirs, atol=1e-12, rtol=0.0), (s, theirs)
    env.close()
    # With these bodies too, a linear feedback F = k . s needs k_x < 0 (docs/REPORT.md, the gym
    # task's InvertedDoublePendulum): the closed loop's a0 is -74.9 k_x.
    A, B = _jacobian(pl)
    a0 = np.real(np.poly(A + np.outer(B, [1.0, 0, 0, 0, 0, 0])))[-1]
    assert a0 == pytest.approx(-74.85, abs=0.01)


@pytest.mark.parametrize("learner", ["combined", "actor_critic", "ico"])
def test_the_role_equals_the_kernel_bit_for_bit(learner):
    cfg = learner_cfg(_cfg(**{"double_pole_sim.max_trials": 25}), learner)
    log, weights, summary = roles.run_in_process(cfg)
    r = run_batch(cfg, [(0.0, 3.0, -3.0)], [0], record_trials=True, progress=False)
    n = int(r["trials"][0])
    assert summary["trials"] == n == 25 and summary["total_steps"] == int(r["steps"][0])
    assert [t["steps"] for t in log] == r["recs"][0, :n, 0].astype(int).tolist()
    assert np.array_equal(weights[:, :12], r["recs"][0, :n, 1:13])
    assert r["longest"][0] == max(t["steps"] for t in log)
    if learner != "actor_critic":
        assert (weights[-1, :6] != 0).any()  # ICO learned from its reflex


def test_the_reflex_votes_as_its_signs_say():
    D = dp.pack_plant(_cfg())
    th = math.radians(11.6)
    votes = {(1, 0): (1.0, 0.0, 1.0), (1, 1): (1.0, 1.0, 0.0), (1, -1): (1.0, -1.0, 1.0)}
    for signs, (lower, upper, apart) in votes.items():
        s1, s2 = signs
        assert dp.reflex(0.0, th, 0.0, D[dp.REF_X], D[dp.REF_TH], s1, s2) == lower
        assert dp.reflex(0.0, 0.0, th, D[dp.REF_X], D[dp.REF_TH], s1, s2) == upper
        assert dp.reflex(0.0, th, -th, D[dp.REF_X], D[dp.REF_TH], s1, s2) == apart
    assert dp.reflex(2.36, 0.0, 0.0, D[dp.REF_X], D[dp.REF_TH], 1, 0) == -1.0  # pushed back from the wall


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "dual_learner.cli", *args], capture_output=True, text=True, cwd=ROOT,
                          timeout=600)


@pytest.mark.parametrize("override,words", [
    ("double_pole_sim.pole1_mass=-1", "double_pole_sim.pole1_mass"),
    ("double_pole_sim.reflex_theta_deg=13", "the reflex must fire inside the failure limits"),
    ("double_pole_sim.reflex_signs=[1, 2]", "double_pole_sim.reflex_signs"),
    ("double_pole_sim.pole_inertias=[0.1]", "two values (lower, upper pole) or none"),
    ("ico_learner.n_inputs=4", "the double pole has 6 inputs"),
])
def test_bad_parameters_give_one_line(tmp_path, override, words):
    key, value = override.split("=", 1)
    f = tmp_path / "bad.yaml"
    sec, name = key.split(".")
    f.write_text(f"{sec}:\n  ros__parameters:\n    {name}: {value}\n")
    r = _cli("double_pole_fig8", "--config", "double_pole", "--config", str(f), "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and words in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert not os.path.exists(tmp_path / "out")


def test_the_experiments_run_and_a_cart_pole_file_is_refused(tmp_path):
    r = _cli("double_pole_fig7", "--runs", "2", "--max-trials", "5", "--out", str(tmp_path / "f7"))
    assert r.returncode == 0, r.stderr
    import json
    s = json.load(open(tmp_path / "f7" / "summary.json"))
    assert set(s["points"]) == {"a_lower_tilted", "b_apart"} and "provenance" in s
    for p in s["points"].values():
        for ln in ("combined", "actor_critic", "ico"):
            e = p["learners"][ln]
            assert 0.0 <= e["success_rate"] <= 1.0 and e["longest_trial_s"]["max"] > 0.0
    assert (tmp_path / "f7" / "fig7.png").stat().st_size > 10_000
    r = _cli("double_pole_fig6", "--grid", "2", "--runs", "1", "--max-trials", "3", "--out", str(tmp_path / "f6"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "f6" / "fig6.png").exists() and (tmp_path / "f6" / "fig6_ico.npz").exists()
    r = _cli("double_pole_fig8", "--config", "paper", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "is a double_pole experiment" in r.stderr
    # A sweep of it, with no line of sweep_file.py naming the task: the plain summary.
    (tmp_path / "sw.yaml").write_text("base: double_pole\nlearners: [combined, ico]\nruns: 2\nvariants:\n"
                                      "  - {label: short, set: {double_pole_sim.max_trials: 4}}\n"
                                      "  - {label: strong, set: {double_pole_sim.max_trials: 4, double_pole_sim.force_gain: 40.0}}\n")
    r = _cli("sweep", str(tmp_path / "sw.yaml"), "--out", str(tmp_path / "sw"))
    assert r.returncode == 0, r.stderr
    s = json.load(open(tmp_path / "sw" / "summary.json"))
    assert (tmp_path / "sw" / "runs.parquet").exists() and s["task"] == "double_pole"
    assert sorted((r["variant"], r["learner"]) for r in s["results"]) == [
        ("short", "combined"), ("short", "ico"), ("strong", "combined"), ("strong", "ico")]


def test_a_linear_policy_holds_the_double_pole_but_none_with_ico_s_signs():
    """What the learners' policies can do on this plant. The actor's O_RL = w . x (raw states) can
    hold it: the LQR gains in the actor's units hold it 500 s from the Fig. 7-like starts. ICO's
    O_ICO = sum rho_k x_k with rho_k >= 0 (the authors' rule only grows them; near the upright the
    reflex is silent) cannot make the upright stable, whatever its weights: for F = k . s the closed
    loop's characteristic polynomial has a0 = -c k_x and a1 = -c k_xdot (c > 0), a Hurwitz
    polynomial needs every coefficient positive, so a stabilising feedback has k_x < 0 and
    k_xdot < 0, where rho_x, rho_xdot >= 0 give k_x, k_xdot >= 0. (The cart-pole's is the other
    way round: its stabilising k_x is positive, as ICO learns it.)"""
    scipy_linalg = pytest.importorskip("scipy.linalg")
    pl = _plant()
    A, B = _jacobian(pl)

    def coeffs(k):
        return np.real(np.poly(A + np.outer(B, k)))
    c0 = coeffs(np.zeros(6))
    C = np.column_stack([coeffs(e) - c0 for e in np.eye(6)])  # rows s^6 .. s^0, columns k_x .. k_th2dot
    k = np.random.default_rng(1).normal(0, 10, 6)
    assert np.allclose(coeffs(k), c0 + C @ k, atol=1e-6)  # affine in the gains
    assert c0[-1] == pytest.approx(0.0, abs=1e-9) and c0[-2] == pytest.approx(0.0, abs=1e-9)
    assert C[-1, 0] < -100 and np.allclose(C[-1, 1:], 0.0, atol=1e-9)  # a0 = C[-1, 0] k_x
    assert C[-2, 1] < -100 and np.allclose(np.delete(C[-2], 1), 0.0, atol=1e-9)  # a1 = C[-2, 1] k_xdot
    # The paper's cart-pole (no friction): its a0 = +c k_x, so there a positive rho_x is needed.
    from dual_learner.tasks.cartpole import dynamics as cp

    def cart(s, F):
        a, b = cp.accelerations(s[1], s[2], s[3], F, 9.8, 1.0, 0.1, 0.5, 0.0, 0.0)
        return np.array([s[1], a, s[3], b])
    e = 1e-6
    Ac = np.column_stack([(cart(z, 0.0) - cart(-z, 0.0)) / (2 * e) for z in np.eye(4) * e])
    Bc = (cart(np.zeros(4), e) - cart(np.zeros(4), -e)) / (2 * e)
    assert np.real(np.poly(Ac + np.outer(Bc, [1.0, 0, 0, 0])))[-1] > 10.0
    # The LQR (Q = diag(1, 1, 100, 1, 100, 1), R = 0.01) as the actor's weights: F = 25 O_RL.
    P = scipy_linalg.solve_continuous_are(A, B[:, None], np.diag([1, 1, 100, 1, 100, 1.0]), np.array([[0.01]]))
    w = -(B @ P) / 0.01 / 25.0
    assert w[0] < 0 and w[1] < 0 and w[4] < 0  # against x, x_dot and the upper pole's lean
    for init in ((0.0, 2.0, 0.0), (0.0, 2.0, -2.0)):
        s = (init[0], 0.0, math.radians(init[1]), 0.0, math.radians(init[2]), 0.0)
        pl12 = _plant(x_limit=2.4, theta_limit_deg=12.0, reflex_x=2.35, reflex_theta_deg=11.5)
        for _ in range(50000):
            s, _, fail, _ = dp.step(s, 25.0 * float(np.dot(w, s)), pl12)
            assert not fail
