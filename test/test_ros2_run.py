"""The `ros2 run` contract: a colcon build in a temporary workspace puts every executable under
lib/dual_learner/, ament_index finds the package, and an installed executable runs."""
import os
import shutil
import signal
import subprocess
import sys

import pytest

pytest.importorskip("rclpy")
from sensor_msgs.msg import JointState  # noqa: E402

from dual_learner.nodes import EXECUTABLES  # noqa: E402
from dual_learner.tools.harness import Graph  # noqa: E402

from .conftest import ROOT  # noqa: E402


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
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    prefix, share = r.stdout.split()
    assert os.path.samefile(prefix, install_prefix)
    assert os.path.exists(os.path.join(share, "package.xml"))
    assert os.path.exists(os.path.join(share, "config", "paper.yaml"))
    assert os.path.exists(os.path.join(share, "config", "robot.yaml"))
    assert os.path.exists(os.path.join(share, "config", "double_pole.yaml"))
    for launch_file in ("cartpole.launch.py", "robot.launch.py", "double_pole.launch.py"):  # where `ros2 launch` looks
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
        g.stand_in_for_learners()
        g.wait_for(lambda: len(obs) >= 1, 60, "an observation from the installed cartpole_sim")
        assert "x_1" in obs[0].name


def _launch_constants(path):
    import ast
    tree = ast.parse(open(path).read())
    return {t.id: ast.literal_eval(node.value) for node in tree.body if isinstance(node, ast.Assign)
            for t in node.targets if isinstance(t, ast.Name) and isinstance(node.value, (ast.Constant, ast.Tuple))}


def launch_ros_commands(prefix, launch_file, arguments, tmp):
    """The processes `ros2 launch dual_learner <launch_file> name:=value ...` starts, built as
    launch_ros's Node action builds them: the executable, then `--ros-args -r __node:=NAME -r
    __ns:=NS`, then each entry of `parameters` in order (a file as --params-file; a dict written to
    a temporary file under the node's fully qualified name, its values read as YAML, as
    evaluate_parameters reads substitutions)."""
    import yaml

    from dual_learner import launching
    c = _launch_constants(launch_file)
    share = os.path.join(prefix, "share", "dual_learner")
    own = {"params_file": os.path.join(share, "config", c["PARAMS"]), "namespace": c["NAMESPACE"]}
    if "OVERLAY" in c:
        own["overlay_file"] = os.path.join(share, "config", c["OVERLAY"])
    values = {}
    base = c.get("BASE", False)
    for name, default, _ in launching.arguments(base):
        values[name] = arguments.get(name, own[name] if name in own else values.get(default, default))
    commands = {}
    for exe, switch in launching.nodes(c["SIMULATOR"], c.get("EXTRA", ()), base):
        if switch and values[switch].lower() not in ("true", "1"):  # IfCondition
            continue
        ns = values["namespace"]
        cmd = [os.path.join(prefix, "lib", "dual_learner", exe), "--ros-args", "-r", f"__node:={exe}",
               "-r", f"__ns:={ns}"]
        for frm, to in launching.REMAPS.get(exe, ()) if base else ():
            cmd += ["-r", f"{frm}:={values[to]}"]
        for entry in launching.NODE_PARAMETERS:
            if entry == "params_file":
                for f in launching.files(values):
                    cmd += ["--params-file", f]
            elif isinstance(entry, str):
                continue  # the overlay: in files(), once
            else:
                path = tmp / f"launch_params_{exe}"
                fqn = ns.rstrip("/") + "/" + exe
                body = {k: yaml.safe_load(values[v]) for k, v in entry.items()}
                path.write_text(yaml.dump({fqn: {"ros__parameters": body}}, default_flow_style=False))
                cmd += ["--params-file", str(path)]
        commands[exe] = cmd
    return commands


@pytest.mark.parametrize("task,use_rl", [("cartpole", "true"), ("cartpole", "false"), ("double_pole", "true")])
def test_the_launch_files_command_lines_run_the_graph(install_prefix, tmp_path, task, use_rl):
    """What `ros2 launch dual_learner cartpole.launch.py overlay_file:=short.yaml use_rl:=...` runs
    (launch is not on the package index, so its command lines are built here as launch_ros builds
    them): every node starts, reads the temporary file launch_ros writes, runs the run to its end
    and leaves with status 0; with use_rl:=false no actor_critic runs and the others know it."""
    import yaml
    from std_msgs.msg import String
    short = tmp_path / "short.yaml"
    short.write_text(yaml.safe_dump({f"{task}_sim": {"ros__parameters": {"max_trials": 3, "max_trial_steps": 200}}}))
    launch_file = os.path.join(ROOT, "launch", f"{task}.launch.py")
    commands = launch_ros_commands(install_prefix, launch_file, {"overlay_file": str(short), "use_rl": use_rl},
                                   tmp_path)
    assert ("actor_critic" in commands) == (use_rl == "true")
    share = os.path.join(install_prefix, "share", "dual_learner", "config", {"cartpole": "paper.yaml"}.get(task, f"{task}.yaml"))
    g = Graph(share, nodes=[], installed_prefix=install_prefix)
    with g:
        runs = g.record("run_summary", String)
        procs = {exe: subprocess.Popen(cmd, env=g.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                       start_new_session=True) for exe, cmd in commands.items()}
        try:
            g.wait_for(lambda: runs or any(p.poll() is not None for p in procs.values()), 180, "the run's end")
            codes = {exe: p.wait(60) for exe, p in procs.items()}
        finally:
            for p in procs.values():
                if p.poll() is None:
                    p.kill()
        logs = {exe: p.stdout.read() for exe, p in procs.items()}
        assert all(c == 0 for c in codes.values()), (codes, logs)
        # The nodes may all be gone before the harness's own executor has handed over the summary.
        g.wait_for(lambda: runs, 30, "the run summary")
        summary = __import__("json").loads(runs[-1].data)
        assert summary["trials"] == 3 and summary["status"] == "trial_limit"


def test_the_base_launch_without_robot_sim_drives_a_base_on_remapped_topics(install_prefix, tmp_path):
    """`ros2 launch dual_learner robot_base.launch.py use_sim:=false odom_topic:=/odom
    cmd_vel_topic:=/cmd_vel scan_topic:=/scan overlay_file:=mine.yaml`: base_bridge and the learners
    only, on "your base" (here robot_sim's base face started on its own, at the root namespace, as
    a TurtleBot3's driver is), its reset service named in the overlay."""
    import yaml
    from std_msgs.msg import String
    share = os.path.join(install_prefix, "share", "dual_learner", "config")
    mine = tmp_path / "mine.yaml"
    mine.write_text(yaml.safe_dump({
        "robot_sim": {"ros__parameters": {"max_trials": 2, "real_time_factor": 4.0, "check_after": "never"}},
        "base_bridge": {"ros__parameters": {"reset_service": "/robot_sim/reset"}}}))
    commands = launch_ros_commands(install_prefix, os.path.join(ROOT, "launch", "robot_base.launch.py"),
                                   {"use_sim": "false", "odom_topic": "/odom", "cmd_vel_topic": "/cmd_vel",
                                    "scan_topic": "/scan", "overlay_file": str(mine)}, tmp_path)
    assert sorted(commands) == ["actor_critic", "base_bridge", "ico_learner", "mixer"]
    assert commands["base_bridge"][6:12] == ["-r", "odom:=/odom", "-r", "cmd_vel:=/cmd_vel", "-r", "scan:=/scan"]
    base = [os.path.join(install_prefix, "lib", "dual_learner", "robot_sim"), "--ros-args", "--params-file",
            os.path.join(share, "robot.yaml"), "--params-file", os.path.join(share, "robot_base.yaml"),
            "--params-file", str(mine), "-r", "__ns:=/"]
    g = Graph(os.path.join(share, "robot.yaml"), nodes=[], installed_prefix=install_prefix)
    with g:
        runs = g.record("run_summary", String)
        procs = {exe: subprocess.Popen(cmd, env=g.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                       start_new_session=True) for exe, cmd in [("base", base), *commands.items()]}
        try:
            g.wait_for(lambda: runs or any(p.poll() is not None for p in procs.values()), 300, "the run's end")
            codes = {exe: p.wait(60) for exe, p in procs.items() if exe != "base"}
        finally:
            for p in procs.values():
                if p.poll() is None:
                    p.send_signal(signal.SIGINT)
                    try:
                        p.wait(10)
                    except subprocess.TimeoutExpired:
                        p.kill()
        logs = {exe: p.stdout.read() for exe, p in procs.items()}
        assert all(c == 0 for c in codes.values()), (codes, logs)
        g.wait_for(lambda: runs, 30, "the run summary")
        summary = __import__("json").loads(runs[-1].data)
        assert summary["all_trials"] == 2, summary
        assert "reset: placed at" in logs["base"] and "subscriber takes geometry_msgs/msg/Twist" in logs["base_bridge"]


@pytest.mark.parametrize("delay", [0.4, 0.6, 0.8, 1.0, 1.3, 1.7, 2.2, 3.0])
def test_ctrl_c_in_an_installed_nodes_first_seconds_is_clean(install_prefix, delay):
    """`ros2 run`'s executable (lib/dual_learner/<name>, from bin/) imports the package's signal
    handlers before anything else: a Ctrl-C while it still imports numpy, rclpy and numba, or while
    its node starts, exits with status 0 and no traceback (the setuptools wrapper spent its first
    ~0.15 s in importlib.metadata, where it was a KeyboardInterrupt)."""
    import signal
    import time

    from dual_learner.tools.harness import held_domain
    exe = os.path.join(install_prefix, "lib", "dual_learner", "mixer")
    params = os.path.join(install_prefix, "share", "dual_learner", "config", "paper.yaml")
    site = os.path.join(install_prefix, "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}", "site-packages")
    with held_domain() as dom:
        env = dict(os.environ, ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                   PYTHONPATH=site, AMENT_PREFIX_PATH=install_prefix)
        p = subprocess.Popen([exe, "--ros-args", "--params-file", params], env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=300)
    assert p.returncode == 0 and "Traceback" not in err, (p.returncode, err[-2000:])
