"""The PlotJuggler and Foxglove layouts in config/ name only what the graphs publish: every topic
in the graph's topic table (nodes/topics.py), every field path in that message type's fields, and
every joint of a JointState one its publisher names."""
import json
import os
import re
import xml.etree.ElementTree as ET

import pytest

from dual_learner.nodes import topics
from dual_learner.nodes.messages import COMMAND, output_names
from dual_learner.nodes.sim_node import TRIAL_STATS
from dual_learner.tasks.cartpole.node import JOINT_NAMES
from dual_learner.tasks.robot.node import SENSING_NAMES

from .conftest import CONFIG

GRAPHS = {"cartpole": ("/cartpole", 4), "robot": ("/robot", 2)}  # namespace, the learners' inputs


def joints(graph, name):
    """The joint names a JointState topic's publisher gives (the learners' as their nodes name them)."""
    n = GRAPHS[graph][1]
    return {"joint_states": JOINT_NAMES, "sensing": SENSING_NAMES, "command": COMMAND,
            "o_ico": output_names("o_ico", False), "o_rl": output_names("o_rl", False),
            "ico_weights": tuple(f"rho_{k + 1}" for k in range(n)), "rl_weights": tuple(f"w_{k + 1}" for k in range(n))}[name]


def topic_of(graph, path, sep):
    """(table row, the rest of the path) of a layout's path: the longest topic of the graph it begins with."""
    ns = GRAPHS[graph][0]
    best = None
    for t in topics.TOPICS:
        full = t.name if t.name.startswith("/") else f"{ns}/{t.name}"
        if t.graph == graph and path.startswith(full + sep) and (best is None or len(full) > len(best[1])):
            best = (t, full)
    assert best, f"{path}: no topic of the {graph} graph"
    return best[0], path[len(best[1]) + 1:]


def check_fields(row, parts):
    """The parts (field names, each with an optional [i]) walk the message type's fields."""
    cls = topics.msg_class(row.type)
    for k, part in enumerate(parts):
        m = re.fullmatch(r"(\w+)(?:\[(\d+)\])?", part)
        assert m, part
        fields = cls.get_fields_and_field_types()
        assert m[1] in fields, f"{row.name}: {cls.__name__} has no field {m[1]} (its fields: {', '.join(fields)})"
        ty = fields[m[1]]
        if m[2] is not None:
            assert ty.startswith("sequence<") or "[" in ty, f"{row.name}.{m[1]} is not an array"
            if row.name == "trial_stats":
                assert int(m[2]) < len(TRIAL_STATS)
            if row.type.endswith("JointState"):
                assert int(m[2]) < len(joints(row.graph, row.name)), f"{row.name}.{part}: beyond its joints"
            return
        if "/" in ty and k < len(parts) - 1:
            pkg, name = ty.split("/")
            cls = topics.msg_class(f"{pkg}/msg/{name}")


def plotjuggler_paths(path):
    root = ET.parse(path).getroot()
    for c in root.iter("curve"):
        for key in ("curve_x", "curve_y") if c.get("curve_x") else ("name",):
            yield c.get(key)


def foxglove_paths(path):
    doc = json.load(open(path))
    for panel in doc["configById"].values():
        for p in panel.get("paths", []):
            yield p["value"]
        if "xAxisPath" in panel:
            yield panel["xAxisPath"]["value"]


def check_plotjuggler(graph, p):
    row, rest = topic_of(graph, p, "/")
    parts = rest.split("/")
    if row.type.endswith("JointState"):  # PlotJuggler names a JointState's series by joint
        assert len(parts) == 2 and parts[1] in ("position", "velocity", "effort"), p
        assert parts[0] in joints(graph, row.name), f"{p}: {row.name} has no joint {parts[0]}"
    else:
        check_fields(row, parts)


def check_foxglove(graph, p):
    row, rest = topic_of(graph, p, ".")
    check_fields(row, rest.split("."))


TOOLS = {"plotjuggler": ("xml", plotjuggler_paths, check_plotjuggler), "foxglove": ("json", foxglove_paths, check_foxglove)}


@pytest.mark.parametrize("graph", list(GRAPHS))
@pytest.mark.parametrize("tool", list(TOOLS))
def test_a_layout_names_what_the_graph_publishes(tool, graph):
    ext, paths_of, check = TOOLS[tool]
    paths = list(paths_of(os.path.join(CONFIG, f"{tool}_{graph}.{ext}")))
    assert len(paths) >= 6
    for p in paths:
        check(graph, p)


def test_each_layout_shows_what_a_learning_run_needs():
    cart = set(plotjuggler_paths(os.path.join(CONFIG, "plotjuggler_cartpole.xml")))
    assert {"/cartpole/trial_stats/data[1]", "/cartpole/joint_states/pole/position", "/cartpole/command/o_com/position",
            "/cartpole/o_ico/o_ico/position", "/cartpole/o_rl/o_rl/position", "/cartpole/ico_weights/rho_4/position",
            "/cartpole/rl_weights/w_1/position"} <= cart
    robot = set(foxglove_paths(os.path.join(CONFIG, "foxglove_robot.json")))
    assert {"/robot/odom.pose.pose.position.x", "/robot/sensing.position[2]", "/robot/command.position[0]"} <= robot
    assert TRIAL_STATS[1] == "steps" and JOINT_NAMES[1] == "pole" and SENSING_NAMES[2] == "D_G"
