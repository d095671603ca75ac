"""The point mass's parameter section."""
from dual_learner.param_spec import SIM_PROTOCOL, ConfigError, _p

SECTIONS = {
    "point_sim": SIM_PROTOCOL + [
        _p("dt", "float", 0.05, "Step [s] (semi-implicit Euler).", lo=0.0, hi=1.0, lo_open=True),
        _p("mass", "float", 1.0, "Mass [kg].", lo=0.0, hi=1e3, lo_open=True),
        _p("damping", "float", 0.1, "Velocity damping [1/s].", lo=0.0, hi=100.0),
        _p("force_gain", "float", 1.0, "F = -force_gain * O_COM [N].", lo=0.0, hi=1e3, lo_open=True),
        _p("x_limit", "float", 1.0, "Failure at |x| > x_limit (a wall) [m].", lo=0.0, hi=100.0, lo_open=True),
        _p("reflex_x", "float", 0.7, "Reflex x0 = +-1 beyond x > reflex_x, x < -reflex_x [m] (O_COM > 0 pushes "
           "towards -x).", lo=0.0, hi=100.0, lo_open=True),
        _p("v_range", "float", 1.0, "Half range of the velocity mapped onto [-1, 1] [m/s].", lo=0.0, lo_open=True),
        _p("init_v", "float", 0.6, "Initial velocity of every trial [m/s].", lo=-100.0, hi=100.0),
        _p("max_trial_steps", "int", 200, "A trial that lasts this many steps is a success.", lo=1),
        _p("max_trials", "int", 20, "Trials per learning run at most.", lo=1),
    ],
}
LIVE = {"point_sim": {"command_timeout", "state_every", "clock_every"}}


def check(cfg):
    p = cfg["point_sim"]
    if p["reflex_x"] >= p["x_limit"]:
        raise ConfigError(f"{cfg.source}: point_sim.reflex_x: the reflex must fire inside the walls")
    ico, ac = cfg["ico_learner"], cfg["actor_critic"]
    if ico["n_inputs"] != 2 or ac["n_inputs"] != 2 or len(ico["rho0"]) != 1:
        raise ConfigError(f"{cfg.source}: the point mass has 2 inputs (x, v) and 1 reflex")
