"""Experiment files: ROS 2 parameter YAML (`node: ros__parameters: {...}`), read by the nodes and
by the batch engine alike. One schema names every parameter, its type, range and meaning; the
nodes declare their ROS parameters from it, and `load` refuses a bad file before any work starts.
"""
import math
import os
import re
from dataclasses import dataclass, field

import yaml

from . import tasks
from .param_spec import SIM_PROTOCOL, ConfigError, Param, _p  # noqa: F401  (re-exported: the schema's types)

WILDCARD = "/**"

# Centres on the boxes of Barto, Sutton & Anderson (1983) in SI units: box midpoints for x
# (split at +-0.8 m) and theta (split at 0, +-1, +-6 deg); the open-ended outer boxes of x_dot and
# theta_dot have their centres at +-2.333 m/s and +-1.333 rad/s (config/paper.yaml says why).
BOXES_CENTRES = [-1.6, 0.0, 1.6,
                 -2.333333333, 0.0, 2.333333333,
                 -0.157079632679, -0.06108652382, -0.00872664626, 0.00872664626, 0.06108652382, 0.157079632679,
                 -1.333333333, 0.0, 1.333333333]


COMMON = [
    _p("use_sim_time", "bool", True, "Nodes take their time from /clock (the simulator's)."),
    _p("seed", "int", 1, "Seed of the counter-based noise (exploration and initial state).", lo=0),
    _p("run", "int", 0, "Index of the learning run; with seed it selects the noise streams.", lo=0),
    # Which learners run: every node must agree, so these belong in the /** section.
    _p("use_ico", "bool", True, "The ICO learner runs and O_ICO enters the mix."),
    _p("use_rl", "bool", True, "The actor-critic learner runs and O_RL enters the mix."),
    _p("task", "str", "cartpole", "The plant: cartpole (Sec. 5.1, section cartpole_sim), robot (Sec. 5.2, "
       "section robot_sim), or a task registered in DUAL_LEARNER_TASKS (tasks/__init__.py).",
       choices=tasks.names()),
    # How the two learners combine; the learners act on it too, so every node must agree.
    _p("combination", "str", "parallel", "parallel: O_COM = zeta (O_ICO + O_RL) (Eq. 10); sequential: ICO alone "
       "until switch_trial, then the actor-critic alone from ICO's weights (Sec. 4, Fig. 3); adaptive: "
       "O_COM = zeta_ICO O_ICO + zeta_RL O_RL with weights learned from a signal (Sec. 6; mixer.adapt_*).",
       choices=("parallel", "sequential", "adaptive")),
    _p("switch_trial", "int", 50, "sequential: the trial (0-based, counted as start_trial counts) from which the "
       "actor-critic takes over, its actor weights mapped from ICO's (docs/DESIGN.md); ICO stops there.", lo=1),
]
SHARED = ("use_ico", "use_rl", "seed", "run", "task", "combination", "switch_trial")
SIM_SECTIONS = {t.name: t.section for t in tasks.every()}


def _tasks_sections():
    """Every task's parameter sections (its sections module's SECTIONS), in the registry's order."""
    out = {}
    for t in tasks.every():
        out.update(t.load("sections").SECTIONS)
    return out

def _tasks_joined():
    """{node section: the sections it holds beside its own} of every task (its sections module's
    JOINED): e.g. the robot's world, which robot_sim and base_bridge both hold."""
    out = {}
    for t in tasks.every():
        out.update(getattr(t.load("sections"), "JOINED", {}))
    return out


JOINED = _tasks_joined()

SCHEMA = {
    **_tasks_sections(),
    "ico_learner": [
        _p("n_inputs", "int", 4, "Number of predictive inputs x_k.", lo=1, hi=64),
        _p("inputs", "str", "scaled", "Which observation the ICO learner reads.", choices=("scaled", "raw"), slot="ICO_RAW"),
        _p("rho0", "float_array", [1.0], "Fixed reflex weights, one per reflex.", lo=0.0),
        _p("mu", "float", 0.1, "Learning rate mu of Eq. 2.", lo=0.0, hi=1.0, slot="MU"),
        _p("rule", "str", "authors", "Update rule: literal (dx0 > thr), onset (|x0| rising, signed), "
           "authors (|x0| rising, mu |dx0| |x_k|).", choices=("literal", "onset", "authors"), slot="RULE"),
        _p("threshold", "float", 0.0, "The reflex change must exceed this for an update.", lo=0.0, hi=1e3, slot="THRESH"),
        _p("train_mask", "int_array", [], "Row-major n_reflexes x n_inputs 0/1 mask of the inputs each "
           "reflex trains; empty: every reflex trains every input.", lo=0, hi=1),
        _p("reflex_timing", "str", "after_step", "When Eq. 2 sees the reflex: after_step (from each step's "
           "transition, the reflex of x to that of x', with the inputs of x; a trial's failed state included) or "
           "before_step (the authors' program: at each state before its step, against the reflex seen at the state "
           "before, with this state's inputs; a trial's last state is never seen, so a failing step that jumps "
           "past the reflex band teaches nothing, and the reflex seen last carries over into the next trial).",
           choices=("after_step", "before_step"), slot="ICO_TIMING"),
        _p("start_trial", "int", 0, "The learner is switched on from this trial (0-based) on (Fig. 12).", lo=0, slot="ICO_START"),
        _p("weights_file", "str", "", "Weights saved here (atomically) at every trial end and on shutdown, "
           "and loaded at start if the file exists; empty: none."),
    ],
    "actor_critic": [
        _p("n_inputs", "int", 4, "Number of actor inputs x_k.", lo=1, hi=64),
        _p("actor_inputs", "str", "raw", "Which observation the actor reads.", choices=("scaled", "raw"), slot="ACTOR_RAW"),
        _p("critic_inputs", "str", "raw", "Which observation the critic reads.", choices=("scaled", "raw"), slot="CRITIC_RAW"),
        _p("alpha", "float", 0.5, "Actor learning rate alpha of Eq. 5.", lo=0.0, hi=1.0, slot="ALPHA"),
        _p("lam", "float", 0.5, "Critic learning rate lambda of Eq. 8.", lo=0.0, hi=1.0, slot="LAM"),
        _p("tau", "float", 0.2, "Time constant tau of Eq. 9 [s]; gamma = 1 - dt / tau.", lo=0.0, hi=1e4, lo_open=True),
        _p("xi", "float", 5.0, "Exploration scale xi of Eq. 4 (the learned sigma's maximum).", lo=0.0, hi=1e3, slot="XI"),
        _p("v_max", "float", 0.0, "V_max of Eq. 4.", lo=-1e6, hi=1e6, slot="VMAX"),
        _p("v_min", "float", -1.0, "V_min of Eq. 4.", lo=-1e6, hi=1e6, slot="VMIN"),
        _p("exploration", "str", "doya", "doya: Eq. 4; learned_sigma: the authors' Gullapalli-style sigma.",
           choices=("doya", "learned_sigma"), slot="EXPL"),
        _p("sigma_rate", "float", 0.5, "Learning rate of the learned sigma's parameter s.", lo=0.0, hi=10.0, slot="SIG_RATE"),
        _p("noise_filter", "float", 1.0, "Low-pass factor beta of e <- (1-beta) e + beta n; 1: white noise.",
           lo=0.0, hi=1.0, lo_open=True, slot="BETA"),
        _p("noise_decay", "float", 0.0, "Exploration scaled by exp(-arrivals / noise_decay); 0: no decay.",
           lo=0.0, hi=1e9, slot="DECAY"),
        _p("exploration_cap", "float", 1.0, "Eq. 4's factor min[1, max[0, .]] capped at this value (the group's "
           "robot controller: 0.1, so that xi sigma <= 0.5); 1: Eq. 4 as printed.", lo=0.0, hi=1.0, lo_open=True, slot="EXPL_CAP"),
        _p("eligibility_noise", "str", "applied", "The epsilon of Eq. 5: applied (the exploration Eq. 3 adds, after "
           "the low-pass filter) or draw (Eq. 4's epsilon from the unfiltered unit draw; the filtered one "
           "still drives the plant). The same with white noise.", choices=("applied", "draw"), slot="ELIG_DRAW"),
        _p("unit_draw", "str", "normal", "The exploration's unit draw n: normal (Box-Muller of the counter-based "
           "uniforms) or sum12 (twelve of those uniforms summed, minus 6: the authors' program's gauss(), mean 0 "
           "and variance 1 with lighter tails, bounded by +-6).", choices=("normal", "sum12"), slot="UNIT_DRAW"),
        _p("critic_counts", "int_array", [3, 3, 6, 3], "Bases per critic input dimension.", lo=1, hi=1000),
        _p("critic_centres", "float_array", BOXES_CENTRES,
           "Centres, dimension after dimension (sum of critic_counts values), in critic input units."),
        _p("critic_widths", "float_array", [], "Widths sigma of exp(-((u-c)/sigma)^2), like the centres; "
           "empty: twice the distance to the nearest neighbouring centre.", lo=0.0, lo_open=True),
        _p("prune", "float", 0.0, "Normalized activations below this are set to 0.", lo=0.0, hi=1.0, slot="PRUNE"),
        _p("add_bases", "bool", False, "The critic adds a Gaussian basis at the state where it learns when |delta| > "
           "add_td and no basis is active above add_activation there (the authors' NGnet.c; the cart-pole's "
           "one-run kernel, with td_timing program and prune > 0).", slot="ADD_BASES"),
        _p("add_activation", "float", 0.6, "A basis is added only where every basis's activation (not normalized, "
           "exp(-sum((u - c) / sigma)^2)) is below this.", lo=0.0, hi=1.0, slot="ADD_ACT"),
        _p("add_td", "float", 0.1, "A basis is added only where |delta| exceeds this.", lo=0.0, hi=1e6, slot="ADD_TD"),
        _p("add_width_scale", "float", 1.0, "An added basis's width in each dimension: this times the grid's width "
           "there (the program: the grid's).", lo=0.0, hi=1e3, lo_open=True, slot="ADD_WIDTH"),
        _p("max_bases", "int", 500, "The critic's bases at most, the grid's included (the program: 500).", lo=1,
           hi=100000, slot="MAX_BASES"),
        _p("td_terminal", "str", "terminal", "TD error at a terminal step: terminal (R - V), bootstrap (Eq. 9), "
           "absorbing (the state keeps its reward forever: R / (1 - gamma) - V), or none (delta = 0: nothing "
           "learns at a trial's last step, the group's robot controller).",
           choices=("terminal", "bootstrap", "absorbing", "none"), slot="TD_TERM"),
        _p("td_clip", "float", 0.0, "Clip delta to +-td_clip; 0: no clipping.", lo=0.0, hi=1e6, slot="TD_CLIP"),
        _p("td_timing", "str", "paper", "paper: the critic learns at x, the actor with the inputs of x, and V(x') is "
           "re-read after the update; program (the authors' program): both learn at x' after the plant step, "
           "the next step's V(x) is V(x') from before the update, and V(x) = 0 at a trial's start.",
           choices=("paper", "program"), slot="TD_TIMING"),
        _p("w_reset", "float", 0.0, "An actor weight is set to 0 once |w_k| >= w_reset (the authors' program: "
           "(int)|k| > 50, i.e. 51); 0: never.", lo=0.0, hi=1e9, slot="ACTOR_RESET"),
        _p("start_trial", "int", 0, "The learner is switched on from this trial (0-based) on (Fig. 12).", lo=0, slot="AC_START"),
        _p("learn_in_check", "bool", True, "The actor and critic keep learning in check trials (the cart-pole's "
           "two-trial rule in the authors' code); false: nothing learns there (the robot's success test).", slot="LEARN_CHECK"),
        _p("weights_file", "str", "", "Weights (w, v, s, goal arrivals) saved here atomically at every trial end and on "
           "shutdown, and loaded at start if the file exists; empty: none."),
    ],
    "mixer": [
        _p("zeta", "float", 0.5, "Scale factor zeta of Eq. 10.", lo=0.0, hi=1e3, lo_open=True, slot="ZETA"),
        _p("zeta_alone", "bool", True, "zeta also scales the output when only one learner runs.", slot="ZETA_ALONE"),
        _p("adapt_rate", "float", 0.01, "adaptive: the rate eta of the output weights' update "
           "zeta_j += eta c |O_j| (then zeta_j >= 0 and zeta_ICO + zeta_RL = 2 zeta).", lo=0.0, hi=1e3, slot="ADAPT_RATE"),
        _p("adapt_signal", "str", "reward", "adaptive: the signal c of that update: reward (R, as Sec. 6 proposes), "
           "reflex (minus the summed |x0|: a departure) or td (the TD error delta: a departure).",
           choices=("reward", "reflex", "td"), slot="ADAPT_SIGNAL"),
    ],
}
SECTIONS = tuple(SCHEMA)

# What a running node takes from the next step on (`ros2 param set`): rates, exploration, zeta,
# timeouts and publishing rates. Every other parameter shapes the run (the plant, the grid, the
# inputs, seeds, files, modes) and is read-only once the node runs.
LIVE = {
    **{sec: names for t in tasks.every() for sec, names in t.load("sections").LIVE.items()},
    "ico_learner": {"mu", "threshold"},
    "actor_critic": {"alpha", "lam", "tau", "xi", "v_max", "v_min", "sigma_rate", "noise_filter", "noise_decay",
                     "exploration_cap", "td_clip", "w_reset"},
    "mixer": {"zeta", "zeta_alone", "adapt_rate"},
}


def live_table():
    """docs/INTERFACE.md's table of the live parameters, made from LIVE (a test checks the doc)."""
    sims = list(SIM_SECTIONS.values())
    rows = []
    for sec in sims:  # the simulators with the same live parameters share a row
        same = [s for s in sims if LIVE.get(s) == LIVE.get(sec)]
        if same[0] == sec and LIVE.get(sec):
            rows.append((", ".join(f"`{s}`" for s in same), LIVE[sec]))
    rows += [(f"`{s}`", LIVE[s]) for s in SECTIONS if s not in sims and LIVE.get(s)]
    order = {s: [p.name for p in SCHEMA[s]] for s in SCHEMA}
    lines = ["| node | live parameters |", "|---|---|"]
    for label, names in rows:
        sec = label.strip("`").split("`")[0]
        lines.append(f"| {label} | " + ", ".join(f"`{n}`" for n in sorted(names, key=order[sec].index)) + " |")
    return "\n".join(lines) + "\n"


# The kernels' packed vectors (packing.py): the slotted parameters in schema order, then the values
# that several parameters make.
DERIVED_P = ("DT", "ICO_ON", "AC_ON", "GAMMA", "COMB", "SWITCH")
DERIVED_W = ("W_HALF", "W_MAX_STEPS")


def _slots(p):
    return () if p.slot is None else ((p.slot,) if isinstance(p.slot, str) else tuple(p.slot))


# The kernels' packed vectors, each named by its slots' prefix: P the learners' and the mixer's
# (no prefix), C the cart-pole's plant, W the robot's world.
VECTORS = {"P": "", "C": "C_", "W": "W_"}


def vector_of(slot):
    """The packed vector a slot belongs to (VECTORS)."""
    return next((v for v, pre in VECTORS.items() if pre and slot.startswith(pre)), "P")


def packed_fields(vector):
    """(section, Param, slot names) of every packed parameter of one vector (VECTORS)."""
    return [(sec, p, _slots(p)) for sec in SCHEMA for p in SCHEMA[sec]
            if _slots(p) and vector_of(_slots(p)[0]) == vector]


DERIVED = {"P": DERIVED_P, "C": ("C_DT",), "W": DERIVED_W}


def slot_names():
    """{vector: its slot names in its order} (VECTORS)."""
    return {v: tuple(n for _, _, ns in packed_fields(v) for n in ns) + DERIVED[v] for v in VECTORS}


def params_of(section):
    return {p.name: p for p in COMMON + SCHEMA[section]}


def holder(section, name):
    """The section that holds parameter `name` for the node of `section`: its own, or one it
    joins (JOINED); None if neither has it."""
    for s in (section, *JOINED.get(section, ())):
        if name in params_of(s):
            return s
    return None


def node_params(section):
    """{name: (Param, the section holding it)} of every parameter the node of `section` declares."""
    out = {}
    for s in (*JOINED.get(section, ()), section):
        out.update({n: (p, s) for n, p in params_of(s).items()})
    return out


def _check_number(v, p, where, integral):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{where}: expected {'an integer' if integral else 'a number'}, got {v!r}")
    if integral and not isinstance(v, int):
        raise ConfigError(f"{where}: expected an integer, got {v!r}")
    if not math.isfinite(v):
        raise ConfigError(f"{where}: must be finite, got {v!r}")
    if p.lo is not None and (v < p.lo or (p.lo_open and v == p.lo)):
        raise ConfigError(f"{where}: {v!r} is out of range ({'>' if p.lo_open else '>='} {p.lo})")
    if p.hi is not None and v > p.hi:
        raise ConfigError(f"{where}: {v!r} is out of range (<= {p.hi})")
    return v if integral else float(v)


def check_value(p, v, where):
    """The value v of parameter p, converted, or ConfigError naming `where`."""
    if p.kind == "bool":
        if not isinstance(v, bool):
            raise ConfigError(f"{where}: expected true or false, got {v!r}")
        return v
    if p.kind == "str":
        if not isinstance(v, str):
            raise ConfigError(f"{where}: expected a string, got {v!r}")
        if p.choices and v not in p.choices:
            raise ConfigError(f"{where}: {v!r} is not one of {', '.join(p.choices)}")
        return v
    if p.kind in ("float", "int"):
        return _check_number(v, p, where, p.kind == "int")
    if not isinstance(v, (list, tuple)):
        raise ConfigError(f"{where}: expected a list, got {v!r}")
    if p.length is not None and len(v) != p.length:
        raise ConfigError(f"{where}: expected {p.length} values, got {len(v)}")
    integral = p.kind == "int_array"
    return [_check_number(x, p, f"{where}[{i}]", integral) for i, x in enumerate(v)]


@dataclass
class Config:
    """Parameters by section, every default filled in."""
    sections: dict
    source: str = "<defaults>"
    given: dict = field(default_factory=dict)

    def __getitem__(self, section):
        return self.sections[section]

    def with_overrides(self, overrides):
        """A copy with {"section.name": value} overrides, each checked like a file entry."""
        sections = {s: dict(v) for s, v in self.sections.items()}
        for key, value in overrides.items():
            section, _, name = key.rpartition(".")
            targets = list(SCHEMA) if section == WILDCARD else [holder(section, name) if section in SCHEMA else None]
            if not all(t in SCHEMA and name in params_of(t) for t in targets):
                raise ConfigError(f"override {key}: unknown parameter")
            for t in targets:
                sections[t][name] = check_value(params_of(t)[name], value, f"override {key}")
        cfg = Config(sections, self.source, self.given)
        cross_check(cfg)
        return cfg


def defaults():
    cfg = Config({s: {p.name: p.default for p in COMMON + SCHEMA[s]} for s in SCHEMA})
    cross_check(cfg)
    return cfg


def _read(path):
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {' '.join(str(exc).split())}") from None


# -- Node names in parameter files, matched as rcl matches them ------------------------------------
# A key is a node's name (`mixer`), its fully qualified name (`/cartpole/mixer`, or `cartpole/mixer`),
# or a pattern with `*` (one name) and `**` (any number of names): `/**`, `/**/mixer`, `/cartpole/*`.
# rcl turns "/*" into "(/\w+)" (so "/**" into "(/\w+)*") and matches the whole name; a key without
# a leading slash gets one. Departure: a bare node name (no slash at all) matches that node in any
# namespace, as the presets need (rcl would read it as /mixer, in the root namespace only).
PARAMS_KEY = "ros__parameters"


def _flatten(doc, source, prefix=""):
    """(key, parameters) of a parameter document in the file's order; nested mappings are namespaces
    (`cartpole: {mixer: {ros__parameters: ...}}` is `cartpole/mixer`), as rcl reads them."""
    if not isinstance(doc, dict):
        raise ConfigError(f"{source}: expected a mapping of node names to {PARAMS_KEY}")
    out = []
    for key, body in doc.items():
        name = f"{prefix}/{key}" if prefix else str(key)
        if not isinstance(body, dict) or not body:
            raise ConfigError(f"{source}: section {name!r} must hold a mapping '{PARAMS_KEY}'")
        if PARAMS_KEY in body:
            if set(body) != {PARAMS_KEY} or not isinstance(body[PARAMS_KEY], dict):
                raise ConfigError(f"{source}: section {name!r} must hold exactly one mapping '{PARAMS_KEY}'")
            out.append((name, body[PARAMS_KEY]))
        else:
            out.extend(_flatten(body, source, name))
    return out


def _pattern(key):
    key = key if key.startswith("/") else "/" + key
    return re.compile(key.replace("/*", r"(/\w+)"))


def _last_name(key):
    return key.rstrip("/").rpartition("/")[2]


def key_targets(key, namespace=None, node=None):
    """The schema sections a parameter-file key reaches. namespace: the graph's (every node of it
    in that namespace under its section's name, this process's own node under `node` = (section,
    name)); None (the engine): any namespace."""
    own = {node[0]: node[1]} if node else {}
    if namespace is None:  # any namespace, and any of the own node's two names
        last = _last_name(key)
        found = [s for s in SCHEMA if last in ("*", "**", s, own.get(s))]
    elif "/" not in key and "*" not in key:  # a bare node name: in any namespace
        found = [s for s in SCHEMA if key == own.get(s, s)]
    else:
        ns = namespace.rstrip("/")
        pat = _pattern(key)
        found = [s for s in SCHEMA if pat.fullmatch(f"{ns}/{own.get(s, s)}")]
    # a node's key reaches the sections it joins (`ros2 param dump` of robot_sim gives the world)
    return found + [j for s in found for j in JOINED.get(s, ()) if j not in found]


# Parameters every rclpy node has of its own, which `ros2 param dump` writes beside the schema's.
RCLPY_PARAMETERS = ("start_type_description_service",)


def _dotted(params, prefix=""):
    """(name, value) with nested mappings as dotted names, as rcl reads them."""
    for name, value in params.items():
        if isinstance(value, dict):
            yield from _dotted(value, f"{prefix}{name}.")
        else:
            yield f"{prefix}{name}", value


def _can_match(key, node=None):
    last = _last_name(key)
    return last in ("*", "**") or last in SCHEMA or (node is not None and last == node[1])


def _check_entries(entries, source, node=None, agree=True):
    """Each key can reach a node of the package, each name is a parameter of a node it reaches, each
    value is checked; the graph-wide (SHARED) values of one file agree. Returns the checked entries."""
    checked, shared = [], {}
    for key, params in entries:
        if not _can_match(key, node):
            raise ConfigError(f"{source}: unknown section {key!r}: it names none of the package's nodes "
                              f"({', '.join(SECTIONS)}; a key may also be {WILDCARD}, /NAMESPACE/NODE or a "
                              "pattern with * and **)")
        targets = key_targets(key, None, node)
        body = {}
        for name, value in _dotted(params):
            where = f"{source}: {key}.{name}"
            if name in RCLPY_PARAMETERS or name.startswith("qos_overrides."):
                continue  # rclpy's own (`ros2 param dump` writes them); rclpy reads them itself
            known = [t for t in targets if name in params_of(t)]
            if not known:
                raise ConfigError(f"{where}: unknown parameter")
            body[name] = check_value(params_of(known[0])[name], value, where)
            if name in SHARED and agree:
                if name in shared and shared[name][1] != body[name]:
                    raise ConfigError(f"{source}: {name}: nodes disagree ({shared[name][0]}: {shared[name][1]}, "
                                      f"{key}: {body[name]}); it is the whole graph's: set it once, in the "
                                      f"{WILDCARD} section")
                shared[name] = (key, body[name])
        checked.append((key, body))
    return checked


def _merge(entries_of_files):
    """rcl's merge of several files: a key keeps the place of its first appearance, and a later
    file's values for it replace the earlier ones. A joined section's parameter (the robot's
    world), which several keys reach, is the later file's under whichever key it gives it: the
    earlier files' value under another key is dropped, else that key's earlier place would win."""
    merged = {}
    for f, entries in enumerate(entries_of_files):
        for key, body in entries:
            if f:
                for name in body:
                    held = _joined_holders(key, name)
                    for other, ob in merged.items():
                        if other != key and name in ob and held & _joined_holders(other, name):
                            del ob[name]
            merged.setdefault(key, {}).update(body)
    return list(merged.items())


JOINED_SECTIONS = {j for js in JOINED.values() for j in js}


def _joined_holders(key, name):
    return {t for t in key_targets(key) if t in JOINED_SECTIONS and name in params_of(t)}


def read_merged(path, node=None):
    """The parameter document of a file, or of a list of files applied in order (as several ROS 2
    --params-file: rcl's merge), each file checked on its own; returns (doc, name)."""
    paths = [path] if isinstance(path, (str, os.PathLike)) else list(path)
    entries = [_check_entries(_flatten(_read(p), str(p)), str(p), node) for p in paths]
    doc = {key: {PARAMS_KEY: body} for key, body in _merge(entries)}
    return doc, " + ".join(str(p) for p in paths)


def load(path, namespace=None, node=None):
    """Read and check an experiment file, or a list of them applied in order (the last wins, as
    for several ROS 2 --params-file); raises ConfigError naming the file and key. namespace and
    node: as key_targets takes them (a node's process); None: the engine's reading."""
    return from_dict(*read_merged(path, node), namespace=namespace, node=node, merged=True)


def from_dict(doc, source="<dict>", cross=True, namespace=None, node=None, merged=False):
    """A Config from a parameter document. The keys apply in their order (rcl's): a later key
    that reaches a node replaces what an earlier one gave it. The graph-wide parameters (SHARED:
    which learners run, how they combine, the seed, the task) are the whole graph's wherever they
    are given: a node's section (launch_ros writes its dict parameters there, `ros2 param dump`
    every parameter) gives them for every node; within one file they must agree (merged: the
    document merges several files, each checked on its own by read_merged)."""
    entries = _check_entries(_flatten(doc, source), source, node, agree=not merged)
    sections = {s: {p.name: p.default for p in COMMON + SCHEMA[s]} for s in SCHEMA}
    given, shared = {}, {}
    for key, body in entries:
        targets = key_targets(key, namespace, node)
        if not targets:
            continue  # another graph's node (another namespace)
        for name, value in body.items():
            if name in SHARED:
                shared[name] = value
                continue
            for t in targets:
                if name in params_of(t):
                    sections[t][name] = value
                    given.setdefault(t, set()).add(name)
    for name, value in shared.items():
        for t in SCHEMA:
            sections[t][name] = value
            given.setdefault(t, set()).add(name)
    cfg = Config(sections, source, given)
    if cross:
        cross_check(cfg)
    return cfg


def to_dict(cfg):
    """Every parameter of every node as a parameter document (the graph-wide ones under /**),
    which `from_dict` reads back to the same Config: what a results folder or the harness keeps."""
    # The parameters every node has (COMMON) under /** where all agree: rcl reads use_sim_time
    # there for every node (a bare node name reaches only the root namespace in rcl's reading).
    common = {p.name for p in COMMON if len({repr(cfg[s][p.name]) for s in SCHEMA}) == 1}
    doc = {WILDCARD: {PARAMS_KEY: {p.name: cfg[SECTIONS[0]][p.name] for p in COMMON if p.name in common}}}
    for s in SCHEMA:
        doc[s] = {PARAMS_KEY: {p.name: cfg[s][p.name] for p in COMMON + SCHEMA[s] if p.name not in common}}
    return doc


def cross_check(cfg):
    """Checks that involve more than one parameter."""
    src = cfg.source
    ico, ac = cfg["ico_learner"], cfg["actor_critic"]
    n_ref = len(ico["rho0"])
    if n_ref == 0:
        raise ConfigError(f"{src}: ico_learner.rho0: at least one reflex weight is needed")
    if ico["train_mask"] and len(ico["train_mask"]) != n_ref * ico["n_inputs"]:
        raise ConfigError(f"{src}: ico_learner.train_mask: expected {n_ref} x {ico['n_inputs']} values, "
                          f"got {len(ico['train_mask'])}")
    if not ac["v_max"] > ac["v_min"]:
        raise ConfigError(f"{src}: actor_critic.v_max: must be greater than v_min")
    counts = ac["critic_counts"]
    if not counts or any(c < 1 for c in counts):
        raise ConfigError(f"{src}: actor_critic.critic_counts: the critic grid is empty")
    if len(ac["critic_centres"]) != sum(counts):
        raise ConfigError(f"{src}: actor_critic.critic_centres: expected {sum(counts)} values "
                          f"(sum of critic_counts), got {len(ac['critic_centres'])}")
    if ac["critic_widths"] and len(ac["critic_widths"]) != sum(counts):
        raise ConfigError(f"{src}: actor_critic.critic_widths: expected {sum(counts)} values, "
                          f"got {len(ac['critic_widths'])}")
    for key in SHARED:
        values = {cfg[sec][key] for sec in SCHEMA}
        if len(values) > 1:
            raise ConfigError(f"{src}: {key}: nodes disagree ({', '.join(f'{sec}: {cfg[sec][key]}' for sec in SCHEMA)}); "
                              f"set it in the {WILDCARD} section")
    if not (ico["use_ico"] or ico["use_rl"]):
        raise ConfigError(f"{src}: {WILDCARD}.use_ico / use_rl: at least one learner must run")
    if ico["combination"] != "parallel" and not (ico["use_ico"] and ico["use_rl"]):
        raise ConfigError(f"{src}: {WILDCARD}.combination: {ico['combination']} combines two learners; "
                          f"use_ico and use_rl must both be true")
    if ac["add_bases"]:
        if ac["td_timing"] != "program" or not ac["prune"] > 0.0:
            raise ConfigError(f"{src}: actor_critic.add_bases: needs td_timing program and prune > 0 (the authors' "
                              "program's critic, whose activations are formed whole)")
        if not tasks.of(cfg).add_bases:
            raise ConfigError(f"{src}: actor_critic.add_bases: the cart-pole's kernel only")
    tasks.of(cfg).load("sections").check(cfg)
    try:
        critic_grid(cfg)
    except ValueError as exc:
        raise ConfigError(f"{src}: actor_critic.critic_centres: {exc}") from None


def sim_section(cfg):
    """The section of the task's simulator."""
    return SIM_SECTIONS[cfg["mixer"]["task"]]


def critic_grid(cfg):
    from .core.critic import Grid
    ac = cfg["actor_critic"]
    counts = ac["critic_counts"]
    edges = [0] + list(_cumsum(counts))
    centres = [ac["critic_centres"][a:b] for a, b in zip(edges[:-1], edges[1:])]
    widths = None
    if ac["critic_widths"]:
        widths = [ac["critic_widths"][a:b] for a, b in zip(edges[:-1], edges[1:])]
    return Grid(centres, widths)


def _cumsum(xs):
    s = 0
    for x in xs:
        s += x
        yield s
