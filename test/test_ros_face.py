"""The graph as a ROS user meets it: parameters through the parameter services (live ones take
effect, read-only ones are refused, every one has a value), command-line overrides, a clean exit
on SIGINT at any moment, the services, foreign commands, and the run recorded as a rosbag2 bag."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
from rcl_interfaces.msg import ParameterType  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.parameter_client import AsyncParameterClient  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from dual_learner.tools.harness import held_domain, ros_graph  # noqa: E402,F401  (the fixture)

from .conftest import CONFIG, ROOT, stderr_lines  # noqa: E402

PAPER = os.path.join(CONFIG, "paper.yaml")
# ICO alone from (2.1 m, 11 deg) fails trial after trial with reflex onsets: rho grows every trial.
# Its trials shorten to 8 steps (5 ms each): 200 of them could end the run before the pause service
# was matched (a cold CI run), so the limit is far beyond what the pause needs.
ICO_RUN = {"/**.use_rl": False, "cartpole_sim.max_trials": 20000, "cartpole_sim.max_trial_steps": 400}


def _params(g, node):
    c = AsyncParameterClient(g.node, f"{g.namespace}/{node}")
    g.wait_for(lambda: c.services_are_ready(), 60, f"{node}'s parameter services")
    return c


def _call(g, srv_type, name, request, what, resend=True):
    cli = g.node.create_client(srv_type, f"{g.namespace}/{name}")
    g.wait_for(cli.service_is_ready, 60, f"service {name}")
    return g.answer(lambda: cli.call_async(request), what, resend=resend)


def test_live_parameter_takes_effect_and_read_only_is_refused(ros_graph):
    g = ros_graph(PAPER, overrides=ICO_RUN)
    rho = g.record("ico_weights", JointState)
    g.wait_for(lambda: len(rho) >= 3, 120, "three trials")
    assert rho[-1].position[0] > rho[-2].position[0] > 0.0  # learning
    # Pause (at trial T), set mu = 0 while nothing steps, resume: trial T's weights are final
    # from the pause on, so every trial from T on ends with the same rho.
    r = _call(g, SetBool, "cartpole_sim/pause", SetBool.Request(data=True), "pause")
    T = int(r.message.split("(trial ")[1].rstrip(")"))
    assert T + 4 <= ICO_RUN["cartpole_sim.max_trials"], f"the run ended before the pause: {r.message}"
    ico = _params(g, "ico_learner")
    res = g.answer(lambda: ico.set_parameters([Parameter("mu", value=0.0)]), "set mu").results[0]
    assert res.successful, res.reason
    assert _call(g, Trigger, "cartpole_sim/resume", Trigger.Request(), "resume").success
    g.wait_for(lambda: len(rho) >= T + 4, 120, "four more trials")
    after = {tuple(m.position) for m in rho[T:]}
    assert len(after) == 1, after
    assert rho[T - 1].position[0] > rho[T - 2].position[0]  # it was learning until then
    assert "set mu = 0.0" in g.log("ico_learner")
    got = g.answer(lambda: ico.get_parameters(["mu"]), "get mu").values[0]
    assert got.type == ParameterType.PARAMETER_DOUBLE and got.double_value == 0.0
    # An integer for a float is taken as the float; out of range and read-only are refused with a reason.
    res = g.answer(lambda: ico.set_parameters([Parameter("mu", value=0)]), "set mu 0").results[0]
    assert res.successful, res.reason
    res = g.answer(lambda: ico.set_parameters([Parameter("mu", value=-5)]), "set mu -5").results[0]
    assert not res.successful and "mu" in res.reason and "range" in res.reason
    res = g.answer(lambda: ico.set_parameters([Parameter("n_inputs", value=3)]), "set n_inputs").results[0]
    assert not res.successful and "read-only" in res.reason
    sim = _params(g, "cartpole_sim")
    res = g.answer(lambda: sim.set_parameters([Parameter("dt", value=0.02)]), "set dt").results[0]
    assert not res.successful and "read-only" in res.reason
    got = g.answer(lambda: sim.get_parameters(["dt"]), "get dt").values[0]
    assert got.double_value == 0.01


@pytest.mark.parametrize("node", ["ico_learner", "actor_critic", "cartpole_sim", "mixer"])
def test_every_parameter_has_a_value(ros_graph, node):
    """What `ros2 param dump` does: list, then get every name; empty lists included."""
    from dual_learner import config
    g = ros_graph(PAPER, overrides={"cartpole_sim.max_trials": 2, "cartpole_sim.max_trial_steps": 50,
                                    "cartpole_sim.shutdown_on_done": False})
    c = _params(g, node)
    names = g.answer(lambda: c.list_parameters([], 10), "list").result.names
    expected = set(config.params_of(node))
    assert expected <= set(names)
    values = g.answer(lambda: c.get_parameters(names), "get").values
    missing = [n for n, v in zip(names, values) if v.type == ParameterType.PARAMETER_NOT_SET]
    assert not missing
    if node == "ico_learner":
        mask = values[names.index("train_mask")]
        assert mask.type == ParameterType.PARAMETER_INTEGER_ARRAY and list(mask.integer_array_value) == []


def _node(name, *extra, env=None, params=(PAPER,)):
    files = [a for f in params for a in ("--params-file", f)]
    with held_domain() as dom:
        return subprocess.run([sys.executable, "-m", f"dual_learner.nodes.{name}", "--ros-args", *files, *extra],
                              capture_output=True, text=True, timeout=300, cwd=ROOT,
                              env=dict(os.environ, ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                                       **(env or {})))


@pytest.mark.parametrize("node,extra,words", [
    ("ico_learner", ["-p", "mu:=5.0"], ["command line -p mu:=5.0", "out of range"]),
    ("ico_learner", ["-p", "muu:=0.1"], ["command line -p muu:=0.1", "unknown parameter"]),
    ("ico_learner", ["-p", "rule:=7"], ["command line -p rule:=7", "expected a string"]),
    ("recorder", ["-p", "topics:=[bogus]", "-p", "output:=/nonexistent/bag"], ["topics", "not a topic of the graph"]),
    ("recorder", ["-p", "topics:=observation"], ["topics", "STRING_ARRAY"]),
    ("recorder", [], ["output", "folder is needed"]),
])
def test_command_line_override_errors_are_one_line(node, extra, words):
    r = _node(node, *extra)
    assert r.returncode == 2, r.stderr
    lines = stderr_lines(r.stderr)
    assert len(lines) == 1 and all(w in lines[0] for w in words), r.stderr


def test_the_middleware_s_own_log_line_is_not_counted_as_ours():
    fastdds = ("\x1b[37;1m2026-12-25 13:24:05.482 \x1b[31;1m[\x1b[37;1mRTPS_TRANSPORT_SHM\x1b[31;1m Error] \x1b[37mFailed "
               "init_port fastdds_port7013: open_and_lock_file failed\x1b[34;1m -> Function \x1b[36mopen_port_internal\x1b[m")
    ours = "recorder: error: recorder: topics: bogus is not a topic of the graph"
    assert stderr_lines(f"{fastdds}\n{ours}\n\n") == [ours]
    assert stderr_lines(f"{ours}\nTraceback (most recent call last):\n") == [ours, "Traceback (most recent call last):"]


def test_an_unknown_executor_is_one_line():
    r = _node("mixer", env={"DUAL_LEARNER_EXECUTOR": "multi"})
    assert r.returncode == 2, r.stderr
    lines = stderr_lines(r.stderr)
    assert len(lines) == 1 and "DUAL_LEARNER_EXECUTOR='multi'" in lines[0] and "events, single" in lines[0], r.stderr


def test_command_line_override_wins_over_the_file(ros_domain):
    from dual_learner.nodes.ico_learner import IcoNode
    args = ["ico_learner", "--ros-args", "--params-file", PAPER, "-p", "mu:=1", "-p", "other_node:threshold:=0.5"]
    ctx = rclpy.Context()
    rclpy.init(args=args, context=ctx, domain_id=ros_domain)
    try:
        node = IcoNode(args, context=ctx)
        assert node.get_parameter("mu").value == 1.0 and node.learner.mu == 1.0  # an integer taken as 1.0
        assert node.get_parameter("threshold").value == 0.0  # meant for another node
        node.destroy_node()
    finally:
        ctx.try_shutdown()


def test_sigint_while_importing_is_noted_and_the_node_leaves_cleanly(ros_domain):
    # The signal lands after the package's first import and before rclpy's and numpy's C
    # extensions load. An exception raised from the handler inside an extension's initialisation
    # becomes an ImportError (status 1), so the handler only notes it and the imports go on.
    code = ("import sys; sys.argv[0] = 'cartpole_sim'; import dual_learner.nodes, os, signal; "
            "os.kill(os.getpid(), signal.SIGINT); print('imports go on', flush=True); "
            "from dual_learner.nodes.cartpole_sim import main; sys.exit(main(['cartpole_sim']))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, ROS_DOMAIN_ID=str(ros_domain)))
    assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
    assert r.stdout.strip() == "imports go on"


def _moment_cases():
    cases = [("start", k) for k in (1, 2, 3)]                         # nodes up, graph not yet connected
    cases += [("steps", n) for n in (3, 20, 60, 150, 300, 600, 900)]  # mid-trial
    cases += [("trial_end", k) for k in (1, 2, 3, 4, 6)]              # just after a trial ended
    cases += [("resend", k) for k in (1, 1, 2, 2, 3)]                 # while the simulator re-sends
    return cases


@pytest.mark.parametrize("kind,at", _moment_cases())
def test_sigint_at_any_moment_exits_cleanly(ros_graph, tmp_path, kind, at):
    _sigint_at(ros_graph, tmp_path, kind, at)


@pytest.mark.parametrize("kind,at", [("start", 2), ("steps", 60), ("trial_end", 2), ("resend", 1)])
def test_sigint_on_the_single_threaded_executor(ros_graph, tmp_path, monkeypatch, kind, at):
    """Its wait has no timeout (runtime.run_node): the signal's watchdog thread wakes it."""
    monkeypatch.setenv("DUAL_LEARNER_EXECUTOR", "single")
    _sigint_at(ros_graph, tmp_path, kind, at)


@pytest.mark.parametrize("executor", ["events", "single"])
def test_sigint_of_an_idle_node_is_prompt(ros_graph, monkeypatch, executor):
    """A node that nothing wakes (no message, no timer) leaves at once, not at the watchdog's bound."""
    from dual_learner.nodes.runtime import LEAVE_BOUND_S
    monkeypatch.setenv("DUAL_LEARNER_EXECUTOR", executor)
    g = ros_graph(PAPER, nodes=["ico_learner"])
    g.wait_for(lambda: g.count_subscribers("observation") >= 1, 60, "ico subscribed")
    p = g.procs["ico_learner"]
    t0 = time.monotonic()
    os.killpg(p.pid, signal.SIGINT)
    p.wait(30)
    assert p.returncode == 0 and time.monotonic() - t0 < LEAVE_BOUND_S / 2, g.log("ico_learner")[-2000:]
    assert "did not leave within" not in g.log("ico_learner")


def _sigint_at(ros_graph, tmp_path, kind, at):
    wi, wa = str(tmp_path / "ico.npz"), str(tmp_path / "ac.npz")
    g = ros_graph(PAPER, overrides={"cartpole_sim.max_trials": 40, "cartpole_sim.max_trial_steps": 400,
                                    "ico_learner.weights_file": wi,
                                    "actor_critic.weights_file": wa})
    obs = g.record("observation", JointState)
    if kind == "start":
        # A process interrupted while its interpreter starts cannot exit cleanly (Python's own
        # start-up): the moment is once `at` of the nodes are seen, before the run has started.
        g.wait_for(lambda: len([n for n in g.node.get_node_names_and_namespaces() if n[1] == g.namespace
                                and n[0] != "harness"]) >= at, 60, f"{at} nodes")
    elif kind == "steps":
        g.wait_for(lambda: len(obs) >= at, 120, f"{at} observations")
    elif kind == "trial_end":
        g.wait_for(lambda: len(g.trials) >= at, 120, f"{at} trials")
    else:
        g.wait_for(lambda: len(g.trials) >= at, 120, f"{at} trials")
        os.kill(g.procs["mixer"].pid, signal.SIGSTOP)
        g.wait_for(lambda: "re-sending" in g.log("cartpole_sim"), 120, "a re-send")
    for name, p in g.procs.items():
        os.killpg(p.pid, signal.SIGINT)
        if kind == "resend":
            os.kill(p.pid, signal.SIGCONT)
    for name, p in g.procs.items():
        p.wait(30)
    # The spin loop itself left, not the watchdog at its bound (runtime._arm_watchdog).
    assert not [n for n in g.procs if "did not leave within" in g.log(n)], {n: g.log(n)[-2000:] for n in g.procs}
    codes = {n: p.returncode for n, p in g.procs.items()}
    assert all(c == 0 for c in codes.values()), (codes, {n: g.log(n)[-2000:] for n in codes if codes[n]})
    for path, keys in ((wi, {"rho"}), (wa, {"w", "v", "s", "arrivals"})):
        if kind != "start" or os.path.exists(path):
            with np.load(path) as z:  # written on shutdown at the latest; never half-written
                assert keys <= set(z.files)


def test_services_pause_resume_reset_and_save(ros_graph, tmp_path):
    wf = str(tmp_path / "ac.npz")
    g = ros_graph(PAPER, overrides={"cartpole_sim.max_trials": 200, "cartpole_sim.max_trial_steps": 400,
                                    "actor_critic.weights_file": wf})
    obs = g.record("observation", JointState)
    g.wait_for(lambda: len(g.trials) >= 2, 120, "two trials")
    r = _call(g, SetBool, "cartpole_sim/pause", SetBool.Request(data=True), "pause")
    assert r.success and "paused" in r.message
    # Paused at step S: the simulator has published observation S; once the mixer's command for
    # it has come, the simulator holds it (a pause request again says so) and steps no further.
    paused_at = int(r.message.split("step ")[1].split()[0])

    def step_of(m):
        return int(m.position[list(m.name).index("step")])
    g.wait_for(lambda: "holding its command" in _call(g, SetBool, "cartpole_sim/pause", SetBool.Request(data=True),
                                                      "pause").message, 60, "the command held")
    g.wait_for(lambda: any(step_of(m) == paused_at for m in obs), 60, f"observation {paused_at}")
    assert max(step_of(m) for m in obs) == paused_at
    assert f"paused at step {paused_at} " in _call(g, SetBool, "cartpole_sim/pause", SetBool.Request(data=True),
                                                   "pause").message
    r = _call(g, Trigger, "cartpole_sim/resume", Trigger.Request(), "resume")
    assert r.success
    g.wait_for(lambda: max(step_of(m) for m in obs) > paused_at + 20, 60, "steps after resume")
    k = len(g.trials)
    r = _call(g, Trigger, "cartpole_sim/reset_run", Trigger.Request(), "reset_run", resend=False)  # not idempotent
    assert r.success
    # The run starts again at trial 0 (the old run was past trial 1).
    g.wait_for(lambda: any(json.loads(m.data)["trial"] == 0 for m in g.trials[k:]), 120, "trial 0 again")
    r = _call(g, Trigger, "actor_critic/save_weights", Trigger.Request(), "save_weights")
    assert r.success and wf in r.message and os.path.exists(wf)
    r = _call(g, Trigger, "ico_learner/save_weights", Trigger.Request(), "save_weights")
    assert not r.success and "weights_file" in r.message
    assert "trial 0:" in g.log("cartpole_sim") and " steps, failure" in g.log("cartpole_sim")


def test_foreign_commands_are_logged(ros_graph):
    g = ros_graph(PAPER, overrides={"/**.use_rl": False},
                  nodes=["cartpole_sim"])
    g.stand_in_for_learners()
    obs = g.record("observation", JointState)  # stands in for the one learner
    pubs = [g.publisher("command", JointState), g.publisher("command", JointState)]
    g.wait_for(lambda: len(obs) >= 1, 60, "the first observation")
    first = obs[0]
    future = JointState(name=["o_com"], position=[0.0])
    future.header.stamp.sec = first.header.stamp.sec + 100
    g.wait_for(lambda: (pubs[0].publish(future), "does not match" in g.log("cartpole_sim"))[1], 120, "the warning")
    g.wait_for(lambda: "more than one publisher" in g.log("cartpole_sim"), 120, "the publisher warning")
    assert len(g.trials) == 0  # the foreign command did not step the plant


def test_run_recorded_as_rosbag2(ros_graph, tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    bag = tmp_path / "bag"
    g = ros_graph(PAPER, overrides={"cartpole_sim.max_trials": 5, "cartpole_sim.max_trial_steps": 300}, record=str(bag))
    stats = g.record("trial_stats", Float64MultiArray)
    g.wait_for(lambda: g.run_summary() is not None, 120, "run end")
    g.wait_for(lambda: all(p.poll() is not None for p in g.procs.values()), 60, "the graph shut down")
    assert all(p.returncode == 0 for p in g.procs.values())
    assert (bag / "metadata.yaml").exists() and list(bag.glob("*.mcap"))
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        assert topics["/cartpole/command"] == "sensor_msgs/msg/JointState"
        # The task's own topics only, each with the profile its publisher offers, for `ros2 bag play`.
        assert "/cartpole/odom" not in topics and "/cartpole/joint_states" in topics
        qos = {c.topic: c.ext.offered_qos_profiles[0] for c in reader.connections}
        assert qos["/cartpole/run_summary"].durability.name == "TRANSIENT_LOCAL" and qos["/cartpole/run_summary"].depth == 1
        assert qos["/cartpole/trial_summary"].durability.name == "TRANSIENT_LOCAL"
        assert qos["/cartpole/trial_summary"].depth == 1000
        assert qos["/cartpole/observation"].durability.name == "VOLATILE"
        assert all(q.reliability.name == "RELIABLE" for q in qos.values())
    assert "ros_distro: kilted" in (bag / "metadata.yaml").read_text()
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        got = {}
        for conn, _t, raw in reader.messages():
            got.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    assert [m.data for m in got["/cartpole/trial_summary"]] == [m.data for m in g.trials]
    assert [list(m.data) for m in got["/cartpole/trial_stats"]] == [list(m.data) for m in stats]
    # Every recorded command is the run's command of that step: the graph's roles stepped in this
    # process give them all, stamped as the simulator stamps its steps (one dt per observation).
    from dual_learner.roles import ActorCritic, IcoLearner, Mixer, make_sim
    c = g.cfg
    sim, ico, ac, mx = make_sim(c), IcoLearner(c), ActorCritic(c), Mixer(c)
    expected, tick, dt_ns = {}, 0, int(round(c["cartpole_sim"]["dt"] * 1e9))
    while True:
        obs = sim.observation()
        o_i, o_r = ico.on_observation(obs), ac.on_observation(obs)
        if obs.last:
            if sim.done:
                break
            sim.next_trial()
        else:
            u = mx.combine(o_i, o_r, True, True)
            expected[divmod(tick * dt_ns, 1_000_000_000)] = u
            sim.step(u)
        tick += 1
    bag_cmd = {(m.header.stamp.sec, m.header.stamp.nanosec): m.position[0] for m in got["/cartpole/command"]}
    assert len(expected) == g.run_summary()["total_steps"]
    assert all(expected[k] == v for k, v in bag_cmd.items())
    # A subscriber matched late could miss the first steps (volatile QoS); here none was missed.
    assert max(bag_cmd) == max(expected) and len(bag_cmd) > 0.5 * len(expected)
    assert json.loads(got["/cartpole/run_summary"][-1].data) == g.run_summary()


def test_a_node_stuck_after_sigint_still_saves_and_leaves():
    # The main thread blocked where no Python signal handler can run (a lock's wait stands in for a
    # hung middleware call): the watchdog saves, says where the main thread was, and exits 0.
    code = ("import signal, threading\n"
            "from dual_learner.nodes import runtime as common\n"
            "common.LEAVE_BOUND_S = 0.5\n"
            "signal.signal(signal.SIGINT, lambda *a: None)\n"
            "common._arm_watchdog(common._once(lambda: print('saved', flush=True)))\n"
            "print('ready', flush=True)\n"
            "threading.Lock().acquire(); threading.Lock().acquire()\n"
            "lk = threading.Lock(); lk.acquire(); lk.acquire()\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         cwd=ROOT)
    assert p.stdout.readline().strip() == "ready"
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    assert p.returncode == 0 and out.strip() == "saved", (out, err)
    assert "did not leave within" in err and 'File "<string>", line 8' in err, err  # where it was stuck


def _node_parameters(cls, files, ros_domain, extra=()):
    args = [cls.section, "--ros-args", *[a for f in files for a in ("--params-file", str(f))], "-r",
            "__ns:=/cartpole", *extra]
    ctx = rclpy.Context()
    rclpy.init(args=args, context=ctx, domain_id=ros_domain)
    try:
        node = cls(args, context=ctx)
        values = {n: node.get_parameter(n).value for n in node._parameters}
        node.destroy_node()
        return {n: list(v) if isinstance(v, (list, tuple)) or hasattr(v, "tolist") else v for n, v in values.items()}
    finally:
        ctx.try_shutdown()


@pytest.mark.parametrize("cls_path", ["ico_learner:IcoNode", "actor_critic:ActorCriticNode"])
def test_launch_ros_and_param_dump_files_give_the_plain_files_parameters(tmp_path, ros_domain, cls_path):
    import importlib

    import yaml
    mod, name = cls_path.split(":")
    cls = getattr(importlib.import_module(f"dual_learner.nodes.{mod}"), name)
    plain = _node_parameters(cls, [PAPER], ros_domain)
    # launch_ros: the files, then its temporary file of the Node's dict under the fully qualified name.
    launch = tmp_path / "launch_params_abc"
    launch.write_text(yaml.dump({f"/cartpole/{cls.section}": {"ros__parameters": {"use_ico": True, "use_rl": True}}},
                                default_flow_style=False))
    assert _node_parameters(cls, [PAPER, PAPER, launch], ros_domain) == plain
    # `ros2 param dump /cartpole/<node>`: every parameter under the fully qualified name.
    dump = tmp_path / "dump.yaml"
    dump.write_text(yaml.dump({f"/cartpole/{cls.section}": {"ros__parameters": plain}}, default_flow_style=False))
    assert _node_parameters(cls, [dump], ros_domain) == plain
    # A graph-wide switch with -p applies to the node's whole view of the graph.
    off = _node_parameters(cls, [PAPER], ros_domain, ["-p", "use_rl:=false"])
    assert off["use_rl"] is False and {k: v for k, v in off.items() if k != "use_rl"} == {
        k: v for k, v in plain.items() if k != "use_rl"}


def test_a_broken_or_missing_params_file_is_one_line(tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("actor_critic:\n  ros__parameters:\n    alpha: [0.5\n")
    for path in (broken, tmp_path / "missing.yaml"):
        r = _node("actor_critic", params=(str(path),))
        lines = stderr_lines(r.stderr)
        assert r.returncode == 2 and len(lines) == 1 and str(path) in lines[0], r.stderr
        assert "Traceback" not in r.stderr


ACK_PROBE = """
import json, os, signal, subprocess, sys, threading, time
import rclpy
from std_msgs.msg import String
from dual_learner.nodes.runtime import wait_acked
sub = subprocess.Popen([sys.executable, "-c", "import rclpy; from std_msgs.msg import String; rclpy.init(); "
                        "n = rclpy.create_node('acker'); n.create_subscription(String, 't', lambda m: None, 10); "
                        "print('ready', flush=True); rclpy.spin(n)"], stdout=subprocess.PIPE, text=True)
rclpy.init()
node = rclpy.create_node("prober")
pub = node.create_publisher(String, "t", 10)
assert sub.stdout.readline().strip() == "ready"
while pub.get_subscription_count() == 0:
    time.sleep(0.02)
pub.publish(String(data="first"))
acked = wait_acked([pub], 30.0)  # a live subscriber acknowledges
os.kill(sub.pid, signal.SIGSTOP)  # now it cannot
for _ in range(50):
    pub.publish(String(data="x" * 10000))
ticks = []
threading.Thread(target=lambda: [ticks.append(time.sleep(0.01)) for _ in iter(int, 1)], daemon=True).start()
time.sleep(0.1)
n0, t0 = len(ticks), time.monotonic()
stopped = wait_acked([pub], 1.0)
print(json.dumps({"acked": acked, "stopped": stopped, "waited": time.monotonic() - t0, "ticks": len(ticks) - n0}))
os.kill(sub.pid, signal.SIGKILL)
os._exit(0)
"""


def test_waiting_for_acknowledgements_is_bounded_and_lets_watchdogs_run(ros_domain):
    # rclpy's wait_for_all_acked holds the GIL while it waits; wait_acked waits in slices, so a
    # watchdog thread still runs while a subscriber never acknowledges.
    r = subprocess.run([sys.executable, "-c", ACK_PROBE], capture_output=True, text=True, timeout=120, cwd=ROOT,
                       env=dict(os.environ, ROS_DOMAIN_ID=str(ros_domain)))
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert got["acked"] is True and got["stopped"] is False
    assert 1.0 <= got["waited"] < 5.0, got
    assert got["ticks"] >= 10, got  # a 10-ms ticker thread ran through the wait (unsliced: about 1 tick)


@pytest.mark.parametrize("executor", ["events", "single"])
def test_the_simulators_timers_run_on_either_executor(ros_graph, monkeypatch, executor):
    """The SingleThreadedExecutor's wait has no timeout (runtime.run_node): it must still wake
    for timers. With no command coming, only the simulator's timer re-sends the observation."""
    monkeypatch.setenv("DUAL_LEARNER_EXECUTOR", executor)
    g = ros_graph(PAPER, overrides={"cartpole_sim.command_timeout": 0.2, "/**.use_rl": False}, nodes=["cartpole_sim"])
    g.stand_in_for_learners()
    obs = g.record("observation", JointState)  # stands in for the one learner
    g.publisher("command", JointState)  # the simulator starts once a command publisher exists; none is sent
    g.wait_for(lambda: len(obs) >= 1, 120, "the first observation")
    t0 = time.monotonic()
    g.wait_for(lambda: len(obs) >= 6, 30, "five re-sent observations")
    assert time.monotonic() - t0 < 20  # at about 0.2 s each
    assert len({m.header.stamp.nanosec + 10**9 * m.header.stamp.sec for m in obs}) == 1  # the same step each time
    assert "re-sending" in g.log("cartpole_sim")


def test_ctrl_c_of_the_graph_demo_is_one_line_and_keeps_the_finished_trials(tmp_path):
    """Ctrl-C (SIGINT to the demo's process group, as a terminal sends it) mid-run: one line on
    stderr, exit 130, and summary.json with every finished trial and the weights after it."""
    out = tmp_path / "demo"
    exe = os.path.join(os.path.dirname(sys.executable), "dual-learner-graph-demo")
    env = {k: v for k, v in os.environ.items() if k != "PYTEST_CURRENT_TEST"}  # as from a shell
    p = subprocess.Popen([exe, "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True, env=env)
    lines = []
    try:
        for line in p.stdout:
            lines.append(line)
            if sum(x.startswith("trial ") for x in lines) >= 3:
                break
        assert sum(x.startswith("trial ") for x in lines) >= 3, "".join(lines) + p.stderr.read()
        os.killpg(p.pid, signal.SIGINT)
        rest, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    assert p.returncode == 130, err
    err_lines = stderr_lines(err)
    assert len(err_lines) == 1 and "interrupted after" in err_lines[0], err
    assert "Traceback" not in err + rest
    s = json.loads((out / "summary.json").read_text())
    assert s["interrupted"] is True and s["run"] is None
    printed = sum(x.startswith("trial ") for x in lines + rest.splitlines())
    assert len(s["trials"]) >= 3 and len(s["trials"]) >= printed - 1
    assert len(s["weights_after_each_trial"]["rho"]) == len(s["weights_after_each_trial"]["w"]) == len(s["trials"])
