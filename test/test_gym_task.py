"""Any Gymnasium environment as the learners' plant (the gym task): its mapping's errors are one
line each, its trials end by the environment's rules, and a short learning run through the
in-process roles equals the same run as a four-process node graph, bit for bit."""
import json
import os
import subprocess
import sys

import gymnasium  # noqa: F401  (in the test extra: a missing package fails here, it does not skip)
import mujoco  # noqa: F401
import numpy as np
import pytest
import yaml
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from dual_learner import config
from dual_learner.config import ConfigError
from dual_learner.roles import run_in_process
from dual_learner.tasks.gym.sim import GymSim, make_env
from dual_learner.tools.harness import ros_graph  # noqa: F401  (the fixture)

from .conftest import CONFIG, ROOT, stderr_lines

CARTPOLE, PENDULUM = os.path.join(CONFIG, "gym_cartpole.yaml"), os.path.join(CONFIG, "gym_inverted_pendulum.yaml")
SHORT = {"gym_sim.max_trials": 6, "gym_sim.max_trial_steps": 120}


@pytest.mark.parametrize("overrides, said", [
    ({"gym_sim.env_id": "NoSuchEnv-v0"}, "gym_sim.env_id 'NoSuchEnv-v0'"),
    ({"gym_sim.env_id": "Acrobot-v1", "gym_sim.dt": 0.2}, "maps onto Discrete(2) only"),
    ({"gym_sim.inputs": [0, 1, 2, 7]}, "component 7 is not in CartPole-v1's observation of 4"),
    ({"gym_sim.reflex_components": [2, 4]}, "component 4 is not in"),
    ({"gym_sim.dt": 0.01}, "gym_sim.dt is 0.01; CartPole-v1 steps 0.02 s"),
    ({"gym_sim.env_kwargs": "{no_such_argument: 1}"}, "gym_sim.env_kwargs:"),
    ({"gym_sim.env_kwargs": "[1, 2]"}, "a mapping of keyword arguments"),
    ({"gym_sim.reflex_function": "no.such.module:f"}, "reflex_function 'no.such.module:f'"),
])
def test_a_mapping_that_does_not_fit_is_one_line(overrides, said):
    with pytest.raises(ConfigError) as e:
        GymSim(config.load(CARTPOLE).with_overrides(overrides))
    assert said in str(e.value) and "\n" not in str(e.value), str(e.value)


@pytest.mark.parametrize("overrides, said", [
    ({"gym_sim.input_range": [1.0, 1.0]}, "one positive half range per input (4 inputs)"),
    ({"gym_sim.inputs": [0, 1, 2], "gym_sim.input_range": [1.0, 1.0, 1.0]},
     "ico_learner.n_inputs is 4; gym_sim.inputs names 3"),
    ({"gym_sim.reflex_gain": [1.0]}, "one of each per reflex component"),
])
def test_the_file_s_own_mismatches_are_refused_when_it_is_read(overrides, said):
    with pytest.raises(ConfigError) as e:
        config.load(CARTPOLE).with_overrides(overrides)
    assert said in str(e.value)


@pytest.mark.parametrize("package", ["mujoco", "imageio"])  # imageio: gymnasium's MuJoCo renderer
def test_a_missing_mujoco_is_one_line(monkeypatch, package):
    for m in [m for m in sys.modules if m == package or m.startswith((package + ".", "gymnasium.envs.mujoco"))]:
        monkeypatch.delitem(sys.modules, m)
    monkeypatch.setitem(sys.modules, package, None)  # its import fails as when it is not installed
    with pytest.raises(ConfigError) as e:
        make_env(config.load(PENDULUM))
    assert "a package is missing" in str(e.value) and "\n" not in str(e.value)


def test_the_cli_refuses_a_bad_environment_before_any_work(tmp_path):
    path = tmp_path / "bad.yaml"
    doc = yaml.safe_load(open(CARTPOLE))
    doc["gym_sim"]["ros__parameters"]["env_id"] = "CartPole-v9"
    path.write_text(yaml.safe_dump(doc))
    r = subprocess.run([sys.executable, "-m", "dual_learner.cli", "gym_runs", "--config", str(path), "--out",
                        str(tmp_path / "o")], capture_output=True, text=True, timeout=300, cwd=ROOT)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "CartPole-v9" in lines[0], r.stderr
    assert not (tmp_path / "o" / "summary.json").exists()


def test_trials_end_by_the_environment_s_rules():
    cfg = config.load(CARTPOLE).with_overrides({"gym_sim.max_trials": 3})
    sim = GymSim(cfg)
    obs = sim.observation()
    assert obs.first and obs.raw.shape == (4,) and np.all(np.abs(obs.scaled) <= 1.0)
    while sim.step(-1.0) is None:  # pushed left until the pole falls: terminated, r = -1
        assert sim.reward == 0.0
    end = sim.trial_log[-1]
    assert sim.terminal and sim.reward == -1.0 and not end["success"] and end["reason"] == "terminated"
    assert sim.observation().reflex[0] == 1.0  # the pole fell right of upright (a left push): x0 = +1
    sim.next_trial()
    # The same trial seed again: a second sim's first trial starts where this one's did.
    again = GymSim(cfg)
    assert np.array_equal(again.observation().raw, GymSim(cfg).observation().raw)
    # A trial that reaches the environment's time limit (500 steps) is a success.
    ok = GymSim(config.load(CARTPOLE).with_overrides({"gym_sim.reflex_threshold": [0.0, 0.0]}))
    k = 0
    while True:  # the reflex alone, bang-bang on theta's sign
        o = ok.observation()
        k += 1
        if ok.step(o.reflex[0]) is not None:
            break
    assert ok.trial_log[-1]["steps"] == k
    assert ok.trial_log[-1]["success"] == (k == 500)


@pytest.mark.ros
@pytest.mark.parametrize("path", [CARTPOLE, PENDULUM], ids=["CartPole-v1", "InvertedPendulum-v5"])
def test_a_short_learning_run_as_a_graph_equals_the_roles(ros_graph, path):
    cfg = config.load(path).with_overrides({**SHORT, "/**.run": 1})
    log, weights, summary = run_in_process(cfg)
    assert len(log) >= 2  # it learned over more than one trial
    g = ros_graph(path, overrides={**SHORT, "/**.run": 1})
    assert sorted(g.procs) == ["actor_critic", "gym_sim", "ico_learner", "mixer"]
    trials = g.record("trial_summary", String)
    rho, w = g.record("ico_weights", JointState), g.record("rl_weights", JointState)
    g.wait_for(lambda: g.run_summary() is not None, 300, "run end")
    g.wait_for(lambda: len(rho) == len(w) == len(trials) == g.run_summary()["trials"], 120, "every trial's weights and summary")
    assert g.run_summary() == summary
    assert [json.loads(m.data)["steps"] for m in trials] == [t["steps"] for t in log]
    got = np.array([np.concatenate([a.position, b.position]) for a, b in zip(rho, w)])
    assert np.array_equal(got, weights[:, :got.shape[1]])  # bit for bit


def test_the_node_refuses_a_bad_environment_in_one_line(tmp_path, ros_domain):
    path = tmp_path / "bad.yaml"
    doc = yaml.safe_load(open(CARTPOLE))
    doc["gym_sim"]["ros__parameters"]["inputs"] = [0, 1, 2, 9]
    path.write_text(yaml.safe_dump(doc))
    env = dict(os.environ, ROS_DOMAIN_ID=str(ros_domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    r = subprocess.run([sys.executable, "-m", "dual_learner.nodes.task_sim", "gym", "--ros-args", "--params-file",
                        str(path), "-r", "__ns:=/gym"], capture_output=True, text=True, timeout=300, cwd=ROOT, env=env)
    lines = stderr_lines(r.stderr)
    assert r.returncode == 2 and len(lines) == 1 and "component 9 is not in CartPole-v1's observation" in lines[0], \
        r.stderr


def test_a_sweep_runs_the_gym_task_as_the_roles_do(tmp_path):
    import pyarrow.parquet as pq
    sweep = tmp_path / "sw.yaml"
    sweep.write_text(yaml.safe_dump({"base": "gym_cartpole", "vary": {"actor_critic.alpha": [0.1, 0.5]},
                                     "learners": ["actor_critic"], "runs": 2}))
    r = subprocess.run([sys.executable, "-m", "dual_learner.cli", "sweep", str(sweep), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    rows = pq.read_table(tmp_path / "o" / "runs.parquet").to_pydict()
    cfg = config.load(CARTPOLE).with_overrides({"/**.use_ico": False, "/**.combination": "parallel"})
    for alpha, run, trials, steps in zip(rows["actor_critic.alpha"], rows["run"], rows["trials"], rows["steps"]):
        _log, _w, s = run_in_process(cfg.with_overrides({"actor_critic.alpha": alpha, "/**.run": run}))
        assert (trials, steps) == (s["trials"], s["total_steps"])
    assert len(rows["run"]) == 4
