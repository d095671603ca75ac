"""The launch files: without `launch`/`launch_ros` (not on the Python package index), check that
each names only executables the package installs and an installed experiment file; with them,
build each launch description."""
import ast
import glob
import importlib.util
import os
import re

import pytest

from dual_learner import launching

from .conftest import CONFIG, ROOT

LAUNCH_FILES = sorted(glob.glob(os.path.join(ROOT, "launch", "*.launch.py")))


def _constants(path):
    tree = ast.parse(open(path).read())
    return {t.id: ast.literal_eval(node.value) for node in tree.body if isinstance(node, ast.Assign)
            for t in node.targets if isinstance(t, ast.Name) and isinstance(node.value, (ast.Constant, ast.Tuple))}


def _console_scripts():
    """The executables setup.py installs: its console_scripts and the nodes' scripts in bin/."""
    text = open(os.path.join(ROOT, "setup.py")).read()
    assert 'scripts=sorted(glob("bin/*"))' in text
    return set(re.findall(r'"([a-z_-]+) = dual_learner\.', text)) | {
        os.path.basename(p) for p in glob.glob(os.path.join(ROOT, "bin", "*"))}


def test_each_node_script_installs_the_signal_handlers_before_anything_else():
    from dual_learner.nodes import EXECUTABLES
    for name in EXECUTABLES:
        lines = [ln for ln in open(os.path.join(ROOT, "bin", name)) if ln.strip() and not ln.startswith(("#", '"'))]
        assert lines[0].startswith("import dual_learner.nodes  "), name
        assert lines[1] == f"from dual_learner.nodes.{name} import main\n", name


def test_launch_files_name_installed_executables_and_configs():
    assert {os.path.basename(p) for p in LAUNCH_FILES} == {"cartpole.launch.py", "robot.launch.py",
                                                          "robot_base.launch.py", "double_pole.launch.py"}
    scripts = _console_scripts()
    assert set(launching.LEARNERS) <= scripts
    assert set(launching.SWITCHES) <= set(launching.LEARNERS)
    sims = set()
    for path in LAUNCH_FILES:
        c = _constants(path)
        assert c["SIMULATOR"] in scripts, path
        assert os.path.exists(os.path.join(CONFIG, c["PARAMS"])), path
        assert "OVERLAY" not in c or os.path.exists(os.path.join(CONFIG, c["OVERLAY"])), path
        sims.add(c["SIMULATOR"])
    assert sims == {"cartpole_sim", "robot_sim", "double_pole_sim"}
    # setup.py installs them where `ros2 launch dual_learner <file>` looks.
    assert '"/launch", glob("launch/*.launch.py")' in open(os.path.join(ROOT, "setup.py")).read()


@pytest.mark.skipif(importlib.util.find_spec("launch") is None or importlib.util.find_spec("launch_ros") is None,
                    reason="launch and launch_ros are not installed (they are not on the Python package index)")
def test_launch_descriptions_build(monkeypatch):
    monkeypatch.setenv("AMENT_PREFIX_PATH", os.environ.get("AMENT_PREFIX_PATH", ROOT))
    for path in LAUNCH_FILES:
        spec = importlib.util.spec_from_file_location("launch_file", path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        ld = mod.generate_launch_description()
        base = "robot_base" in path
        assert len(ld.entities) == len(launching.arguments(base)) + 1  # the arguments, the nodes' OpaqueFunction
