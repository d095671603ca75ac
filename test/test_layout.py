"""The layout the design promises (docs/DESIGN.md): core/ holds the paper's equations and imports
no task, engine, node or ROS module; the nodes import nothing from the engine."""
import ast
import os
import subprocess
import sys

from .conftest import ROOT

PKG = os.path.join(ROOT, "dual_learner")


def _imports(path):
    tree = ast.parse(open(path).read())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            yield node.level, node.module or ""
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield 0, a.name


def test_core_imports_only_the_core_and_simd():
    for name in sorted(os.listdir(os.path.join(PKG, "core"))):
        if not name.endswith(".py"):
            continue
        for level, mod in _imports(os.path.join(PKG, "core", name)):
            if level == 1:
                assert "." not in mod or mod.split(".")[0] in {"actor", "critic", "ico", "learners", "mixer",
                                                               "noise", "td"}, (name, mod)
            elif level >= 2:
                assert mod.split(".")[0] == "simd", (name, mod)
            else:
                assert not mod.startswith(("dual_learner", "rclpy", "pymunk")), (name, mod)


def test_nodes_import_nothing_from_the_engine():
    code = ("import sys\n"
            "import dual_learner.nodes.cartpole_sim, dual_learner.nodes.robot_sim, dual_learner.nodes.ico_learner\n"
            "import dual_learner.nodes.actor_critic, dual_learner.nodes.mixer, dual_learner.nodes.recorder\n"
            "print(sorted(m for m in sys.modules if m.startswith('dual_learner.engine')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "[]"


def test_each_task_folder_provides_what_design_lists():
    for task in ("cartpole", "robot"):
        files = set(os.listdir(os.path.join(PKG, "tasks", task)))
        assert {"kernel.py", "sim.py", "experiments.py", "plots.py"} <= files, task
        assert files & {"dynamics.py", "world.py"}, task
