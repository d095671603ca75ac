"""The three combinations of the two learners (docs/DESIGN.md, "Combinations"): the parallel sum
unchanged bit for bit, the sequential weight mapping by hand, the adaptive rule on a constructed
sequence, and each in the engine as the text defines it."""
import json
import os

import numpy as np
import pytest

from dual_learner import config
from dual_learner.core.mixer import SIGNAL_REFLEX, SIGNAL_REWARD, SIGNAL_TD, adapt_signal, adapt_zeta, ico_to_actor
from dual_learner.roles import ActorCritic, Mixer, Observation, input_scales
from dual_learner.tasks.cartpole.batch import run_batch
from dual_learner.tasks.cartpole.experiments import FIG7_POINTS
from dual_learner.tasks.cartpole.kernel import REC_RHO, REC_W, REC_ZETA
from dual_learner.tasks.common import SUCCESS, learner_cfg

ROOT = os.path.join(os.path.dirname(__file__), "..")


@pytest.mark.parametrize("kernel", ["auto", "scalar"])
def test_the_parallel_sum_reproduces_the_committed_fig7(paper_cfg, kernel):
    # docs/results/paper/fig7 equals the Fig. 7 computed before the combinations existed: every
    # run's trials again, on the four-lane kernel and on the one-run kernel that holds the others.
    with open(os.path.join(ROOT, "docs", "results", "paper", "fig7", "summary.json")) as f:
        want = json.load(f)
    for key, (x, th) in FIG7_POINTS.items():
        for learner in ("combined", "actor_critic"):
            r = run_batch(learner_cfg(paper_cfg, learner), [(x, th)] * 25, np.arange(25), kernel=kernel,
                          progress=False)
            got = [int(t) if s == SUCCESS else None for s, t in zip(r["status"], r["trials"])]
            assert got == want["points"][key]["learners"][learner]["trials_to_success"], (key, learner)
            assert (r["zetas"] == paper_cfg["mixer"]["zeta"]).all()


def test_ico_weights_map_onto_the_actor_by_hand(paper_cfg):
    # paper: ICO on inputs scaled by (2.4 m, 3.5 m/s, 12 deg, 2.0 rad/s), the actor on raw states.
    rho = np.array([0.6, -0.35, 1.2, 0.5])
    ac = ActorCritic(paper_cfg)
    ac.take_ico_weights(rho)
    by_hand = [0.6 / 2.4, -0.35 / 3.5, 1.2 / (12 * np.pi / 180), 0.5 / 2.0]
    assert ac.w.tolist() == pytest.approx(by_hand, rel=1e-15)
    # Inside the ranges the actor's output equals ICO's learned part for any state.
    x = np.array([1.3, -2.0, 0.1, 1.1])
    z = x / np.asarray(paper_cfg["cartpole_sim"]["input_range"])
    assert ac.w @ x == pytest.approx(rho @ z, rel=1e-14)
    # Raw ICO inputs and scaled actor inputs: the inverse factors; the robot's phi / pi.
    w = np.empty(4)
    ico_to_actor(rho, np.ones(4), np.array([2.4, 3.5, 0.2, 2.0]), w)
    assert w.tolist() == pytest.approx([0.6 * 2.4, -0.35 * 3.5, 1.2 * 0.2, 0.5 * 2.0], rel=1e-15)
    robot = config.load(os.path.join(ROOT, "config", "robot.yaml"))
    assert input_scales(robot, False).tolist() == [np.pi, np.pi] and input_scales(robot, True).tolist() == [1, 1]


def test_the_adaptive_rule_on_a_constructed_sequence():
    total = 1.0  # 2 zeta with zeta = 0.5
    zi, zr = adapt_zeta(0.5, 0.5, 2.0, 0.5, -1.0, 0.1, total)  # a failure: the busier output loses
    assert (zi, zr) == pytest.approx((0.3 / 0.75, 0.45 / 0.75))
    zi, zr = adapt_zeta(zi, zr, -1.0, 0.0, 1.0, 0.1, total)  # a reward: |O_ICO| = 1, O_RL idle
    assert (zi, zr) == pytest.approx((0.5 / 1.1, 0.6 / 1.1))
    assert zi + zr == pytest.approx(total)
    assert adapt_zeta(0.5, 0.5, 10.0, 0.1, -10.0, 0.1, total) == pytest.approx((0.0, 1.0))  # bounded at 0
    assert adapt_zeta(0.1, 0.1, 1.0, 1.0, -1.0, 1.0, total) == (0.5, 0.5)  # both at 0: back to the start
    x0 = np.array([0.3, -0.2])
    assert adapt_signal(SIGNAL_REWARD, -1.0, x0, 0.7) == -1.0
    assert adapt_signal(SIGNAL_TD, -1.0, x0, 0.7) == 0.7
    assert adapt_signal(SIGNAL_REFLEX, -1.0, x0, 0.7) == pytest.approx(-0.5)


def test_the_mixer_role_learns_only_after_a_weighted_step_outside_check_trials(paper_cfg):
    mx = Mixer(paper_cfg.with_overrides({"/**.combination": "adaptive", "mixer.adapt_rate": 0.1}))

    def obs(reward, first=False, check=False):
        return Observation(np.zeros(4), np.zeros(4), np.zeros(1), reward, first, reward < 0, False, check, 0, 0)
    assert mx.combine(2.0, 0.5, True, True) == 0.5 * 2.0 + 0.5 * 0.5
    mx.adapt(obs(-1.0), 0.0)
    assert mx.zeta.tolist() == pytest.approx([0.4, 0.6])
    mx.combine(2.0, 0.5, True, True, check=True)
    mx.adapt(obs(-1.0), 0.0)
    assert mx.zeta.tolist() == pytest.approx([0.4, 0.6])  # no learning in a check trial
    assert mx.combine(2.0, 0.5, True, False) == 0.5 * 2.0  # one learner: the parallel rule


def test_the_sequential_engine_hands_icos_weights_to_the_actor(paper_cfg):
    # With the actor's rate 0 the actor keeps what it was handed: the map of ICO's last rho.
    cfg = paper_cfg.with_overrides({"/**.combination": "sequential", "/**.switch_trial": 6,
                                    "actor_critic.alpha": 0.0, "cartpole_sim.max_trials": 12})
    r = run_batch(cfg, [(2.1, 11.0)], [0], record_trials=True, progress=False)
    rec = r["recs"][0]
    assert int(r["trials"][0]) > 6
    assert (rec[:6, REC_W:REC_W + 4] == 0).all()  # the actor-critic was off
    w = np.empty(4)
    ico_to_actor(rec[5, REC_RHO:REC_RHO + 4], np.asarray(cfg["cartpole_sim"]["input_range"]), np.ones(4), w)
    n = int(r["trials"][0])
    assert np.array_equal(rec[6:n, REC_W:REC_W + 4], np.tile(w, (n - 6, 1)))
    assert np.array_equal(rec[6:n, REC_RHO:REC_RHO + 4], np.tile(rec[5, REC_RHO:REC_RHO + 4], (n - 6, 1)))  # ICO stopped


def test_the_adaptive_engine_keeps_the_gain_and_moves_the_ratio(paper_cfg):
    cfg = paper_cfg.with_overrides({"/**.combination": "adaptive", "mixer.adapt_rate": 0.2,
                                    "cartpole_sim.max_trials": 30})
    r = run_batch(cfg, [(2.1, 11.0), (-1.8, -5.0)], [0, 1], record_trials=True, progress=False)
    z = r["recs"][0, :int(r["trials"][0]), REC_ZETA:REC_ZETA + 2]
    assert np.allclose(z.sum(axis=1), 1.0) and (z >= 0).all()
    assert not np.allclose(z, 0.5)  # the reward at failures moved them
    assert np.array_equal(r["zetas"][0], z[-1])


@pytest.mark.parametrize("over,words", [
    ({"/**.combination": "sequential", "/**.use_rl": False}, ["combination", "use_ico and use_rl"]),
    ({"/**.combination": "serial"}, ["combination"]),
    ({"/**.switch_trial": 0}, ["switch_trial"]),
    ({"mixer.adapt_signal": "value"}, ["adapt_signal"]),
])
def test_a_bad_combination_is_refused(paper_cfg, over, words):
    with pytest.raises(config.ConfigError) as exc:
        paper_cfg.with_overrides(over)
    assert all(w in str(exc.value) for w in words), str(exc.value)


def test_the_cli_flag_changes_the_combined_learner_only(tmp_path, capsys):
    from dual_learner import cli
    args = ["fig7", "--runs", "3", "--max-trials", "60"]
    assert cli.main(args + ["--out", str(tmp_path / "p")]) == 0
    assert cli.main(args + ["--out", str(tmp_path / "s"), "--combination", "sequential"]) == 0
    p, s = (json.load(open(tmp_path / d / "summary.json"))["points"] for d in ("p", "s"))
    for key in p:
        for learner in ("actor_critic", "ico"):
            assert p[key]["learners"][learner] == s[key]["learners"][learner]
    assert any(p[k]["learners"]["combined"] != s[k]["learners"]["combined"] for k in p)
