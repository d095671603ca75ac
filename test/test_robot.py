"""The mobile robot task (Sec. 5.2): sensors, rules, the pymunk simulator against the engine,
learning, the robot graph, bad input."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from dual_learner import config
from dual_learner.cli import preset_paths
from dual_learner.config import ConfigError
from dual_learner.packing import pack, pack_world
from dual_learner.roles import run_in_process
from dual_learner.tasks.common import Learned
from dual_learner.tasks.robot import kernel as K
from dual_learner.tasks.robot import world as R
from dual_learner.tasks.robot.batch import run_robot_batch
from dual_learner.tasks.robot.sim import RobotSim

from .conftest import CONFIG

ROBOT = os.path.join(CONFIG, "robot.yaml")


@pytest.fixture(scope="module")
def robot_cfg():
    return config.load(ROBOT)


def test_phi_sign_and_proximity():
    # Heading up (+y); an object ahead-right has phi > 0, ahead-left phi < 0, straight ahead 0.
    up = math.pi / 2
    assert R.bearing(0.0, 0.0, up, 1.0, 1.0) == pytest.approx(math.radians(45))
    assert R.bearing(0.0, 0.0, up, -1.0, 1.0) == pytest.approx(math.radians(-45))
    assert R.bearing(0.0, 0.0, up, 0.0, 2.0) == pytest.approx(0.0)
    assert abs(R.bearing(0.0, 0.0, up, 0.0, -2.0)) == pytest.approx(math.pi)  # behind: +-180 deg
    # D grows as the robot approaches, 1 at the object, 0 beyond the sensing range.
    ds = [R.proximity(0.0, y, 0.0, 3.0, 4.0) for y in (-2.0, 0.0, 2.0, 3.0)]
    assert ds == sorted(ds) and ds[0] == 0.0 and ds[-1] == 1.0
    assert R.proximity(0.0, 0.0, 0.0, 3.0, 4.0) == pytest.approx(0.25)


def test_steering_sign():
    # Positive command turns right (clockwise, yaw rate < 0); forward speed stays constant; clipped.
    v, om = R.drive(0.3, 0.4, 0.4, 1.0)
    assert v == pytest.approx(0.4) and om == pytest.approx(-4 * 0.4 * 0.3 / 0.4)
    assert R.drive(-0.3, 0.4, 0.4, 1.0)[1] == pytest.approx(-om)
    assert R.drive(5.0, 0.4, 0.4, 1.0)[1] == R.drive(1.0, 0.4, 0.4, 1.0)[1]
    # Steering towards an object on the right reduces |phi|.
    x, y, a = 0.0, 0.0, math.pi / 2
    phi0 = R.bearing(x, y, a, 1.0, 2.0)
    x, y, a = R.advance(x, y, a, *R.drive(0.3, 0.4, 0.4, 1.0), 0.01)
    assert 0 < R.bearing(x, y, a, 1.0, 2.0) < phi0


def test_reward_circles_and_reflexes():
    assert R.reward_of(0.8, 0.0, 0.7) == 1.0
    assert R.reward_of(0.0, 0.71, 0.7) == -1.0
    assert R.reward_of(0.69, 0.69, 0.7) == 0.0
    # Entry mode: only the step that enters the circle.
    assert R.reward_step(0.72, 0.0, 0.69, 0.0, 0.7, R.REWARD_ENTRY) == 1.0
    assert R.reward_step(0.75, 0.0, 0.72, 0.0, 0.7, R.REWARD_ENTRY) == 0.0
    assert R.reward_step(0.75, 0.0, 0.72, 0.0, 0.7, R.REWARD_INSIDE) == 1.0
    # A reflex fires only inside its circle, proportional to phi (turning towards the object).
    assert R.reflex_of(0.4, 0.8, 0.7, 1.0) == 0.4
    assert R.reflex_of(-0.4, 0.8, 0.7, 2.0) == -0.8
    assert R.reflex_of(0.4, 0.6, 0.7, 1.0) == 0.0


def test_trial_end_rules():
    assert R.trial_end(0.96, 0.0, False, 5, 1500, 0.95) == R.END_GOAL
    assert R.trial_end(0.0, 0.96, False, 5, 1500, 0.95) == R.END_BLUE
    assert R.trial_end(0.5, 0.0, True, 5, 1500, 0.95) == R.END_WALL
    assert R.trial_end(0.5, 0.0, False, 1500, 1500, 0.95) == R.END_TIME
    assert R.trial_end(0.5, 0.0, False, 1499, 1500, 0.95) == R.END_NONE
    assert R.touches_wall(2.81, 0.0, 3.0, 0.2) and not R.touches_wall(2.79, 0.0, 3.0, 0.2)


def _place(sim, x, y, a):
    sim.body.position = (x, y)
    sim.body.angle = a
    sim.space.reindex_shapes_for_body(sim.body)
    sim._sense()


def test_pymunk_ir_and_wall_contact(robot_cfg):
    sim = RobotSim(robot_cfg)
    # Facing the right wall (x = 3) from x = 2.0: the front ray sees it 3.0 - 2.0 - 0.2 = 0.8 m
    # beyond the body; the reading maps 0 .. ir_range onto +1 .. -1.
    _place(sim, 2.0, 0.0, 0.0)
    readings, dists = sim.ir()
    assert dists[0] == pytest.approx(0.8)
    assert readings[0] == pytest.approx(1.0 - 2.0 * 0.8 / 1.0)
    assert readings[4] == -1.0 and math.isinf(dists[4])  # behind: the left wall is 5 m away
    # The ray 90 deg clockwise of the heading (index 2) points down, towards y = -3.
    _place(sim, 0.0, -2.5, 0.0)
    assert sim.ir()[1][2] == pytest.approx(0.3)
    assert not sim.touching_wall()
    _place(sim, 2.85, 0.0, 0.0)
    assert sim.touching_wall()
    assert sim.ir()[0][0] == 1.0


def test_reset_to_start_with_heading_in_range(robot_cfg):
    cfg = robot_cfg.with_overrides({"/**.use_ico": False, "robot_sim.check_after": "never"})
    sim = RobotSim(cfg)
    headings = []
    ends = set()
    for _ in range(30):
        x, y, a = sim.pose
        assert (x, y) == tuple(cfg["robot_world"]["start"])
        headings.append(math.degrees(a) - 90.0)
        while sim.step(0.0) is None:
            pass
        ends.add(sim.trial_log[-1]["end"])
        sim.next_trial()
    assert all(-45.0 <= h <= 45.0 for h in headings)
    assert max(headings) - min(headings) > 45.0  # they are spread over the range
    # Going straight ends at a wall, at an object or at the time limit (15 s = 1500 steps).
    assert ends <= {"wall", "goal", "blue", "time"} and "wall" in ends
    steps = [t["steps"] for t in sim.trial_log]
    assert max(steps) <= 1500


def test_time_limit():
    cfg = config.load(ROBOT).with_overrides({"robot_sim.max_trial_time": 0.5, "robot_sim.check_after": "never"})
    sim = RobotSim(cfg)
    while sim.step(0.0) is None:
        pass
    assert sim.trial_log[-1]["end"] == "time" and sim.trial_log[-1]["steps"] == 50
    obs = sim.observation()
    assert obs.last and not obs.terminal  # the time limit is no terminal state: the TD error bootstraps


@pytest.mark.parametrize("preset,combination", [
    ("robot", {}), ("robot_eq5_draw", {}), ("robot_group_code", {}),
    ("robot", {"/**.combination": "sequential", "/**.switch_trial": 4}),
    ("robot", {"/**.combination": "adaptive", "mixer.adapt_rate": 0.5}),
])
def test_pymunk_simulator_equals_engine(preset, combination):
    # 10 learning trials with the success test after every trial, bitwise: pymunk integrates the
    # kinematic body exactly as the engine does, for every robot preset and each combination.
    cfg = config.load(preset_paths(preset)).with_overrides({"robot_sim.max_trials": 10, "robot_sim.check_after": "every",
                                    "robot_sim.check_headings_deg": [0.0], "robot_sim.stop_on_success": False,
                                    "/**.run": 3, **combination})
    log, weights, summary = run_in_process(cfg)
    pk = pack(cfg)
    W, checks = pack_world(cfg)
    rho, w = np.zeros(2), np.zeros(2)
    rec = np.zeros((10, K.R_COLS))
    status, first, total, trials, _ = K.run_robot(pk.P, W, checks, pk.grid, pk.reflexes, np.uint64(pk.seed), 3,
                                                  Learned(rho, w, np.zeros(pk.M), np.zeros(2)), rec)
    learning = [t for t in log if not t["check_trial"]]
    assert [t["steps"] for t in learning] == rec[:, K.R_STEPS].astype(int).tolist()
    assert summary["total_steps"] == total and summary["trials"] == trials == 10
    # Every learning trial up to the first passed test was followed by one check trial.
    assert summary["success_trial"] == first
    assert len(log) - 10 == (first if first else 10)
    ww = np.array([wt for t, wt in zip(log, weights) if not t["check_trial"]])
    assert np.array_equal(ww, rec[:, K.R_RHO:K.R_ZETA + 2])
    assert np.array_equal(weights[-1, :4], np.concatenate([rho, w]))


def test_combined_learner_reaches_the_goal(robot_cfg):
    # Fixed seed and runs: the combined learner reaches the goal in learning and passes the success
    # test in some runs; the result does not depend on the number of threads.
    r1 = run_robot_batch(robot_cfg, np.arange(8), record_trials=True, threads=1, progress=False)
    r2 = run_robot_batch(robot_cfg, np.arange(8), record_trials=True, threads=2, chunk=3, progress=False)
    for k in r1:
        assert np.array_equal(r1[k], r2[k]), k
    ends = r1["recs"][:, :, K.R_END]
    assert (ends == R.END_GOAL).sum() >= 8
    assert (r1["status"] == 1).sum() >= 1
    ok = r1["status"] == 1
    # At success the green weights dominate: the policy turns towards the goal.
    wts = r1["weights"][ok]
    assert np.all(wts[:, 0] + wts[:, 2] > wts[:, 1] + wts[:, 3])


def test_success_test_reached_goal_from_every_heading(robot_cfg):
    from dual_learner.tasks.robot.experiments import trajectories
    r = run_robot_batch(robot_cfg, np.arange(8), progress=False)
    i = int(np.nonzero(r["status"] == 1)[0][0])
    wts = r["weights"][i]
    paths = trajectories(robot_cfg, wts[:2], wts[2:], robot_cfg["robot_world"]["check_headings_deg"])
    assert [e for e, _ in paths] == ["goal"] * len(paths)
    # A greedy policy that turns away from both objects never reaches the goal.
    paths = trajectories(robot_cfg, [0.0, 0.0], [-0.5, -0.5], [-45.0, 0.0, 45.0], use_ico=False)
    assert "goal" not in [e for e, _ in paths]


@pytest.mark.parametrize("override, key", [
    ({"robot_world.goal": [3.5, 0.0]}, "robot_world.goal"),
    ({"robot_world.blue": [-1.0, 1.2]}, "robot_world.goal / blue"),
    ({"robot_world.speed": 0.0}, "robot_world.speed"),
    ({"robot_world.speed": -0.2}, "robot_world.speed"),
    ({"robot_world.start": [-1.4, 0.5]}, "robot_world.start"),
])
def test_bad_geometry_refused(tmp_path, override, key):
    import yaml
    doc = yaml.safe_load(open(ROBOT))
    for k, v in override.items():
        section, name = k.split(".")
        doc[section]["ros__parameters"][name] = v
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match=key.replace("/", ".")):
        config.load(str(path))
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "dual_learner.cli", "fig14", "--config", str(path), "--out", str(out),
                        "--runs", "1"], capture_output=True, text=True)
    assert p.returncode == 2 and key in p.stderr and str(path) in p.stderr
    assert not out.exists()


def test_the_world_is_one_place_that_a_key_for_robot_sim_or_base_bridge_reaches(tmp_path):
    """robot_world holds the task's world; robot_sim and base_bridge both hold it (JOINED), so a
    file written for either node (and every file from before the section) sets it, and base_bridge
    reads it on a base without robot_sim."""
    import yaml
    doc = yaml.safe_load(open(ROBOT))
    world = doc.pop("robot_world")["ros__parameters"]
    for node in ("robot_sim", "base_bridge"):
        d = dict(doc, **{node: {"ros__parameters": dict(doc.get(node, {}).get("ros__parameters", {}),
                                                        **dict(world, goal=[-1.0, 1.5]))}})
        path = tmp_path / f"{node}.yaml"
        path.write_text(yaml.safe_dump(d))
        cfg = config.load(str(path))
        assert cfg["robot_world"]["goal"] == [-1.0, 1.5] and "goal" not in cfg["robot_sim"], node
        assert config.load(str(path), "/robot", ("base_bridge", "base_bridge"))["robot_world"]["goal"] == [-1.0, 1.5]
    assert config.holder("base_bridge", "goal") == "robot_world" and config.holder("robot_sim", "dt") == "robot_sim"
    assert config.holder("ico_learner", "goal") is None
    # A later file's world value wins whichever key either file gives it under (config/robot.yaml
    # sets robot_world.max_trials; an overlay written for robot_sim sets it again).
    over = tmp_path / "over.yaml"
    over.write_text(yaml.safe_dump({"robot_sim": {"ros__parameters": {"max_trials": 2}}}))
    for node in (None, ("base_bridge", "base_bridge"), ("robot_sim", "robot_sim")):
        cfg = config.load([ROBOT, str(over)], None if node is None else "/robot", node)
        assert cfg["robot_world"]["max_trials"] == 2, node
    over.write_text(yaml.safe_dump({"robot_world": {"ros__parameters": {"max_trials": 3}}}))
    assert config.load([str(tmp_path / "base_bridge.yaml"), str(over)])["robot_world"]["max_trials"] == 3
    # an override names the node or the section
    base = config.load(ROBOT)
    assert base.with_overrides({"robot_sim.max_trials": 3})["robot_world"]["max_trials"] == 3
    assert base.with_overrides({"robot_world.max_trials": 4})["robot_world"]["max_trials"] == 4
    with pytest.raises(ConfigError, match="override ico_learner.goal: unknown parameter"):
        base.with_overrides({"ico_learner.goal": [0.0, 0.0]})


def test_wrong_task_refused():
    p = subprocess.run([sys.executable, "-m", "dual_learner.cli", "fig14", "--config", "paper", "--out", "/tmp/x"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "task" in p.stderr


def test_goal_arrivals_lower_the_exploration(robot_cfg):
    # The actor-critic counts trials that end at a terminal step with positive reward (not in check
    # trials) and scales its exploration by exp(-arrivals / noise_decay).
    from dual_learner.roles import ActorCritic, Observation
    ac = ActorCritic(robot_cfg)
    z = np.zeros(2)

    def obs(first, last, terminal, reward, check, step):
        return Observation(z, z, z, reward, first, terminal, last, check, 0, step)

    for check, expected in ((False, 1), (True, 1), (False, 2)):
        ac.on_observation(obs(True, False, False, 0.0, check, 0))
        ac.on_observation(obs(False, True, True, 1.0, check, 1))
        assert ac.arrivals == expected
    ac.on_observation(obs(True, False, False, 0.0, False, 0))
    ac.on_observation(obs(False, True, False, 1.0, False, 1))  # the time limit: no arrival
    assert ac.arrivals == 2
    # The same noise draw, scaled by exp(-2 / 20), with the learned weights and values reset.
    ac.w[:] = 0.0
    ac.v[:] = 0.0
    o = ac.on_observation(obs(True, False, False, 0.0, False, 5))
    fresh = ActorCritic(robot_cfg)
    o0 = fresh.on_observation(obs(True, False, False, 0.0, False, 5))
    V0 = fresh.S[0]
    assert V0 == 0.0 and o0 != 0.0
    assert o == pytest.approx(o0 * math.exp(-2 / robot_cfg["actor_critic"]["noise_decay"]))
