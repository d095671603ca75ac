"""The Task interface: a task from outside the package (test/point_task, a point mass between two
walls) is one folder and one registry entry (DUAL_LEARNER_TASKS), and it runs on the batch
engine, through the in-process roles, and as a graph of separate processes, with no file of the
package naming it."""
import json
import os
import subprocess
import sys

import pytest

from .conftest import ROOT

POINT = os.path.join(ROOT, "test", "data", "point.yaml")


def _env(**extra):
    return {**os.environ, "DUAL_LEARNER_TASKS": "point=test.point_task", "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
            "PYTHONPATH": os.pathsep.join(p for p in (ROOT, os.environ.get("PYTHONPATH")) if p), **extra}


@pytest.fixture(scope="module")
def point_runs():
    pytest.importorskip("rclpy")
    r = subprocess.run([sys.executable, "-m", "test.point_task.run_all", POINT, "1"], capture_output=True, text=True,
                       env=_env(), cwd=ROOT, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_the_third_task_is_registered_and_its_section_is_in_the_schema(point_runs):
    assert point_runs["tasks"] == ["cartpole", "robot", "gym", "double_pole", "point"]
    assert point_runs["section"] == "point_sim"


def test_the_engine_runs_the_third_task_and_resumes_its_kept_chunks(point_runs):
    for learner, runs in point_runs["roles"].items():
        e = point_runs["engine"][learner]
        assert e["trials"] == [len(r["steps"]) for r in runs], learner
        assert e["steps"] == [r["total_steps"] for r in runs], learner
        assert e["weights"] == [r["weights"][-1][:4] for r in runs], learner
        assert e["resumed"] == 3 and e["rerun_equal"], learner  # the rerun read every run back


def test_the_third_task_learns_as_the_paper_says_its_learners_do(point_runs):
    # The reflex alone lets the mass hit the wall (the first trial fails in every run); ICO learns
    # to push back before the reflex fires and holds the mass within a few trials; the
    # actor-critic alone, with its reward only at the wall, is slower.
    roles = point_runs["roles"]
    for learner in roles:
        assert all(r["steps"][0] < 150 for r in roles[learner]), learner
    for learner in ("combined", "ico"):
        assert all(r["status"] == "success" and len(r["steps"]) <= 5 for r in roles[learner]), learner
    assert sum(len(r["steps"]) for r in roles["actor_critic"]) > sum(len(r["steps"]) for r in roles["ico"])
    # Exploration differs from run to run: the combined runs' actor weights are not all alike.
    assert len({tuple(r["weights"][-1][2:4]) for r in roles["combined"]}) == 3


def test_the_third_task_runs_as_a_graph_bit_for_bit_equal_to_its_roles(point_runs):
    g, run = point_runs["graph"], point_runs["roles"]["combined"][1]
    assert g["nodes"] == ["actor_critic", "ico_learner", "mixer", "point_sim"]
    assert g["summary"]["status"] == run["status"] and g["summary"]["total_steps"] == run["total_steps"]
    assert g["steps"] == run["steps"]
    assert g["weights"] == [w[:4] for w in run["weights"]]  # bitwise: JSON keeps every float's digits


def test_an_unknown_or_malformed_task_registration_is_one_clear_line():
    code = "import dual_learner.config"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       env=_env(DUAL_LEARNER_TASKS="point"), timeout=120)
    assert r.returncode != 0 and r.stderr == "DUAL_LEARNER_TASKS: 'point' is not name=module\n"
    r = subprocess.run([sys.executable, "-m", "dual_learner.cli", "--help"], capture_output=True, text=True, cwd=ROOT,
                       env=_env(DUAL_LEARNER_TASKS="point=test.no_such_task"), timeout=120)
    assert r.returncode != 0 and r.stderr.startswith("DUAL_LEARNER_TASKS: task 'point': test.no_such_task gives no TASK")
    assert r.stderr.count("\n") == 1
    r = subprocess.run([sys.executable, "-m", "dual_learner.nodes.task_sim", "nope"], capture_output=True, text=True,
                       cwd=ROOT, env=_env(), timeout=120)
    assert r.returncode == 2 and "no task 'nope'; the tasks are cartpole, robot, gym, double_pole, point" in r.stderr


def test_a_simulator_node_without_its_hooks_is_refused_where_it_is_defined():
    """SimNode declares the hooks a task's node supplies; a subclass naming a task without them
    fails at its class statement, naming each missing hook. The point task's node has all four."""
    from dual_learner.nodes.sim_node import SimNode

    from .point_task.node import PointSimNode
    assert all(getattr(PointSimNode, h) is not getattr(SimNode, h) for h in SimNode.HOOKS)
    with pytest.raises(TypeError, match="must define publish_state, applied"):
        class Half(SimNode):
            task = "half"

            def make_state_publishers(self):
                return None

            def trace_row(self):
                return [0.0]


def _cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "dual_learner.cli", *args], capture_output=True, text=True,
                          env=_env(), cwd=cwd, timeout=900)


def test_the_third_task_brings_its_subcommand_and_its_sweep_summary(tmp_path):
    """The point task's commands module gives `dual-learner point_runs`, and a sweep of it is
    summarised (the default summary: no inits, success share and trials), with no line of the
    CLI or of sweep_file naming it."""
    assert "point_runs" in _cli("--help").stdout
    r = _cli("point_runs", "--runs", "2", "--out", str(tmp_path / "runs"))
    assert r.returncode == 0, r.stderr[-2000:]
    summary = json.loads((tmp_path / "runs" / "summary.json").read_text())
    assert summary["runs"] == 2 and len(summary["trials"]) == 2
    assert f"{summary['successes']} of 2 runs succeeded" in r.stdout
    # A cart-pole file is refused by the point task's command, in one line.
    r = _cli("point_runs", "--config", "paper", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "is a point experiment" in r.stderr and "Traceback" not in r.stderr
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"base: {POINT}\nvariants:\n  - {{label: the file}}\n  - {{label: mu 0, set: {{ico_learner.mu: 0.0}}}}\n"
                     "learners: [ico]\nruns: 2\n")
    r = _cli("sweep", str(sweep), "--out", str(tmp_path / "sweep"))
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads((tmp_path / "sweep" / "summary.json").read_text())["results"]
    assert [e["variant"] for e in res] == ["the file", "mu 0"]
    assert all(0.0 <= e["success_rate"] <= 1.0 and "success_rate_se" in e for e in res)
    assert "ICO alone: success ± se, mean trials" in (tmp_path / "sweep" / "table.md").read_text()
    # Without ICO's learning the reflex alone never holds the mass: no run succeeds.
    assert res[1]["success_rate"] == 0.0 and res[0]["success_rate"] > 0.0
    sweep.write_text(f"base: {POINT}\ninits: {{grid: [2, 2]}}\n")
    r = _cli("sweep", str(sweep), "--out", str(tmp_path / "bad"))
    assert r.returncode == 2 and "the point task's runs start where its file says" in r.stderr
