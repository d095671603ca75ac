"""docs/REPORT.md's tables are the ones the generator makes from the committed results they quote;
a changed result makes its block stale, and `dual-learner report` rewrites it."""
import json
import os
import shutil
import subprocess
import sys

from dual_learner import report

from .conftest import ROOT

DOC = os.path.join(ROOT, "docs", "REPORT.md")


def test_the_report_tables_are_what_the_committed_results_give():
    specs = report.blocks_in(DOC)
    assert len(specs) >= 10, specs
    kinds = {s.split()[0] for s in specs}
    assert {"fig6", "fig7", "fig14", "orderings", "sweep", "claims"} <= kinds, kinds
    stale = report.update_doc(DOC, root=ROOT, check=True)
    assert not stale, "stale blocks (run `dual-learner report docs/REPORT.md`): " + ", ".join(s for s, _, _ in stale)


def test_a_changed_result_makes_its_block_stale_and_report_rewrites_it(tmp_path):
    src = os.path.join(ROOT, "docs", "results", "paper", "fig7")
    shutil.copytree(src, tmp_path / "fig7")
    with open(tmp_path / "setup.py", "w"):
        pass  # the document's root: where its folders are read from
    doc = tmp_path / "REPORT.md"
    doc.write_text("text\n<!-- generated: fig7 fig7 -->\n<!-- end generated -->\nmore\n")
    cli = [sys.executable, "-m", "dual_learner.cli", "report", str(doc)]
    r = subprocess.run(cli + ["--check"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 1 and "fig7 fig7:" in r.stdout, r.stdout + r.stderr
    r = subprocess.run(cli, capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and "1 rewritten" in r.stdout, r.stdout + r.stderr
    body = doc.read_text()
    assert body.startswith("text\n") and body.endswith("<!-- end generated -->\nmore\n")
    assert "| (1.0 m, −1°) | ICO | 100 % of 25 | 7.0; 7.0 | fastest |" in body
    assert subprocess.run(cli + ["--check"], capture_output=True, cwd=ROOT).returncode == 0
    s = json.loads((tmp_path / "fig7" / "summary.json").read_text())
    s["points"]["a_noncritical"]["learners"]["ico"]["success_rate"] = 0.5
    (tmp_path / "fig7" / "summary.json").write_text(json.dumps(s))
    r = subprocess.run(cli + ["--check"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 1 and "fig7 fig7: 1 lines differ" in r.stdout, r.stdout
    doc.write_text("<!-- generated: fig99 fig7 -->\n<!-- end generated -->\n")
    r = subprocess.run(cli, capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "unknown table 'fig99'" in r.stderr and len(r.stderr.strip().splitlines()) == 1
