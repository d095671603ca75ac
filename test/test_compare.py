"""`dual-learner compare` (dual_learner/compare.py): our learners and the baselines on one plant
code, one start and one success rule, in one budget of environment steps; each run kept and a
rerun resumed. The PPO test needs the compare extra (make compare runs it; CI skips it)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from dual_learner import compare as C
from dual_learner import report

from .conftest import ROOT


def _check_episodes(rec, budget):
    success = C.CARTPOLE_SUCCESS if rec["plant"].startswith("cartpole") else 1000  # the plant's time limit
    trials = C.trials_of(rec)
    ends = [e[0] for e in trials]
    assert len(trials) == len(rec["lengths"]) and (not ends or ends[-1] <= budget)
    if rec["success"]:
        # a run ends at its first success, which the plant's success length says
        assert rec["steps_to_success"] == ends[-1] and rec["trials_to_success"] == len(ends)
        assert rec["lengths"][-1] == success
    assert all(n < success for n in rec["lengths"][:len(rec["lengths"]) - rec["success"]])


def test_the_cartpole_face_and_our_learners_start_alike():
    import gymnasium

    import dual_learner.gym  # noqa: F401
    from dual_learner.roles import make_sim
    p = C.PLANTS["cartpole_fig7b"]
    env = gymnasium.make(p.env_id, **p.env_kwargs)
    assert env.unwrapped.max_steps == C.CARTPOLE_SUCCESS
    for seed in (0, 3):
        obs, _ = env.reset(seed=seed)
        ours = make_sim(C._ours_cfg(p, "combined", seed, 1000)).observation().raw
        assert np.array_equal(obs, ours), (seed, obs, ours)
        assert obs[0] == -1.8 and obs[2] == pytest.approx(np.radians(-5.0))


def test_the_runner_keeps_each_run_within_its_budget_and_a_rerun_resumes(tmp_path, capsys):
    out, budget = str(tmp_path / "cmp"), 3000
    plants, learners = ["inverted_pendulum", "cartpole_fig8"], ["combined", "ico"]
    s = C.run(out, plants, learners, [0], budget)
    assert "4 runs to do, 0 kept" in capsys.readouterr().out
    from dual_learner.roles import run_in_process
    for pn in plants:
        for ln in learners:
            rec = json.load(open(os.path.join(out, "runs", pn, ln, "seed_0.json")))
            _check_episodes(rec, budget)
            # the runner's trials are those of the run through the roles
            log, _w, _s = run_in_process(C._ours_cfg(C.PLANTS[pn], ln, 0, budget), budget=budget)
            assert rec["lengths"] == [t["steps"] for t in log]
            r = s["plants"][pn]["learners"][ln]
            assert r["runs"] == 1 and r["successes"] == int(rec["success"])
    # ICO alone does not balance the cart-pole from (2.1 m, 11 deg) in 3000 steps: its median
    # is beyond the budget, and the table says so
    assert s["plants"]["cartpole_fig8"]["learners"]["ico"]["steps_to_success_quartiles"][1] == float("inf")
    assert os.path.exists(os.path.join(out, "curves_cartpole.png"))
    assert os.path.exists(os.path.join(out, "curves_inverted_pendulum.png"))
    again = C.run(out, plants, learners, [0], budget)
    assert "0 runs to do, 4 kept" in capsys.readouterr().out
    assert again["plants"] == s["plants"]
    rows = report.table_compare([out])
    assert len(rows) == 2 + 4 and any("| ICO alone | 1 | 0 ± 0 % | > budget [> budget, > budget] |" in r for r in rows)
    # a fresh clone has runs.json.gz, not runs/: a rerun resumes from it
    import shutil
    shutil.rmtree(os.path.join(out, "runs"))
    C.run(out, plants, learners, [0], budget)
    assert "0 runs to do, 4 kept" in capsys.readouterr().out
    # another budget is another comparison: nothing is taken from this one
    C.run(out, ["inverted_pendulum"], ["ico"], [0], budget + 1)
    assert "1 runs to do, 0 kept" in capsys.readouterr().out
    # a run kept by the first version, (end, length, success) per trial, is read as the others
    path = os.path.join(out, "runs", "cartpole_fig8", "ico", "seed_0.json")
    rec = json.load(open(path))
    ends = np.cumsum(rec["lengths"]).tolist()
    lengths = rec.pop("lengths")
    json.dump(dict(rec, episodes=[[e, n, False] for e, n in zip(ends, lengths)]), open(path, "w"))
    assert C.run(out, ["cartpole_fig8"], learners, [0], budget)["plants"]["cartpole_fig8"] == s["plants"]["cartpole_fig8"]


def test_bad_plants_or_learners_are_one_line():
    cli = [sys.executable, "-m", "dual_learner.cli", "compare", "--seeds", "1", "--budget", "10"]
    for extra, word in ((["--plants", "cartpole,nope"], "--plants"), (["--learners", "dqn"], "--learners")):
        r = subprocess.run(cli + extra + ["--out", "/nonexistent/never"], capture_output=True, text=True, cwd=ROOT)
        assert r.returncode == 2 and word in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_ppo_with_its_zoo_settings_on_a_tiny_budget_is_repeatable(tmp_path):
    pytest.importorskip("sbx")
    hp, src = C.settings("ppo", C.PLANTS["inverted_pendulum"])
    assert src.startswith("RL Zoo") and hp["n_steps"] == 32
    assert C.settings("sac", C.PLANTS["inverted_pendulum"]) == ({}, "the library's defaults")
    a = C.one_run(str(tmp_path / "a"), "inverted_pendulum", "ppo", 0, 1024)
    b = C.one_run(str(tmp_path / "b"), "inverted_pendulum", "ppo", 0, 1024)
    _check_episodes(a, 1024)
    assert len(a["lengths"]) > 5, "a thousand steps of the untrained policy are many short episodes"
    assert a["lengths"] == b["lengths"], "a fixed seed gives the same run"


def test_a_ctrl_c_keeps_the_finished_runs_and_the_same_command_goes_on(tmp_path):
    import signal
    out = str(tmp_path / "cmp")
    cli = [sys.executable, "-m", "dual_learner.cli", "compare", "--plants", "inverted_pendulum", "--learners", "ico",
           "--seeds", "20", "--budget", "20000", "--out", out]
    p = subprocess.Popen(cli, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    for line in p.stdout:
        if line.startswith("[1/20"):
            break
    p.send_signal(signal.SIGINT)
    rest, err = p.communicate(timeout=120)
    assert p.returncode == 130 and "interrupted" in err and "the same command goes on" in err, err
    kept = len(os.listdir(os.path.join(out, "runs", "inverted_pendulum", "ico")))
    assert 1 <= kept < 20
    r = subprocess.run(cli[:-4] + ["--seeds", "2", "--budget", "20000", "--out", out], capture_output=True, text=True,
                       cwd=ROOT, timeout=300)
    assert r.returncode == 0 and f"{2 - min(kept, 2)} runs to do, {min(kept, 2)} kept" in r.stdout, r.stdout + r.stderr
