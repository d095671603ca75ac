"""package.xml installs through rosdep: every dependency key is one that ros/rosdistro resolves on
Ubuntu and Debian (a ROS package: released for Jazzy and Kilted), as recorded in
test/data/rosdep_keys.yaml by scripts/check_rosdep_keys.py; what has no key is a pip line in the
README."""
import ast
import os
import re
import xml.etree.ElementTree as ET

import yaml

from .conftest import ROOT

KINDS = ("depend", "build_depend", "exec_depend", "test_depend", "build_export_depend")
# setup.py's requirements and the keys that install them (none: pip, named in the README)
KEY_OF = {"numpy": "python3-numpy", "numba": "python3-numba", "pyyaml": "python3-yaml",
          "matplotlib": "python3-matplotlib", "setuptools": "python3-setuptools", "pymunk": None,
          "rosbags": "python3-rosbags-pip"}


def _keys():
    root = ET.parse(os.path.join(ROOT, "package.xml")).getroot()
    return [e.text.strip() for kind in KINDS for e in root.findall(kind)]


def test_every_key_of_package_xml_resolves_as_recorded():
    with open(os.path.join(ROOT, "test", "data", "rosdep_keys.yaml")) as f:
        rec = yaml.safe_load(f)
    assert re.fullmatch(r"[0-9a-f]{40}", rec["rosdistro_commit"]) and rec["distros"] == ["jazzy", "kilted"]
    keys = _keys()
    assert len(keys) == len(set(keys)) and set(keys) == set(rec["keys"]), set(keys) ^ set(rec["keys"])
    for key in keys:
        e = rec["keys"][key]
        if e["source"] == "distribution.yaml":
            assert e["jazzy"] and e["kilted"], key
        else:
            assert e["source"] in ("rosdep/base.yaml", "rosdep/python.yaml") and e["ubuntu"] and e["debian"], key


def test_every_runtime_requirement_has_its_key_or_a_pip_line_in_the_readme():
    tree = ast.parse(open(os.path.join(ROOT, "setup.py")).read())
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "setup")
    kw = {k.arg: ast.literal_eval(k.value) for k in call.keywords if k.arg in ("install_requires", "extras_require")}
    needed = list(kw["install_requires"]) + ["rosbags"]  # rosbags: the recorder node (the ros extra)
    keys = set(_keys())
    readme = open(os.path.join(ROOT, "README.md")).read()
    for req in needed:
        assert req in KEY_OF, f"{req}: add its rosdep key (or None for pip) to KEY_OF"
        key = KEY_OF[req]
        if key is None:
            assert re.search(rf"rosdep install .*pip install [\w ]*\b{req}\b", readme), req
        else:
            assert key in keys, f"{req}: package.xml lacks {key}"
