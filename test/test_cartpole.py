"""The plant: RK4 against scipy, conservation laws, and the no-learning check of Figs. 9-11."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dual_learner.tasks.cartpole import dynamics as cartpole

PLANT = (9.8, 1.0, 0.1, 0.5)


def _rhs(F, mu_c=5e-4, mu_p=2e-6):
    def f(t, s):
        a, b = cartpole.accelerations(s[1], s[2], s[3], F, *PLANT, mu_c, mu_p)
        return [s[1], a, s[3], b]
    return f


def _integrate(s, F, steps, dt=0.01, mu_c=5e-4, mu_p=2e-6):
    for _ in range(steps):
        s = cartpole.rk4(*s, F, dt, *PLANT, mu_c, mu_p)
    return np.array(s)


def test_rk4_matches_solve_ivp():
    s0 = (0.1, 0.2, 0.05, -0.3)
    ours = _integrate(s0, 1.5, 100)
    ref = solve_ivp(_rhs(1.5), (0, 1.0), s0, rtol=1e-11, atol=1e-12, method="DOP853").y[:, -1]
    # RK4's global error at dt = 0.01 over 1 s is of order 1e-9 here.
    assert np.allclose(ours, ref, atol=1e-7)


def test_rk4_is_fourth_order():
    # Without friction: sgn(x_dot) is discontinuous and would cut the order.
    s0 = (0.0, 0.0, 0.2, 0.0)
    ref = solve_ivp(_rhs(0.0, 0.0, 0.0), (0, 0.5), s0, rtol=1e-12, atol=1e-13, method="DOP853").y[:, -1]
    e1 = np.abs(_integrate(s0, 0.0, 50, 0.01, 0.0, 0.0) - ref).max()
    e2 = np.abs(_integrate(s0, 0.0, 100, 0.005, 0.0, 0.0) - ref).max()
    assert 10 < e1 / e2 < 22  # 2^4 = 16


def test_energy_and_momentum_conserved_without_friction_and_force():
    s = (0.0, 0.3, 0.3, -0.5)
    E0 = cartpole.energy(s)
    p = lambda s: 1.1 * s[1] + 0.1 * 0.5 * s[3] * math.cos(s[2])  # total horizontal momentum
    p0 = p(s)
    for _ in range(20):
        s = _integrate(s, 0.0, 10, mu_c=0.0, mu_p=0.0)
        assert cartpole.energy(s) == pytest.approx(E0, rel=1e-6)  # RK4 drift only
        assert p(s) == pytest.approx(p0, abs=1e-7)  # RK4 conserves it only to its truncation error


def test_friction_dissipates_energy():
    s = (0.0, 0.3, 0.05, -0.5)
    E0 = cartpole.energy(s)
    s1 = _integrate(s, 0.0, 10, mu_c=0.05, mu_p=0.01)
    assert cartpole.energy(s1) < E0


def test_positive_force_pushes_cart_right_and_tilts_pole_left():
    a, b = cartpole.accelerations(0.0, 0.0, 0.0, 10.0, *PLANT, 0.0, 0.0)
    assert a > 0 and b < 0
    # Gravity makes a pole leaning right (theta > 0) fall further right.
    _, b = cartpole.accelerations(0.0, 0.1, 0.0, 0.0, *PLANT, 0.0, 0.0)
    assert b > 0


def test_fig9_to_11_fixed_weights(paper_cfg):
    """Figs. 9-11 without learning: the printed weights balance the system from (2.1 m, 11 deg); the
    rho part alone pushes hard right and the pole passes -12 deg after ~0.1 s; the w part alone
    pushes hard left and the pole passes +12 deg after ~0.03 s."""
    from dual_learner.tasks.cartpole.experiments import FIG9_RHO, FIG9_W, fixed_weight_run
    both = fixed_weight_run(paper_cfg, FIG9_RHO, FIG9_W)
    assert len(both) == 50001
    assert np.abs(both[-1, 1:5]).max() < 1e-3  # at rest at the centre, upright
    assert np.abs(np.degrees(both[:, 3])).max() < 12.0
    assert both[0, 5] > 0  # first push to the right
    rho = fixed_weight_run(paper_cfg, FIG9_RHO, (0, 0, 0, 0))
    assert rho[0, 5] > 40.0 and math.degrees(rho[-1, 3]) < -12.0 and 0.05 <= rho[-1, 0] <= 0.2
    w = fixed_weight_run(paper_cfg, (0, 0, 0, 0), FIG9_W)
    assert w[0, 5] < -20.0 and math.degrees(w[-1, 3]) > 12.0 and w[-1, 0] <= 0.06
