"""The node graph as separate processes, through the launch-free harness."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from dual_learner.cli import preset_paths  # noqa: E402
from dual_learner.nodes.topics import STEP_QOS  # noqa: E402
from dual_learner.tasks.cartpole.batch import run_batch  # noqa: E402
from dual_learner.tools.harness import Graph, ros_graph  # noqa: E402,F401  (the fixture)

from .conftest import CONFIG, ROOT, stderr_lines  # noqa: E402

PAPER = os.path.join(CONFIG, "paper.yaml")
SHORT = {"cartpole_sim.max_trials": 8, "cartpole_sim.max_trial_steps": 400}


def _send_until(g, publish, done, timeout=60.0, what="an answer"):
    """Publish, and again every half second, until done(): a message sent right after discovery can
    reach a reader that has not matched the writer yet (volatile QoS), as the simulator's re-send
    also handles; the nodes answer a repeated stamp idempotently."""
    import time
    deadline = time.monotonic() + timeout
    while True:
        publish()
        try:
            return g.wait_for(done, 0.5, what)
        except TimeoutError:
            if time.monotonic() > deadline:
                raise


def _by_stamp(msgs):
    return sorted(msgs, key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec))


@pytest.mark.parametrize("preset,executor,combination", [
    ("paper", "events", {}), ("paper_range15", "events", {}), ("authors_code", "events", {}),
    ("paper", "single", {}),
    # The other two combinations: the actor waits for ICO's weights at the switch; the mixer
    # learns its output weights from the observations and the TD errors.
    ("paper", "events", {"/**.combination": "sequential", "/**.switch_trial": 4}),
    ("paper", "events", {"/**.combination": "adaptive", "mixer.adapt_rate": 0.5, "mixer.adapt_signal": "td"}),
])
def test_lockstep_graph_equals_engine(ros_graph, monkeypatch, preset, executor, combination):
    # The nodes spin rclpy's EventsExecutor by default; the SingleThreadedExecutor gives the same run.
    monkeypatch.setenv("DUAL_LEARNER_EXECUTOR", executor)
    g = ros_graph(preset_paths(preset), overrides={**SHORT, **combination})
    trials = g.record("trial_summary", String)
    rho = g.record("ico_weights", JointState)
    w = g.record("rl_weights", JointState)
    zeta = g.record("mixer_weights", JointState)
    g.wait_for(lambda: g.run_summary() is not None, 180, "run end")
    # Every trial's summary too: a run of 0.2 s can end before the harness has matched the
    # simulator's writer, and its kept summaries then come with the writer's next heartbeat.
    g.wait_for(lambda: len(rho) == len(w) == len(trials) == g.run_summary()["trials"], 120, "all weights and trials")
    cfg = g.cfg
    r = run_batch(cfg, [(2.1, 11.0)], [0], record_trials=True, progress=False)
    n = int(r["trials"][0])
    steps = [json.loads(m.data)["steps"] for m in trials]
    assert steps == r["recs"][0, :n, 0].astype(int).tolist()
    graph_w = np.array([list(a.position) + list(b.position) for a, b in zip(_by_stamp(rho), _by_stamp(w))])
    # Bitwise: the nodes call the engine's own compiled step functions in the same order.
    assert np.array_equal(graph_w, r["recs"][0, :n, 1:9])
    if combination.get("/**.combination") == "sequential":
        assert n > 4 and (graph_w[:4, 4:] == 0).all() and (graph_w[4:, 4:] != 0).all()  # the actor took over
    if combination.get("/**.combination") == "adaptive":
        g.wait_for(lambda: len(zeta) == n, 120, "the mixer's weights of every trial")
        z = np.array([list(m.position) for m in _by_stamp(zeta)])
        assert np.array_equal(z, r["recs"][0, :n, 9:11]) and not np.allclose(z, 0.5)
    assert any(not json.loads(m.data)["success"] for m in trials)
    # shutdown_on_done: the whole graph leaves with its run.
    g.wait_for(lambda: all(p.poll() is not None for p in g.procs.values()), 120, "the graph shut down")
    assert all(p.returncode == 0 for p in g.procs.values())


def readme_topics(namespace):
    """The topics table of docs/INTERFACE.md: the rows of one task's namespace, and /clock."""
    text = open(os.path.join(ROOT, "docs", "INTERFACE.md")).read()
    block = text.split("## Topics", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in block.splitlines():
        m = re.match(r"\|\s*`([^`]+)`\s*\|\s*`([^`]+)`\s*\|", line)
        if m and (m.group(1).startswith(namespace + "/") or m.group(1) == "/clock"):
            rows[m.group(1)] = m.group(2)
    return rows


def test_running_graph_topics_match_the_table(ros_graph):
    g = ros_graph(PAPER, overrides=SHORT)
    table = readme_topics("/cartpole")
    assert len(table) >= 10
    g.wait_connected(180)
    g.wait_for(lambda: all(t in g.topics() for t in table), 120, "every documented topic")
    seen = g.topics()
    for topic, typ in table.items():
        assert seen[topic] == [typ], topic
    ours = {t for t in seen if t.startswith("/cartpole/") or t == "/clock"}
    assert ours == set(table)


def test_ico_killed_and_restarted_from_its_weights(ros_graph, tmp_path):
    wf = str(tmp_path / "ico.npz")
    g = ros_graph(PAPER, overrides={"cartpole_sim.max_trials": 40, "cartpole_sim.max_trial_steps": 400,
                                    "ico_learner.weights_file": wf})
    trials = g.record("trial_summary", String)
    g.wait_for(lambda: len(trials) >= 3, 120, "three trials")
    g.kill("ico_learner", signal.SIGKILL)
    assert os.path.exists(wf)  # written at every trial end
    g.start_node("ico_learner")
    g.wait_for(lambda: g.run_summary() is not None, 240, "run end")
    g.wait_for(lambda: len(trials) == g.run_summary()["trials"], 120, "all trial summaries")
    idx = [json.loads(m.data)["trial"] for m in trials]
    assert idx == list(range(g.run_summary()["trials"]))  # none lost, none twice
    assert "re-sending" in g.log("cartpole_sim")
    assert "weights loaded" in g.log("ico_learner")


def test_invalid_command_refused(ros_graph):
    g = ros_graph(PAPER, overrides={"/**.use_rl": False, **SHORT}, nodes=["cartpole_sim"])
    g.stand_in_for_learners()
    obs = g.record("observation", JointState, STEP_QOS)
    trials = g.record("trial_summary", String)
    pub = g.publisher("command", JointState)
    g.wait_for(lambda: len(obs) >= 1, 60, "first observation")
    first = obs[0]
    _send_until(g, lambda: pub.publish(JointState(header=first.header, name=["o_com"], position=[float("nan")])),
                lambda: len(trials) >= 1, 30, "trial summary")
    s = json.loads(trials[0].data)
    assert s["reason"] == "invalid command" and not s["success"] and s["steps"] == 0
    g.wait_for(lambda: len(obs) >= 3, 120, "next trial")
    d = dict(zip(obs[-1].name, obs[-1].position))
    assert d["first"] == 1.0 and d["trial"] == 1.0
    assert d["x_1"] == pytest.approx(2.1)  # the state was never integrated with the NaN


def test_malformed_observation_dropped(ros_graph):
    g = ros_graph(PAPER, nodes=["ico_learner"])
    out = g.record("o_ico", JointState, STEP_QOS)
    pub = g.publisher("observation", JointState)
    g.wait_for(lambda: g.count_subscribers("observation") >= 1, 60, "ico subscribed")
    from dual_learner.nodes.messages import observation_msg
    from dual_learner.tasks.cartpole.sim import CartPoleSim
    good = observation_msg(rclpy.time.Time(seconds=1).to_msg(), CartPoleSim(g.cfg).observation())
    bad = JointState(header=good.header, name=list(good.name), position=list(good.position)[:-3])
    good.header.stamp = rclpy.time.Time(seconds=2).to_msg()
    _send_until(g, lambda: (pub.publish(bad), pub.publish(good)), lambda: len(out) >= 1, 30,
                "o_ico for the good observation")
    assert out[0].header.stamp.sec == 2
    assert g.procs["ico_learner"].poll() is None
    assert "malformed observation dropped" in g.log("ico_learner")


def test_misspelled_parameter_stops_node(tmp_path, ros_domain):
    bad = tmp_path / "bad.yaml"
    text = open(PAPER).read().replace("    mu: 0.1", "    mu_rate: 0.1")
    bad.write_text(text)
    r = subprocess.run([sys.executable, "-m", "dual_learner.nodes.ico_learner", "--ros-args", "--params-file",
                        str(bad)], capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, ROS_DOMAIN_ID=str(ros_domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST"))
    assert r.returncode == 2
    assert "ico_learner.mu_rate" in r.stderr and str(bad) in r.stderr
    lines = stderr_lines(r.stderr)
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("ico_learner: error: "), r.stderr  # the node's name, not its file's


def test_no_node_outlives_a_killed_harness(tmp_path):
    script = tmp_path / "h.py"
    script.write_text(
        "import os, sys\n"
        f"sys.path.insert(0, {ROOT!r})\n"
        "from dual_learner.tools.harness import Graph\n"
        f"g = Graph({PAPER!r}).start()\n"
        "g.wait_connected(90)\n"
        "print(' '.join(str(p.pid) for p in g.procs.values()), flush=True)\n"
        "os.kill(os.getpid(), 9)\n")
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=180)
    pids = [int(p) for p in r.stdout.split()]
    assert len(pids) == 4
    import time
    deadline = time.monotonic() + 20
    alive = pids
    while alive and time.monotonic() < deadline:
        alive = [p for p in pids if os.path.exists(f"/proc/{p}") and "zombie" not in open(f"/proc/{p}/status").read()]
        time.sleep(0.2)
    assert not alive


def test_free_running_mode(ros_graph):
    g = ros_graph(PAPER, overrides={"cartpole_sim.mode": "free", "cartpole_sim.real_time_factor": 5.0,
                                    "cartpole_sim.max_trials": 3, "cartpole_sim.max_trial_steps": 300})
    trials = g.record("trial_summary", String)
    g.wait_for(lambda: g.run_summary() is not None, 120, "run end")
    g.wait_for(lambda: len(trials) == 3, 120, "three trial summaries")
    assert [json.loads(m.data)["trial"] for m in trials] == [0, 1, 2]
    assert "re-sending" not in g.log("cartpole_sim")  # free-running never waits for a command


TWO_INPUTS = {"ico_learner.n_inputs": 2, "ico_learner.rho0": [1.0, 1.0], "ico_learner.train_mask": [1, 0, 0, 1],
              "ico_learner.mu": 0.005, "actor_critic.n_inputs": 2, "actor_critic.critic_counts": [4, 4],
              "actor_critic.critic_centres": [-3.0, -1.0, 1.0, 3.0, -3.0, -1.0, 1.0, 3.0],
              "actor_critic.alpha": 0.001, "actor_critic.lam": 0.7, "actor_critic.v_max": 50.0,
              "actor_critic.v_min": 0.0}


def test_learners_are_task_agnostic(ros_graph):
    """The same executables with two inputs and two reflexes (the robot's shape), against the
    roles stepped in one process."""
    from dual_learner.nodes.messages import observation_msg
    from dual_learner.roles import ActorCritic, IcoLearner, Mixer, Observation
    g = ros_graph(PAPER, overrides=TWO_INPUTS, nodes=["ico_learner", "actor_critic", "mixer"])
    cmd = g.record("command", JointState)
    pub = g.publisher("observation", JointState)
    g.wait_for(lambda: g.count_subscribers("observation") >= 2 and g.count_publishers("command") >= 1, 60,
               "learners and mixer")
    seq = [Observation(np.array([0.5, -1.2]), np.array([0.5, -1.2]), np.array([0.0, 0.0]), 0.0, True, False,
                       False, False, 0, 0),
           Observation(np.array([0.4, -1.1]), np.array([0.4, -1.1]), np.array([0.4, 0.0]), 1.0, False, False,
                       False, False, 0, 1)]
    ico, ac, mx = IcoLearner(g.cfg), ActorCritic(g.cfg), Mixer(g.cfg)
    expected = []
    for i, o in enumerate(seq):
        expected.append(mx.combine(ico.on_observation(o), ac.on_observation(o), True, True))
        msg = observation_msg(rclpy.time.Time(seconds=i + 1).to_msg(), o)
        _send_until(g, lambda: pub.publish(msg), lambda: any(c.header.stamp.sec == i + 1 for c in cmd), 60,
                    f"command {i}")
    by_stamp = {c.header.stamp.sec: c.position[0] for c in cmd}
    assert [by_stamp[1], by_stamp[2]] == expected
    assert ico.rho[0] != 0.0 and ico.rho[1] == 0.0  # reflex 1 trains input 1 only


def test_runtime_parameter_changes_are_validated(ros_domain):
    from rclpy.parameter import Parameter

    from dual_learner.nodes.ico_learner import IcoNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=ros_domain)
    try:
        node = IcoNode(["ico_learner", "--ros-args", "--params-file", PAPER], context=ctx)
        bad = node.set_parameters([Parameter("mu", value=5.0)])[0]
        assert not bad.successful and "mu" in bad.reason
        nan = node.set_parameters([Parameter("threshold", value=float("nan"))])[0]
        assert not nan.successful
        ok = node.set_parameters([Parameter("mu", value=0.05)])[0]
        assert ok.successful and node.get_parameter("mu").value == 0.05
        node.destroy_node()
    finally:
        ctx.try_shutdown()


def test_the_harness_leaves_no_temporary_folder_unless_a_block_fails(capsys):
    with Graph(PAPER, nodes=[]) as g:
        d = g.log_dir
        assert os.path.exists(os.path.join(d, "params.yaml"))
    assert not os.path.exists(d)
    with pytest.raises(RuntimeError):
        with Graph(PAPER, nodes=[]) as g:
            d = g.log_dir
            raise RuntimeError("a failing block")
    assert os.path.exists(os.path.join(d, "params.yaml")) and f"logs are kept in {d}" in capsys.readouterr().err
    shutil.rmtree(d)


def _graph_nodes(node):
    return [n for n in node.get_node_names_and_namespaces() if n[0] != "harness"]


def test_a_parked_harness_node_is_taken_again_only_once_its_domain_is_empty():
    # The fixture's graphs park their harness node (tools/harness.py, _Parked). A node of the
    # stopped graph still in the domain (here a stand-in participant) keeps the parked one from
    # the next graph; once it has left, the next graph takes a parked node, clean of the last
    # graph's entities.
    import rclpy

    from dual_learner.tools import harness
    ns = "/park_test"
    a = Graph(PAPER, nodes=[], namespace=ns, park=True).start()
    a.record("observation", JointState)
    node_a, dom_a = a.node, a.domain_id
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=dom_a)
    ghost = rclpy.create_node("ghost", namespace=ns, context=ctx)
    a.wait_for(lambda: _graph_nodes(node_a), 60, "the stand-in seen")
    a.stop()
    b = Graph(PAPER, nodes=[], namespace=ns, park=True)
    assert b.domain_id != dom_a
    b.start()
    node_b = b.node
    assert node_b is not node_a
    b.stop()
    ghost.destroy_node()
    ctx.try_shutdown()
    deadline = time.monotonic() + 60
    while _graph_nodes(node_a) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _graph_nodes(node_a), "the stand-in's departure not seen"
    c = Graph(PAPER, nodes=[], namespace=ns, park=True).start()
    assert c.node in (node_a, node_b) and c.domain_id == {node_a: dom_a, node_b: b.domain_id}[c.node]
    assert c.count_subscribers("observation") == 0 and c.record("trial_summary", String) == []
    assert c.count_subscribers("trial_summary") == 1
    c.stop()
    assert any(e[4] is c.node for e in harness._PARKED.entries)


def test_a_process_with_parked_harness_nodes_keeps_the_suites_exit_status(tmp_path):
    (tmp_path / "test_p.py").write_text(
        "from dual_learner.tools.harness import Graph\n"
        f"PAPER = {PAPER!r}\n"
        "def test_ok():\n"
        "    Graph(PAPER, nodes=[], park=True).start().stop()\n"
        "def test_fails():\n"
        "    assert False, 'a failing test'\n")
    for k, rc, said in (("test_ok", 0, "1 passed"), ("test_ok or test_fails", 1, "1 failed, 1 passed")):
        p = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "test.conftest", "-k", k, str(tmp_path)],
                           cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert p.returncode == rc and said in p.stdout, p.stdout + p.stderr
