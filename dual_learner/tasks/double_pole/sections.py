"""The double pole's section of the experiment schema, its live parameters and its checks. The
masses and lengths are Bogdanov's (2004, Sec. 4); the failure rule, reflex, input ranges and
initial noise follow the paper's cart-pole (Sec. 5.1), each choice said where it is made."""
from ...param_spec import SIM_PROTOCOL, ConfigError, _p

SECTIONS = {
    "double_pole_sim": SIM_PROTOCOL + [
        _p("dt", "float", 0.01, "Integration step [s] (RK4), the paper's.", lo=0.0, hi=1.0, lo_open=True),
        _p("gravity", "float", 9.8, "g [m/s^2].", lo=0.0, hi=100.0, lo_open=True),
        _p("cart_mass", "float", 1.5, "m0 [kg] (Bogdanov 2004).", lo=0.0, hi=1e3, lo_open=True),
        _p("pole1_mass", "float", 0.5, "m1, the lower pole [kg] (Bogdanov 2004).", lo=0.0, hi=1e3, lo_open=True),
        _p("pole2_mass", "float", 0.75, "m2, the upper pole [kg] (Bogdanov 2004).", lo=0.0, hi=1e3, lo_open=True),
        _p("pole1_length", "float", 0.5, "L1, the lower pole's length [m] (Bogdanov 2004).", lo=0.0, hi=100.0, lo_open=True),
        _p("pole2_length", "float", 0.75, "L2, the upper pole's length [m] (Bogdanov 2004).", lo=0.0, hi=100.0, lo_open=True),
        _p("pole_inertias", "float_array", [], "Each pole's inertia about its centre [kg m^2]; empty: uniform rods "
           "(m L^2 / 12, Bogdanov's).", lo=0.0, lo_open=True),
        # The cart-pole's 10 N move its 1.1 kg at 9.1 m/s^2; 25 N gives the 2.75 kg here the same.
        _p("force_gain", "float", 25.0, "F = force_gain * O_COM [N], not limited.", lo=0.0, hi=1e4, lo_open=True),
        _p("x_limit", "float", 2.4, "Failure at |x| > x_limit [m].", lo=0.0, hi=100.0, lo_open=True),
        _p("theta_limit_deg", "float", 12.0, "Failure when either pole's |theta| > theta_limit [deg].",
           lo=0.0, hi=90.0, lo_open=True),
        _p("reflex_x", "float", 2.35, "The reflex pushes back beyond |x| > reflex_x [m].", lo=0.0, hi=100.0, lo_open=True),
        _p("reflex_theta_deg", "float", 11.5, "A pole beyond |theta| > reflex_theta votes [deg]; x0 is the "
           "clipped sum of the votes and the wall's.", lo=0.0, hi=90.0, lo_open=True),
        _p("reflex_signs", "int_array", [1, 0], "Each pole's vote: +1 push towards its lean (the cart-pole's "
           "reflex), -1 away from it, 0 none.", lo=-1, hi=1, length=2),
        _p("input_range", "float_array", [2.4, 3.5, 0.20943951023931956, 2.0, 0.20943951023931956, 2.0],
           "Half ranges (x [m], x_dot [m/s], theta1 [rad], theta1_dot [rad/s], theta2 [rad], theta2_dot "
           "[rad/s]) mapped onto [-1, 1].", lo=0.0, lo_open=True, length=6),
        _p("input_clip", "bool", True, "Clip the scaled inputs to [-1, 1]."),
        _p("init_x", "float", 0.0, "Initial cart position [m].", lo=-100.0, hi=100.0),
        _p("init_theta1_deg", "float", 3.0, "Initial angle of the lower pole [deg].", lo=-90.0, hi=90.0),
        _p("init_theta2_deg", "float", -3.0, "Initial angle of the upper pole [deg].", lo=-90.0, hi=90.0),
        _p("init_noise", "str", "gaussian", "Distribution of the initial velocities.", choices=("gaussian", "uniform")),
        _p("init_noise_xdot", "float", 0.007, "Std (gaussian) or half width (uniform) of the initial x_dot [m/s].",
           lo=0.0, hi=10.0),
        _p("init_noise_thetadot", "float", 0.004, "Std or half width of each pole's initial theta_dot [rad/s].",
           lo=0.0, hi=10.0),
        _p("init_noise_per_trial", "bool", False, "Draw the initial velocities anew every trial (false: once "
           "per run, so that every trial restarts from the same state)."),
        _p("max_trial_steps", "int", 50000, "A trial that lasts this many steps is a success.", lo=1),
        _p("max_trials", "int", 1000, "Trials per learning run at most.", lo=1),
    ],
}
LIVE = {"double_pole_sim": {"command_timeout", "state_every", "clock_every"}}


def check(cfg):
    """Checks that involve more than one parameter."""
    sim = cfg["double_pole_sim"]
    if sim["reflex_x"] > sim["x_limit"] or sim["reflex_theta_deg"] > sim["theta_limit_deg"]:
        raise ConfigError(f"{cfg.source}: double_pole_sim.reflex_x / reflex_theta_deg: the reflex must fire "
                          "inside the failure limits")
    if len(sim["pole_inertias"]) not in (0, 2):
        raise ConfigError(f"{cfg.source}: double_pole_sim.pole_inertias: two values (lower, upper pole) or none")
    ico, ac = cfg["ico_learner"], cfg["actor_critic"]
    if ico["n_inputs"] != 6 or ac["n_inputs"] != 6 or len(ac["critic_counts"]) != 6 or len(ico["rho0"]) != 1:
        raise ConfigError(f"{cfg.source}: the double pole has 6 inputs (x, x_dot, theta1, theta1_dot, theta2, "
                          "theta2_dot) and one reflex: ico_learner.n_inputs, actor_critic.n_inputs and "
                          "len(actor_critic.critic_counts) must be 6, len(ico_learner.rho0) 1")
