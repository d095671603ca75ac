"""The `ros2 run` contract: a colcon build in a temporary workspace puts every executable under
lib/dual_learner/, ament_index finds the package, and an installed executable runs."""
import os
import shutil
import subprocess
import sys

import pytest

pytest.importorskip("rclpy")
from sensor_msgs.msg import JointState  # noqa: E402

from dual_learner.tools.harness import Graph  # noqa: E402

from .conftest import ROOT  # noqa: E402

EXECUTABLES = ("cartpole_sim", "robot_sim", "ico_learner", "actor_critic", "mixer", "recorder")


@pytest.fixture(scope="module")
def install_prefix(tmp_path_factory):
    colcon = shutil.which("colcon") or os.path.join(os.path.dirname(sys.executable), "colcon")
    if not os.path.exists(colcon):
        pytest.fail("colcon is not installed (it comes with the test extra)")
    ws = tmp_path_factory.mktemp("ws")
    os.makedirs(ws / "src")
    # A copy of the package (without its virtual environment or results) as the workspace's source.
    shutil.copytree(ROOT, ws / "src" / "dual_learner",
                    ignore=shutil.ignore_patterns(".venv", ".git", "results", ".numba_cache", "build", "install",
                                                  "log", "__pycache__", "*.egg-info"))
    r = subprocess.run([colcon, "build", "--base-paths", "src", "--packages-select", "dual_learner"],
                       cwd=ws, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    return str(ws / "install" / "dual_learner")


def test_ament_index_finds_package_and_executables(install_prefix):
    code = ("from ament_index_python.packages import get_package_prefix, get_package_share_directory;"
            "print(get_package_prefix('dual_learner')); print(get_package_share_directory('dual_learner'))")
    env = dict(os.environ, AMENT_PREFIX_PATH=install_prefix)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    prefix, share = r.stdout.split()
    assert os.path.samefile(prefix, install_prefix)
    assert os.path.exists(os.path.join(share, "package.xml"))
    assert os.path.exists(os.path.join(share, "config", "paper.yaml"))
    assert os.path.exists(os.path.join(share, "config", "robot.yaml"))
    for launch_file in ("cartpole.launch.py", "robot.launch.py"):  # where `ros2 launch` looks
        assert os.path.exists(os.path.join(share, "launch", launch_file)), launch_file
    for exe in EXECUTABLES:
        path = os.path.join(prefix, "lib", "dual_learner", exe)
        assert os.access(path, os.X_OK), path


def test_installed_executable_runs(install_prefix):
    share = os.path.join(install_prefix, "share", "dual_learner", "config", "paper.yaml")
    g = Graph(share, nodes=["cartpole_sim"], overrides={"/**.use_rl": False}, installed_prefix=install_prefix)
    with g:
        obs = g.record("observation", JointState)
        g.publisher("command", JointState)  # the simulator starts once a command publisher exists
        g.wait_for(lambda: len(obs) >= 1, 60, "an observation from the installed cartpole_sim")
        assert "x_1" in obs[0].name
