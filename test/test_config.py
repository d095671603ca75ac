"""Bad experiment files are refused before any work, naming the file and the key."""
import os
import subprocess
import sys

import pytest
import yaml

from dual_learner import config
from dual_learner.config import ConfigError

from .conftest import CONFIG


def _write(tmp_path, mutate):
    with open(os.path.join(CONFIG, "paper.yaml")) as f:
        doc = yaml.safe_load(f)
    mutate(doc)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(doc))
    return str(p)


def _set(section, key, value):
    def m(doc):
        doc[section]["ros__parameters"][key] = value
    return m


BAD = {
    "unknown key": (_set("actor_critic", "alpah", 0.5), "actor_critic.alpah"),
    "wrong type": (_set("ico_learner", "mu", "fast"), "ico_learner.mu"),
    "nan": (_set("actor_critic", "lam", float("nan")), "actor_critic.lam"),
    "zero dt": (_set("cartpole_sim", "dt", 0.0), "cartpole_sim.dt"),
    "negative dt": (_set("cartpole_sim", "dt", -0.01), "cartpole_sim.dt"),
    "rate out of range": (_set("actor_critic", "alpha", 1.5), "actor_critic.alpha"),
    "empty critic grid": (_set("actor_critic", "critic_counts", []), "critic_counts"),
    "bad choice": (_set("ico_learner", "rule", "hebb"), "ico_learner.rule"),
    "bool for number": (_set("mixer", "zeta", True), "mixer.zeta"),
    "unknown section": (lambda d: d.update({"mixr": {"ros__parameters": {}}}), "mixr"),
    "nodes disagree on a learner": (_set("mixer", "use_ico", False), "use_ico"),
    "no learner": (lambda d: d["/**"]["ros__parameters"].update(use_ico=False, use_rl=False), "use_ico"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_file_refused_with_key_and_file(tmp_path, case):
    mutate, key = BAD[case]
    path = _write(tmp_path, mutate)
    with pytest.raises(ConfigError) as exc:
        config.load(path)
    assert key in str(exc.value) and path in str(exc.value)


def test_presets_load(paper_cfg, authors_cfg):
    from dual_learner.cli import preset_paths
    assert paper_cfg["actor_critic"]["alpha"] == 0.5
    assert authors_cfg["ico_learner"]["rule"] == "authors"
    assert authors_cfg["cartpole_sim"]["friction"] is False
    # The authors' program's conventions, each a named parameter.
    assert authors_cfg["actor_critic"]["exploration"] == "learned_sigma"
    assert authors_cfg["actor_critic"]["td_timing"] == "program" and authors_cfg["actor_critic"]["w_reset"] == 51.0
    assert authors_cfg["cartpole_sim"]["success_rule"] == "second_success"
    assert authors_cfg["cartpole_sim"]["init_noise_per_trial"] is True
    assert authors_cfg["mixer"]["zeta_alone"] is False
    group = config.load(preset_paths("robot_group_code"))
    assert group["mixer"]["task"] == "robot" and group["robot_world"]["arena_size"] == 35.0


def test_files_overlay_in_order(tmp_path):
    """Several files, the last winning (as several ROS 2 --params-file); each file's own names are
    checked with its name."""
    over = tmp_path / "over.yaml"
    over.write_text("actor_critic:\n  ros__parameters:\n    alpha: 0.25\n")
    over = str(over)
    cfg = config.load([os.path.join(CONFIG, "paper.yaml"), over])
    assert cfg["actor_critic"]["alpha"] == 0.25 and cfg["actor_critic"]["lam"] == 0.5
    bad = tmp_path / "bad_overlay.yaml"
    bad.write_text("actor_critic:\n  ros__parameters:\n    alpah: 0.25\n")
    bad = str(bad)
    with pytest.raises(ConfigError) as exc:
        config.load([os.path.join(CONFIG, "paper.yaml"), bad])
    assert bad in str(exc.value) and "alpah" in str(exc.value)


@pytest.mark.parametrize("case,args", [
    ("nan", []), ("unknown key", []), ("zero dt", []), (None, ["--grid", "0", "5"]),
])
def test_cli_refuses_before_writing(tmp_path, case, args):
    path = _write(tmp_path, BAD[case][0]) if case else os.path.join(CONFIG, "paper.yaml")
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "dual_learner.cli", "fig6", "--config", path, "--out", str(out)]
                       + args, capture_output=True, text=True, timeout=300)
    assert r.returncode != 0
    assert not out.exists()
    if case:
        assert BAD[case][1] in r.stderr and path in r.stderr
    else:
        assert "0" in r.stderr


def test_overlay_preset_resolves_to_its_base_plus_its_changes():
    """robot_eq5_draw holds only what it changes: by name, or by its file, it loads after
    robot.yaml and differs from it in exactly its three parameters."""
    from dual_learner.cli import preset_paths
    paths = preset_paths("robot_eq5_draw")
    assert [os.path.basename(p) for p in paths] == ["robot.yaml", "robot_eq5_draw.yaml"]
    by_file = preset_paths(os.path.join(CONFIG, "robot_eq5_draw.yaml"))
    assert len(by_file) == 2 and all(os.path.samefile(a, b) for a, b in zip(by_file, paths))
    base, over = config.load(preset_paths("robot")), config.load(paths)
    diff = {(sec, k) for sec in config.SECTIONS for k in base[sec] if base[sec][k] != over[sec][k]}
    assert diff == {("actor_critic", "eligibility_noise"), ("actor_critic", "td_terminal"), ("mixer", "zeta_alone")}
    assert over["actor_critic"]["eligibility_noise"] == "draw" and over["actor_critic"]["td_terminal"] == "none"
    # A preset that is no overlay is its one file.
    assert [os.path.basename(p) for p in preset_paths("paper")] == ["paper.yaml"]


def test_each_preset_resolves_to_its_recorded_values():
    """Every preset, its overlays applied, gives exactly the values recorded in
    test/data/presets_resolved.json (written when the presets became overlays; a change to a
    preset's values must change that file too). Each overlay file names only values that differ
    from its base's."""
    import json

    import yaml

    from dual_learner.cli import OVERLAYS, preset_paths
    with open(os.path.join(os.path.dirname(__file__), "data", "presets_resolved.json")) as f:
        recorded = json.load(f)
    names = {os.path.splitext(n)[0] for n in os.listdir(CONFIG) if n.endswith(".yaml")}
    assert names == set(recorded)
    for name, values in recorded.items():
        cfg = config.load(preset_paths(name))
        assert json.loads(json.dumps({s: dict(cfg[s]) for s in config.SECTIONS})) == values, name
    for name, base in OVERLAYS.items():
        base_cfg = config.load(preset_paths(base))
        with open(preset_paths(name)[-1]) as f:
            doc = yaml.safe_load(f)
        for section, body in doc.items():
            for key, value in body["ros__parameters"].items():
                assert base_cfg[section][key] != value, f"{name}: {section}.{key} is {base}'s value"


def test_the_committed_slot_constants_are_the_schema_s():
    # slots.py is generated (python -m dual_learner.tools.slots_gen): a schema slot added, removed or
    # moved without regenerating it fails here (and params refuses to import).
    from dual_learner import slots
    from dual_learner.tools import slots_gen
    with open(slots_gen.PATH) as f:
        assert f.read() == slots_gen.source()
    assert {"P": slots.P_SLOTS, "C": slots.C_SLOTS, "W": slots.W_SLOTS} == config.slot_names()
    for names in (slots.P_SLOTS, slots.C_SLOTS, slots.W_SLOTS):
        assert [getattr(slots, n) for n in names] == list(range(len(names)))


def test_packed_vectors_are_derived_from_the_schema():
    """Each schema parameter with a slot lands in it (choices as their index, degrees in radians,
    arrays slot by slot); the code tables the kernels use list the schema's choices in order."""
    import math

    import numpy as np

    from dual_learner import packing
    from dual_learner.core.td import TERMINAL_ABSORBING
    from dual_learner.tasks.cartpole.dynamics import SUCCESS_RULES, pack_plant
    assert len(set(packing.P_SLOTS)) == packing.NP and len(set(packing.W_SLOTS)) == packing.NW
    assert len(set(packing.C_SLOTS)) == packing.NC
    from dual_learner.core.actor import EXPLORATIONS
    from dual_learner.core.ico import REFLEX_TIMINGS, RULES
    from dual_learner.core.mixer import COMBINATIONS, SIGNALS
    from dual_learner.core.td import TERMINALS, TIMINGS
    from dual_learner.tasks.robot.world import CHECK_AFTER, REWARD_MODES, SUCCESS_TESTS
    code_tables = {("ico_learner", "rule"): RULES, ("ico_learner", "reflex_timing"): REFLEX_TIMINGS,
                   ("actor_critic", "exploration"): EXPLORATIONS, ("actor_critic", "td_terminal"): TERMINALS,
                   ("actor_critic", "td_timing"): TIMINGS, ("cartpole_sim", "success_rule"): SUCCESS_RULES,
                   ("robot_world", "check_after"): CHECK_AFTER, ("robot_world", "reward_mode"): REWARD_MODES,
                   ("robot_world", "success_test"): SUCCESS_TESTS, ("mixer", "adapt_signal"): SIGNALS,
                   ("mixer", "combination"): COMBINATIONS}
    for (sec, name), table in code_tables.items():
        assert table == {c: i for i, c in enumerate(config.params_of(sec)[name].choices)}, (sec, name)
    cfg = config.load(os.path.join(CONFIG, "paper.yaml")).with_overrides({
        "actor_critic.alpha": 0.25, "cartpole_sim.theta_limit_deg": 30.0, "cartpole_sim.friction": False,
        "actor_critic.td_terminal": "absorbing", "cartpole_sim.input_range": [1.0, 2.0, 3.0, 4.0],
        "actor_critic.tau": 0.5})
    P, C = packing.pack(cfg).P, pack_plant(cfg)
    assert P[packing.ALPHA] == 0.25 and C[packing.C_TH_LIM] == math.radians(30.0)
    assert C[packing.C_MU_C] == C[packing.C_MU_P] == 0.0 and P[packing.TD_TERM] == TERMINAL_ABSORBING
    assert list(C[packing.C_R_X:packing.C_R_THD + 1]) == [1.0, 2.0, 3.0, 4.0] and P[packing.GAMMA] == 1.0 - 0.01 / 0.5
    assert C[packing.C_DT] == P[packing.DT] == 0.01
    C = pack_plant(cfg, init=(1.5, -6.0))
    assert C[packing.C_INIT_X] == 1.5 and C[packing.C_INIT_TH] == math.radians(-6.0)
    # The learners' vector holds no plant's slot, and packing it reads no plant's section.
    assert not any(n.startswith(("C_", "W_")) for n in packing.P_SLOTS)
    robot = config.load(os.path.join(CONFIG, "robot.yaml"))
    assert np.array_equal(packing.pack(robot).P, packing.pack(robot.with_overrides({"cartpole_sim.gravity": 1.0})).P)
    W, _ = packing.pack_world(config.load(os.path.join(CONFIG, "robot.yaml")).with_overrides(
        {"robot_sim.goal": [-1.5, 1.25], "robot_sim.check_after": "never", "robot_sim.max_trial_time": 2.0}))
    assert (W[packing.W_GX], W[packing.W_GY]) == (-1.5, 1.25) and W[packing.W_CHECK_AFTER] == 2
    assert W[packing.W_MAX_STEPS] == 200


def _file(tmp_path, name, doc):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return str(p)


PAPER = os.path.join(CONFIG, "paper.yaml")


def _params(**kw):
    return {"ros__parameters": kw}


@pytest.mark.parametrize("key,reaches", [
    ("ico_learner", True), ("/cartpole/ico_learner", True), ("cartpole/ico_learner", True), ("/**", True),
    ("/**/ico_learner", True), ("/cartpole/*", True), ("/*/ico_learner", True), ("/cartpole/**", True),
    ("/robot/ico_learner", False), ("/ico_learner", False), ("/cartpole/*/ico_learner", False),
])
def test_node_names_of_parameter_files_match_as_rcl_matches_them(tmp_path, key, reaches):
    """The forms a ROS 2 parameter file may use, for the node ico_learner in /cartpole: a bare name
    reaches it in any namespace (the presets'); every other key is matched as rcl matches it."""
    over = _file(tmp_path, "over.yaml", {key: _params(mu=0.25)})
    cfg = config.load(over, namespace="/cartpole", node=("ico_learner", "ico_learner"))
    assert cfg["ico_learner"]["mu"] == (0.25 if reaches else 0.1)  # 0.1: the default


def test_nested_namespaces_and_the_order_of_keys(tmp_path):
    nested = _file(tmp_path, "nested.yaml", {"cartpole": {"ico_learner": _params(mu=0.3)}})
    assert config.load([PAPER, nested], "/cartpole")["ico_learner"]["mu"] == 0.3
    # rcl applies the keys in the order they first appear: a later /** wins over an earlier node key.
    later = _file(tmp_path, "later.yaml", {"/cartpole/ico_learner": _params(mu=0.3), "/**": _params(mu=0.2)})
    assert config.load(later, "/cartpole")["ico_learner"]["mu"] == 0.2
    earlier = _file(tmp_path, "earlier.yaml", {"/**": _params(mu=0.2), "/cartpole/ico_learner": _params(mu=0.3)})
    assert config.load(earlier, "/cartpole")["ico_learner"]["mu"] == 0.3
    # Across files too: a key keeps the place where it first appeared, so a /** in a later file
    # does not override an earlier file's node section (paper.yaml's ico_learner comes after its /**).
    wild = _file(tmp_path, "wild.yaml", {"/**": _params(mu=0.2)})
    assert config.load([PAPER, wild], "/cartpole")["ico_learner"]["mu"] == 0.1
    # The engine (no namespace) reads every namespace's key.
    assert config.load([PAPER, _file(tmp_path, "r.yaml", {"/robot/ico_learner": _params(mu=0.3)})]
                       )["ico_learner"]["mu"] == 0.3


def test_a_renamed_node_reads_its_own_name(tmp_path):
    f = _file(tmp_path, "renamed.yaml", {"/cartpole/learner_a": _params(mu=0.3), "ico_learner": _params(mu=0.4)})
    cfg = config.load([PAPER, f], "/cartpole", ("ico_learner", "learner_a"))
    assert cfg["ico_learner"]["mu"] == 0.3


def test_launch_ros_and_param_dump_files_are_read(tmp_path):
    # launch_ros writes a Node's dict parameters under the node's fully qualified name.
    launch = _file(tmp_path, "launch_params_x", {"/cartpole/mixer": _params(use_ico=True, use_rl=False)})
    cfg = config.load([PAPER, PAPER, launch], "/cartpole", ("mixer", "mixer"))
    assert all(cfg[s]["use_rl"] is False for s in config.SCHEMA)  # the graph-wide switch, for every node
    # What `ros2 param dump /cartpole/actor_critic` writes: every parameter of the node, the
    # graph-wide ones among them, under its fully qualified name; read alone it gives the same node.
    plain = config.load(PAPER, "/cartpole", ("actor_critic", "actor_critic"))
    dump = {p: plain["actor_critic"][p] for p in config.params_of("actor_critic")}
    dumped = _file(tmp_path, "dump.yaml", {"/cartpole/actor_critic": {"ros__parameters": dump}})
    again = config.load(dumped, "/cartpole", ("actor_critic", "actor_critic"))
    assert again["actor_critic"] == plain["actor_critic"]


@pytest.mark.parametrize("key", ["/cartpole/mixr", "controller_server", "/**/ico"])
def test_a_section_that_reaches_none_of_the_nodes_is_refused(tmp_path, key):
    f = _file(tmp_path, "bad.yaml", {key: _params(zeta=0.3)})
    with pytest.raises(ConfigError) as exc:
        config.load([PAPER, f], "/cartpole")
    assert key in str(exc.value) and f in str(exc.value) and "\n" not in str(exc.value)


def test_the_resolved_document_reads_back_to_the_same_config(paper_cfg, authors_cfg):
    for cfg in (paper_cfg, authors_cfg, config.load(os.path.join(CONFIG, "robot.yaml"))):
        assert config.from_dict(config.to_dict(cfg)).sections == cfg.sections
