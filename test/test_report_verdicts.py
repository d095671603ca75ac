"""The generated report's verdicts on synthetic data: an ordering or a "fewer" reads reproduced only
when the runs show it (Fisher / Mann-Whitney, Holm over the figure), a tie reads "not shown at this
scale", a stated margin is held, and a quick report's headline names its scale and runs."""
import json
import statistics

import pytest

from dual_learner import report, stats


def _fig14(shares, trials, n=200):
    """A Fig. 14 summary: per learner, n runs of which round(share * n) succeed, the successful
    runs' trials drawn as the list given repeated, failures None."""
    learners = {}
    for name in ("combined", "actor_critic", "ico"):
        k = round(shares[name] * n)
        ok = [trials[name][i % len(trials[name])] for i in range(k)]
        runs = ok + [None] * (n - k)
        q = statistics.quantiles(ok, n=4) if len(ok) > 1 else [None] * 3
        learners[name] = {"success_rate": k / n, "trials_to_success": runs,
                          "trials_to_success_quartiles": [q[0], statistics.median(ok), q[2]]}
    return {"runs": n, "learners": learners}


def _verdicts(summary):
    return {c["id"]: (v, diff) for c, _ours, _paper, diff, v in report.experiment_rows("fig14", summary)}


SPREAD = list(range(5, 25))  # 20 trial counts, median 14.5


def test_a_tie_of_the_lone_learners_is_not_reproduced():
    # The numbers are in the paper's order (0.72 > 0.495 > 0.475) but the second step is a tie.
    s = _fig14({"combined": 0.72, "actor_critic": 0.495, "ico": 0.475},
               {"combined": SPREAD, "actor_critic": SPREAD, "ico": SPREAD})
    v, diff = _verdicts(s)["fig14_order"]
    assert v == report.NOT_SHOWN, (v, diff)
    assert "Fisher" in diff and "Holm" in diff


def test_a_clear_ordering_is_reproduced_and_the_opposite_is_not():
    clear = _fig14({"combined": 0.9, "actor_critic": 0.6, "ico": 0.2},
                   {"combined": SPREAD, "actor_critic": SPREAD, "ico": SPREAD})
    assert _verdicts(clear)["fig14_order"][0] == report.REPRODUCED
    reverse = _fig14({"combined": 0.2, "actor_critic": 0.6, "ico": 0.9},
                     {"combined": SPREAD, "actor_critic": SPREAD, "ico": SPREAD})
    assert _verdicts(reverse)["fig14_order"][0] == report.NOT_REPRODUCED


def test_far_fewer_needs_its_margin():
    shares = {"combined": 0.7, "actor_critic": 0.7, "ico": 0.7}
    # 10 against 12.5 median trials over 140 successes each: significant, but short of 1.5 times.
    short = _fig14(shares, {"combined": [8, 9, 10, 11, 12], "actor_critic": [10, 11, 12.5, 14, 15], "ico": SPREAD})
    v, diff = _verdicts(short)["fig14_trials_combined"]
    assert v == report.NOT_REPRODUCED and float(diff.split("p = ")[1].split()[0]) < 0.05, (v, diff)
    far = _fig14(shares, {"combined": [8, 9, 10, 11, 12], "actor_critic": [16, 18, 20, 22, 24], "ico": SPREAD})
    assert _verdicts(far)["fig14_trials_combined"][0] == report.REPRODUCED
    # The same medians over 5 successful runs each: not decided.
    few = _fig14(shares, {"combined": [8, 9, 10, 11, 12], "actor_critic": [9, 14, 20, 26, 31], "ico": SPREAD}, n=7)
    assert _verdicts(few)["fig14_trials_combined"][0] == report.NOT_SHOWN


def test_holm_is_applied_over_the_figure():
    assert report.LEVEL == 0.05
    assert stats.holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert stats.holm([0.5, 0.001]) == pytest.approx([0.5, 0.002])
    # A pair at raw p ~ 0.03 passes alone but not beside the figure's three other tests.
    assert stats.fisher_exact(8, 10, 1, 6) == pytest.approx(0.034965034965, rel=1e-9)  # scipy's value
    assert stats.fisher_exact(5, 10, 5, 10) == pytest.approx(1.0)


def test_a_quick_reports_headline_states_its_scale_and_runs(tmp_path):
    s = _fig14({"combined": 0.75, "actor_critic": 0.5, "ico": 0.45},
               {"combined": SPREAD, "actor_critic": SPREAD, "ico": SPREAD}, n=20)
    (tmp_path / "fig14").mkdir()
    (tmp_path / "fig14" / "summary.json").write_text(json.dumps(s))
    rows = report.generate(str(tmp_path), [("fig14", "Fig. 14", None)], "quick")
    md = (tmp_path / "report.md").read_text()
    head = next(line for line in md.splitlines() if line.startswith("Scale"))
    assert head.startswith("Scale quick: reduced") and "fig14 20 runs a learner" in head
    assert f"{sum(r[5] == report.NOT_SHOWN for r in rows)} {report.NOT_SHOWN}" in head
    assert "| the paper says | ours | the paper's value | difference or test | verdict |" in md
    assert "combined 0.75 > actor-critic 0.5 > ICO 0.45" in md  # each number named by its learner
    assert f"**{report.NOT_SHOWN}**" in md and "**reproduced**" not in md.split("success rate: combinatorial")[1].split("\n")[0]
