"""The gym task's section: which Gymnasium environment is the plant, and how its observation,
reflex, action and success map onto the learners (tasks/gym/sim.py reads them)."""
from ...param_spec import SIM_PROTOCOL, ConfigError, _p

SECTIONS = {
    "gym_sim": SIM_PROTOCOL + [
        _p("env_id", "str", "CartPole-v1", "The Gymnasium environment's id (gymnasium.make)."),
        _p("env_kwargs", "str", "", "Its keyword arguments as a YAML mapping, e.g. '{reset_noise_scale: 0.05}'; "
           "empty: none."),
        _p("dt", "float", 0.02, "The environment's step [s] (gamma = 1 - dt / tau); checked against the "
           "environment's own dt where it has one.", lo=0.0, hi=100.0, lo_open=True),
        _p("inputs", "int_array", [0, 1, 2, 3], "The observation's components that are the learners' inputs "
           "x_1..x_n, in order (ico_learner.n_inputs and actor_critic.n_inputs are their number)."),
        _p("input_range", "float_array", [2.4, 3.5, 0.2094, 2.0], "Half range of each input: scaled = "
           "input / range, clipped onto [-1, 1]."),
        _p("reflex_components", "int_array", [2, 0], "The observation's components of the reflex x0."),
        _p("reflex_threshold", "float_array", [0.2007, 2.35], "Each reflex component's band: it counts "
           "once |component| exceeds this."),
        _p("reflex_gain", "float_array", [1.0, -1.0], "Each component's sign in x0 = clip(sum gain sign(c) "
           "[|c| > threshold], -1, 1): +1 where a positive command corrects it."),
        _p("reflex_function", "str", "", "Instead of the band: an importable 'module:function' f(observation) "
           "-> x0 in [-1, 1]."),
        _p("action_scale", "float", 1.0, "Box(1): action = clip(action_scale * O_COM, low, high). "
           "Discrete(2): action 1 if action_scale * O_COM > 0, else 0.", lo=-1e6, hi=1e6),
        _p("reward", "str", "failure", "failure: the paper's r = -1 at termination, else 0; env: the "
           "environment's reward.", choices=("failure", "env")),
        _p("success", "str", "truncated", "A successful trial: truncated (the environment's time limit "
           "reached without termination) or steps (max_trial_steps reached).", choices=("truncated", "steps")),
        _p("max_trial_steps", "int", 0, "A trial ends after this many steps; 0: the environment's "
           "max_episode_steps.", lo=0),
        _p("max_trials", "int", 200, "Trials per learning run at most.", lo=1),
    ],
}
LIVE = {"gym_sim": {"command_timeout", "state_every", "clock_every"}}


def check(cfg):
    """What the file alone can check; the environment's spaces are checked when it is made."""
    g, where = cfg["gym_sim"], cfg.source
    n = len(g["inputs"])
    if len(g["input_range"]) != n or min(g["input_range"], default=1.0) <= 0:
        raise ConfigError(f"{where}: gym_sim.input_range: one positive half range per input ({n} inputs)")
    if not g["reflex_function"] and not (len(g["reflex_components"]) == len(g["reflex_threshold"])
                                         == len(g["reflex_gain"]) >= 1):
        raise ConfigError(f"{where}: gym_sim.reflex_components, reflex_threshold and reflex_gain: one of each per "
                          "reflex component (or a reflex_function)")
    ico = cfg["ico_learner"]
    for sec in ("ico_learner", "actor_critic"):
        if cfg[sec]["n_inputs"] != n:
            raise ConfigError(f"{where}: {sec}.n_inputs is {cfg[sec]['n_inputs']}; gym_sim.inputs names {n}")
    if len(ico["rho0"]) != 1:
        raise ConfigError(f"{where}: ico_learner.rho0: the gym task has one reflex")
