"""`dual-learner sweep`: the sweep file checked against the schema before anything runs (one line,
exit 2), the table's rows equal to the engine's own runs, and a rerun resuming from kept chunks."""
import os

import numpy as np
import pytest

from dual_learner import cli
from dual_learner.engine.sweep import run_batch
from dual_learner.tasks.cartpole.experiments import learner_cfg

pq = pytest.importorskip("pyarrow.parquet")

SMALL = """base: paper
vary:
  actor_critic.alpha: [0.1, 0.5]
learners: [combined]
inits: {points: [[1.0, -1.0], [-1.8, -5.0]]}
runs: 3
"""


def _write(tmp_path, text):
    p = tmp_path / "sweep.yaml"
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize("text,words", [
    (SMALL.replace("actor_critic.alpha", "actor_critic.alpah"), ["actor_critic.alpah", "unknown parameter"]),
    (SMALL.replace("[0.1, 0.5]", "[0.1, 5.0]"), ["actor_critic.alpha", "out of range"]),
    (SMALL.replace("[0.1, 0.5]", "[0.1, fast]"), ["actor_critic.alpha"]),
    (SMALL.replace("[0.1, 0.5]", "[]"), ["actor_critic.alpha", "non-empty list"]),
    (SMALL + "seeds: 3\n", ["unknown key 'seeds'"]),
    (SMALL.replace("[combined]", "[combined, sarsa]"), ["learners"]),
    (SMALL.replace("{points: [[1.0, -1.0], [-1.8, -5.0]]}", "{grid: [0, 5]}"), ["inits", "grid"]),
    (SMALL.replace("runs: 3", "runs: 0"), ["runs"]),
    (SMALL.replace("base: paper", "base: robot"), ["cart-pole task only"]),
    (SMALL.replace("base: paper", "base: nosuchpreset"), ["nosuchpreset", "no such file"]),
])
def test_a_bad_sweep_file_is_one_line_and_exit_2(tmp_path, capsys, text, words):
    out = tmp_path / "out"
    assert cli.main(["sweep", _write(tmp_path, text), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and all(w in err[0] for w in words), err
    assert not out.exists()  # nothing ran


def test_the_table_holds_the_engines_runs_and_a_rerun_resumes(tmp_path, capsys):
    out = tmp_path / "out"
    path = _write(tmp_path, SMALL)
    assert cli.main(["sweep", path, "--out", str(out), "--threads", "2"]) == 0
    t = pq.read_table(out / "runs.parquet").to_pydict()
    assert len(t["run"]) == 2 * 2 * 3  # variants x points x runs
    base = cli.config_mod.load(cli.preset_paths("paper"))
    inits = np.repeat(np.array([[1.0, -1.0], [-1.8, -5.0]]), 3, axis=0)
    trials = {}
    for alpha in (0.1, 0.5):
        rows = [i for i, a in enumerate(t["actor_critic.alpha"]) if a == alpha]
        r = run_batch(learner_cfg(base.with_overrides({"actor_critic.alpha": alpha}), "combined"), inits,
                      np.arange(6), threads=1, progress=False)
        assert [t["trials"][i] for i in rows] == r["trials"].tolist()
        assert [t["steps"][i] for i in rows] == r["steps"].tolist()
        assert [t["w_th"][i] for i in rows] == r["weights"][:, 6].tolist()
        assert [t["x_m"][i] for i in rows] == inits[:, 0].tolist()
        trials[alpha] = r["trials"].tolist()
    assert trials[0.1] != trials[0.5]  # the varied value reached the learner
    chunks = sorted(os.listdir(out / "chunks"))
    kept = {c: os.stat(out / "chunks" / c).st_mtime_ns for c in chunks}
    before = (out / "runs.parquet").read_bytes()
    os.remove(out / "runs.parquet")
    capsys.readouterr()
    assert cli.main(["sweep", path, "--out", str(out)]) == 0
    assert sorted(os.listdir(out / "chunks")) == chunks
    assert {c: os.stat(out / "chunks" / c).st_mtime_ns for c in chunks} == kept  # read, not recomputed
    assert pq.read_table(out / "runs.parquet").to_pydict() == t
    assert (out / "runs.parquet").read_bytes() == before
