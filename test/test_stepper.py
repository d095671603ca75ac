"""The graph's roles, stepped in one process, against the batch engine: same trials, same
weights after every trial, bitwise."""
import numpy as np
import pytest

from dual_learner.roles import run_in_process
from dual_learner.tasks.cartpole.batch import run_batch
from dual_learner.tasks.cartpole.sim import CartPoleSim
from dual_learner.tasks.common import STATUS_NAMES


@pytest.mark.parametrize("preset,overrides", [
    ("paper_cfg", {}),
    ("paper_cfg", {"/**.use_ico": False}),
    ("paper_cfg", {"/**.use_rl": False}),
    ("paper_cfg", {"ico_learner.start_trial": 3}),
    ("authors_cfg", {"cartpole_sim.max_trial_steps": 300}),
    ("authors_cfg", {"cartpole_sim.max_trial_steps": 300, "actor_critic.w_reset": 2.0, "actor_critic.add_bases": False,
                     "actor_critic.td_timing": "paper", "cartpole_sim.success_rule": "two_trial"}),
    ("authors_cfg", {"/**.use_ico": False}),
    ("authors_cfg", {"/**.use_ico": False, "actor_critic.unit_draw": "sum12"}),
    # The two other combinations (docs/DESIGN.md, "Combinations"), a check trial among them.
    ("paper_cfg", {"/**.combination": "sequential", "/**.switch_trial": 4}),
    ("authors_cfg", {"/**.combination": "sequential", "/**.switch_trial": 3, "cartpole_sim.max_trial_steps": 300}),
    ("paper_cfg", {"/**.combination": "adaptive", "mixer.adapt_rate": 0.5}),
    ("paper_cfg", {"/**.combination": "adaptive", "mixer.adapt_signal": "td"}),
    ("authors_cfg", {"/**.combination": "adaptive", "mixer.adapt_signal": "reflex",
                     "cartpole_sim.max_trial_steps": 300}),
])
def test_roles_in_process_equal_engine(request, preset, overrides):
    base = {"cartpole_sim.max_trial_steps": 1500, "cartpole_sim.max_trials": 25,
            "cartpole_sim.init_x": 2.1, "cartpole_sim.init_theta_deg": 11.0}
    base.update(overrides)
    cfg = request.getfixturevalue(preset).with_overrides(base)
    log, weights, summary = run_in_process(cfg)
    r = run_batch(cfg, [(2.1, 11.0)], [cfg["cartpole_sim"]["run"]], record_trials=True, progress=False)
    n = int(r["trials"][0])
    assert summary["trials"] == n
    assert summary["status"] == STATUS_NAMES[int(r["status"][0])]
    assert [t["steps"] for t in log] == r["recs"][0, :n, 0].astype(int).tolist()
    assert np.array_equal(weights, r["recs"][0, :n, 1:11])  # rho, w, zeta_ICO, zeta_RL
    # The run includes failures and resets, so the check covers them.
    assert any(not t["success"] for t in log)


def test_bases_added_while_learning_equal_the_engines(authors_cfg):
    """The authors' critic adds bases (NGnet.c): the role adds the same ones as the engine's kernel,
    and the engine records the count."""
    cfg = authors_cfg.with_overrides({"cartpole_sim.max_trial_steps": 400, "cartpole_sim.max_trials": 30,
                                      "cartpole_sim.init_x": 2.1, "cartpole_sim.init_theta_deg": 11.0})
    roles = {}
    run_in_process(cfg, roles)
    r = run_batch(cfg, [(2.1, 11.0)], [0], progress=False)
    added = roles["ac"].added
    assert len(added) > 0 and r["bases"][0] == 162 + len(added)
    assert np.array_equal(roles["ac"].w, r["weights"][0, 4:])


def test_invalid_command_ends_trial_without_integrating(paper_cfg):
    sim = CartPoleSim(paper_cfg)
    before = sim.state
    summary = sim.step(float("nan"))
    assert summary["reason"] == "invalid command" and not summary["success"]
    assert sim.state == before
    obs = sim.observation()
    assert obs.last and obs.terminal and obs.reward == -1.0
    sim.next_trial()
    assert sim.trial == 1 and sim.observation().first


def test_second_success_rule_keeps_exploration_off_for_good(authors_cfg):
    """The authors' program: after the first balanced trial, exploration and ICO learning stay off
    (every later trial is a check trial, failed or not) and the next balanced trial ends the run."""
    seen_failed_check = seen_second_success = False
    for x, th, max_trials in ((0.5, 2.0, 40), (0.5, -4.0, 200)):
        cfg = authors_cfg.with_overrides({"cartpole_sim.max_trial_steps": 120, "cartpole_sim.max_trials": max_trials,
                                          "cartpole_sim.init_x": x, "cartpole_sim.init_theta_deg": th})
        log, _, summary = run_in_process(cfg)
        first = next(i for i, t in enumerate(log) if t["success"])
        assert all(not t["check_trial"] for t in log[:first + 1])
        assert all(t["check_trial"] for t in log[first + 1:])
        assert (summary["status"] == "success") == (sum(t["success"] for t in log) == 2)
        if summary["status"] == "success":
            assert log[-1]["success"]
            seen_second_success = True
        seen_failed_check |= any(not t["success"] for t in log[first + 1:])
        r = run_batch(cfg, [(x, th)], [0], progress=False)
        assert int(r["trials"][0]) == len(log) and STATUS_NAMES[int(r["status"][0])] == summary["status"]
    assert seen_failed_check and seen_second_success, "the cases do not cover both outcomes"
