"""The report's figures and data are part of the repository: every relative link and every
`docs/results/...` path named in README.md and docs/REPORT.md must exist in the checkout."""
import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = ["README.md"] + [os.path.join("docs", f) for f in ("REPORT.md", "INTERFACE.md", "DESIGN.md", "PERFORMANCE.md",
                                                         "OPEN_CHOICES.md")]


def _links(path):
    text = open(os.path.join(ROOT, path), encoding="utf-8").read()
    base = os.path.dirname(os.path.join(ROOT, path))
    out = []
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        out.append(os.path.normpath(os.path.join(base, target.split("#")[0])))
    # Paths written out in the text (commands' output folders in docs/results are committed).
    for target in re.findall(r"(docs/results/[\w./-]+)", text):
        out.append(os.path.normpath(os.path.join(ROOT, target.rstrip("/."))))
    return out


@pytest.mark.parametrize("doc", DOCS)
def test_linked_files_exist(doc):
    links = _links(doc)
    missing = [os.path.relpath(p, ROOT) for p in links if not os.path.exists(p)]
    assert not missing, f"{doc} names files that are not in the repository: {missing}"


def test_report_links_its_figures():
    # The check above must have something to check: the report shows its figures.
    pngs = [p for p in _links(os.path.join("docs", "REPORT.md")) if p.endswith(".png")]
    assert len(pngs) >= 5


# A folder beside the repository that a user's clone does not have, and a file in it.
OUTSIDE = (os.pardir + "/" + "shared", "REPRODUCTION" + "_NOTES")


def test_no_document_points_outside_the_repository():
    for doc in DOCS:
        text = open(os.path.join(ROOT, doc), encoding="utf-8").read()
        assert not any(o in text for o in OUTSIDE), doc


def test_readme_is_short():
    assert len(open(os.path.join(ROOT, "README.md"), encoding="utf-8").read().splitlines()) <= 160


def test_the_live_parameters_table_is_the_schemas():
    from dual_learner import config
    text = open(os.path.join(ROOT, "docs", "INTERFACE.md")).read()
    assert config.live_table() in text


def test_the_topic_tables_are_the_topic_module_s():
    from dual_learner import report
    doc = os.path.join(ROOT, "docs", "INTERFACE.md")
    assert [s.split()[1] for s in report.blocks_in(doc)] == ["cartpole", "robot", "double_pole", "base", "gym"]
    stale = report.update_doc(doc, root=ROOT, check=True)
    assert not stale, "stale blocks (run `dual-learner report docs/INTERFACE.md`): " + ", ".join(s for s, _, _ in stale)


def test_a_topic_has_one_type_and_one_qos_in_every_graph():
    from dual_learner.nodes import topics
    by_name = {}
    for t in topics.TOPICS:
        by_name.setdefault(t.name, set()).add((t.type, t.qos))
    assert all(len(v) == 1 for v in by_name.values()), {k: v for k, v in by_name.items() if len(v) > 1}
    assert {g for t in topics.TOPICS for g in [t.graph]} == set(topics.GRAPHS)
    # the recorder's default: every recorded row of the graph, the adaptive mixer's weights with it only
    cfg = {"mixer": {"task": "robot", "combination": "parallel"}, "robot_sim": {"interface": "base"}}
    assert set(topics.default_topics(cfg)) == {"odom", "scan", "cmd_vel", "command", "observation", "o_ico", "o_rl",
                                               "trial_summary", "trial_stats", "run_summary", "ico_weights",
                                               "rl_weights"}
    cfg["mixer"]["combination"] = "adaptive"
    assert "mixer_weights" in topics.default_topics(cfg)
    assert topics.qos_for("/robot/goal_pose").durability == topics.LATCHED_QOS.durability
