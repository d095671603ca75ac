"""The cart-pole's sections of the experiment schema (Sec. 5.1), its live parameters and its checks."""
from ...param_spec import SIM_PROTOCOL, ConfigError, _p

SECTIONS = {
    "cartpole_sim": SIM_PROTOCOL + [
        _p("dt", "float", 0.01, "Integration step [s] (RK4).", lo=0.0, hi=1.0, lo_open=True),
        _p("gravity", "float", 9.8, "g [m/s^2].", lo=0.0, hi=100.0, lo_open=True, slot="C_G"),
        _p("cart_mass", "float", 1.0, "M [kg].", lo=0.0, hi=1e3, lo_open=True, slot="C_M_CART"),
        _p("pole_mass", "float", 0.1, "m [kg].", lo=0.0, hi=1e3, lo_open=True, slot="C_M_POLE"),
        _p("half_length", "float", 0.5, "l, half the pole length [m].", lo=0.0, hi=100.0, lo_open=True, slot="C_L_HALF"),
        _p("mu_c", "float", 5e-4, "Cart friction coefficient.", lo=0.0, hi=10.0, slot="C_MU_C"),
        _p("mu_p", "float", 2e-6, "Pole friction coefficient.", lo=0.0, hi=10.0, slot="C_MU_P"),
        _p("friction", "bool", True, "Use the friction terms of Eq. 11-12."),
        _p("force_gain", "float", 10.0, "F = force_gain * O_COM [N].", lo=0.0, hi=1e4, lo_open=True, slot="C_GAIN"),
        _p("x_limit", "float", 2.4, "Failure at |x| > x_limit [m].", lo=0.0, hi=100.0, lo_open=True, slot="C_X_LIM"),
        _p("theta_limit_deg", "float", 12.0, "Failure at |theta| > theta_limit [deg].", lo=0.0, hi=90.0, lo_open=True, slot="C_TH_LIM"),
        _p("reflex_x", "float", 2.35, "Reflex x0 = +-1 beyond |x| > reflex_x [m].", lo=0.0, hi=100.0, lo_open=True, slot="C_REF_X"),
        _p("reflex_theta_deg", "float", 11.5, "Reflex x0 = +-1 beyond |theta| > reflex_theta [deg].", lo=0.0, hi=90.0, lo_open=True, slot="C_REF_TH"),
        _p("input_range", "float_array", [2.4, 3.5, 0.20943951023931956, 2.0],
           "Half ranges (x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]) mapped onto [-1, 1].",
           lo=0.0, lo_open=True, length=4, slot=("C_R_X", "C_R_XD", "C_R_TH", "C_R_THD")),
        _p("input_clip", "bool", True, "Clip the scaled inputs to [-1, 1].", slot="C_CLIP"),
        _p("init_x", "float", 2.1, "Initial cart position [m].", lo=-100.0, hi=100.0, slot="C_INIT_X"),
        _p("init_theta_deg", "float", 11.0, "Initial pole angle [deg].", lo=-90.0, hi=90.0, slot="C_INIT_TH"),
        _p("init_noise", "str", "gaussian", "Distribution of the initial x_dot and theta_dot.",
           choices=("gaussian", "uniform"), slot="C_INIT_UNIFORM"),
        _p("init_noise_xdot", "float", 0.007, "Std (gaussian) or half width (uniform) of the initial x_dot [m/s].",
           lo=0.0, hi=10.0, slot="C_INIT_SD_XD"),
        _p("init_noise_thetadot", "float", 0.004, "Std or half width of the initial theta_dot [rad/s].", lo=0.0, hi=10.0, slot="C_INIT_SD_THD"),
        _p("init_noise_per_trial", "bool", False, "Draw the initial velocities anew every trial "
           "(false: once per run, so every trial restarts from the same state).", slot="C_INIT_PER_TRIAL"),
        _p("max_trial_steps", "int", 50000, "A trial that lasts this many steps is a success.", lo=1, slot="C_MAX_STEPS"),
        _p("max_trials", "int", 1000, "Trials per learning run at most.", lo=1, slot="C_MAX_TRIALS"),
        _p("success_rule", "str", "single", "single: one trial of max_trial_steps; two_trial: then at once a "
           "second one with exploration and ICO learning off (if it fails, learning resumes as before); "
           "second_success: after the first such trial exploration and ICO learning are off for good, and "
           "the run succeeds at the next one (the authors' program).",
           choices=("single", "two_trial", "second_success"), slot="C_TWO_TRIAL"),
    ],
}
LIVE = {"cartpole_sim": {"command_timeout", "state_every", "clock_every"}}


def check(cfg):
    """Checks that involve more than one of the cart-pole's parameters."""
    sim = cfg["cartpole_sim"]
    if sim["reflex_x"] > sim["x_limit"] or sim["reflex_theta_deg"] > sim["theta_limit_deg"]:
        raise ConfigError(f"{cfg.source}: cartpole_sim.reflex_x / reflex_theta_deg: the reflex must fire "
                          "inside the failure limits")
