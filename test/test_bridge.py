"""The base bridge's role without ROS: its observation of a pose is robot_sim's, value for value;
the command becomes the base's velocity within its limits; trials end, the base is reset and, for
the success test, turned to its headings."""
import math

import numpy as np
import pytest

from dual_learner import config
from dual_learner.cli import preset_paths
from dual_learner.tasks.robot.bridge import DONE, RESET, RUN, TURN, BaseBridge
from dual_learner.tasks.robot.sim import RobotSim


@pytest.fixture(scope="module")
def base_cfg():
    return config.load(preset_paths("robot_base"))


POSES = [(x, y, a) for x, y in ((0.0, -2.0), (-1.0, 0.5), (1.2, 1.6), (-2.0, 1.9), (1.9, -0.3), (0.0, 1.2))
         for a in np.linspace(-math.pi, math.pi, 9)]


def test_the_bridges_observation_is_robot_sims(base_cfg):
    """For poses around the arena (headings across +-pi, each object to the left and to the right)
    the bridge computes robot_sim's phi, phi / pi, reflexes and D exactly."""
    sim, br = RobotSim(base_cfg), BaseBridge(base_cfg)
    sides, reflexes = set(), set()
    for pose in POSES:
        sim.place(*pose)
        sim._sense()
        D = br.sense(pose)
        assert np.array_equal(br.raw, sim.raw) and np.array_equal(br.scaled, sim.scaled)
        assert np.array_equal(br.x0, sim.x0) and D == tuple(sim.D)
        sides.add((np.sign(br.raw[0]), np.sign(br.raw[1])))
        reflexes.add(bool(br.x0.any()))
    assert {(1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)} <= sides and reflexes == {True, False}


def test_the_command_is_robot_sims_drive_within_the_limits(base_cfg):
    br = BaseBridge(base_cfg.with_overrides({"base_bridge.max_linear": 0.3, "base_bridge.max_angular": 1.0}))
    sim = RobotSim(base_cfg)
    for u in (-2.0, -0.3, 0.0, 0.1, 0.7, 5.0):
        v, om, ok = br.velocity(u)
        sv, som = sim.velocity(u)
        assert ok and v == min(0.3, max(-0.3, sv)) and om == min(1.0, max(-1.0, som))
    assert br.velocity(float("nan")) == (0.0, 0.0, False) and br.velocity(float("inf"))[2] is False


def _drive_to_goal(br, heading):
    """Poses from the start straight to the goal (the world's geometry): the trial's observations."""
    sx, sy = br.cfg["robot_world"]["start"]
    gx, gy = br.cfg["robot_world"]["goal"]
    out = []
    for f in np.linspace(0.0, 1.0, 60):
        out.append(br.tick((sx + f * (gx - sx), sy + f * (gy - sy), heading)))
        if out[-1][1] is not None:
            break
    return out


def test_trials_end_reset_and_the_success_test_turns_to_its_headings(base_cfg):
    cfg = base_cfg.with_overrides({"robot_sim.max_trials": 3})
    br = BaseBridge(cfg)
    start = tuple(cfg["robot_world"]["start"])
    assert br.phase == RESET and not br.at_start((start[0] + 0.2, start[1], 0.0)) and br.at_start((*start, 0.3))
    br.reset_done((*start, 0.4))  # a learning trial from the heading the reset gave
    assert br.phase == RUN
    obs = _drive_to_goal(br, 0.4)
    first, last = obs[0][0], obs[-1][0]
    assert first.first and not first.last and first.step == 0 and first.trial == 0
    assert last.last and last.terminal and last.reward == 1.0 and obs[-1][1]["end"] == "goal"
    assert [o.step for o, _ in obs] == list(range(len(obs)))  # the noise counter: one a step
    # A goal arrival starts the success test: check trials turn to their fixed headings.
    assert br.phase == RESET and br.trials.queue
    br.reset_done((*start, 0.4))
    assert br.phase == TURN and br.trials.checking
    target = br.target
    assert target == pytest.approx(math.radians(cfg["robot_world"]["start_heading_deg"]
                                                + cfg["robot_world"]["check_headings_deg"][0]))
    om = br.turn((*start, target - 0.5))
    assert om > 0.0 and br.phase == TURN  # counter-clockwise towards the target
    assert br.turn((*start, target + 0.001)) is None and br.phase == RUN
    o, _ = br.tick((*start, target))
    assert o.check and o.first and o.trial == 1


def test_a_non_finite_command_ends_the_trial_and_a_time_limit_ends_it_too(base_cfg):
    cfg = base_cfg.with_overrides({"robot_sim.max_trial_time": 0.05, "robot_sim.check_after": "never"})
    br = BaseBridge(cfg)
    start = tuple(cfg["robot_world"]["start"])
    br.reset_done((*start, 1.0))
    br.tick((*start, 1.0))
    br.invalid_command()
    o, s = br.tick((*start, 1.0))
    assert o.last and o.terminal and s["end"] == "invalid command"
    br.reset_done((*start, 1.0))
    ends = [br.tick((*start, 1.0))[1] for _ in range(6)]
    assert ends[-1] is not None and ends[-1]["end"] == "time" and ends[-1]["steps"] == br.max_steps == 5
    assert br.trials.learning == 2


def test_the_learning_trial_success_test_and_the_runs_end(base_cfg):
    cfg = base_cfg.with_overrides({"robot_sim.success_test": "learning_trials", "robot_sim.success_streak": 2})
    br = BaseBridge(cfg)
    start = tuple(cfg["robot_world"]["start"])
    for k in range(2):
        br.reset_done((*start, 1.0))
        assert br.phase == RUN and not br.trials.checking  # no check trials
        obs = _drive_to_goal(br, 1.0)
        assert obs[-1][1]["end"] == "goal"
    assert br.phase == DONE and br.run_summary()["status"] == "success" and br.run_summary()["success_trial"] == 2


def test_moving_the_goal_moves_what_the_bridge_senses(base_cfg):
    br = BaseBridge(base_cfg)
    pose = (0.0, -2.0, math.pi / 2)
    br.sense(pose)
    before = br.raw[0]
    br.move("goal", 1.0, 0.0)  # now ahead and to the right
    br.sense(pose)
    assert br.raw[0] != before and br.raw[0] > 0.0
