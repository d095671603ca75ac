"""`dual-learner sweep`: the sweep file checked against the schema before anything runs (one line,
exit 2), the table's rows equal to the engine's own runs, and a rerun resuming from kept chunks."""
import json
import os
import sys

import numpy as np
import pytest

from dual_learner import cli
from dual_learner.tasks.cartpole.batch import run_batch
from dual_learner.tasks.common import learner_cfg
from dual_learner.tasks.robot.batch import run_robot_batch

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
    (SMALL.replace("base: paper", "base: robot"), ["inits", "robot"]),
    (SMALL + "variants:\n  - {label: a, set: {ico_learner.muu: 1.0}}\n", ["variants", "ico_learner.muu"]),
    (SMALL + "variants:\n  - {label: a}\n  - {label: a, set: {ico_learner.mu: 0.5}}\n", ["label 'a'", "twice"]),
    (SMALL + "variants:\n  - {name: a}\n", ["variants", "label"]),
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
    # The table: per variant, each point's success share and mean trials to success.
    md = (out / "table.md").read_text()
    assert "combinatorial at (1 m, -1°): success, trials" in md and (out / "curves.png").exists()
    for alpha in (0.1, 0.5):
        cells = []
        for p in (0, 1):
            tr = [t["trials"][i] for i, (a, q, st) in enumerate(zip(t["actor_critic.alpha"], t["point"], t["status"]))
                  if a == alpha and q == p and st == "success"]
            cells.append(f"{100 * len(tr) / 3:.0f} %, {np.mean(tr):.1f}" if tr else "0 %, -")
        assert f"| actor_critic.alpha = {alpha} | {cells[0]} | {cells[1]} |" in md, md
    chunks = sorted(os.listdir(out / "chunks"))
    kept = {c: os.stat(out / "chunks" / c).st_mtime_ns for c in chunks}
    before = pq.read_schema(out / "runs.parquet")
    os.remove(out / "runs.parquet")
    capsys.readouterr()
    assert cli.main(["sweep", path, "--out", str(out)]) == 0
    assert sorted(os.listdir(out / "chunks")) == chunks
    assert {c: os.stat(out / "chunks" / c).st_mtime_ns for c in chunks} == kept  # read, not recomputed
    assert _same(pq.read_table(out / "runs.parquet").to_pydict(), t)
    after = pq.read_schema(out / "runs.parquet")
    assert after.remove_metadata() == before.remove_metadata()
    # the provenance differs only in its times: a rerun is a new run of the command
    prov = [json.loads(s.metadata[b"dual_learner.provenance"]) for s in (before, after)]
    for p in prov:
        del p["started"], p["ended"], p["core_s"]
    assert prov[0] == prov[1] and prov[0]["presets"] == "paper"


def _table(out):
    return pq.read_table(os.path.join(out, "runs.parquet")).to_pydict()


def _same(a, b):
    """Tables equal bit for bit (a diverged run's NaN weights included)."""
    def bits(col):
        v = np.asarray(col)
        return v.view(np.uint64).tolist() if v.dtype == np.float64 else v.tolist()
    return list(a) == list(b) and all(bits(a[c]) == bits(b[c]) for c in a)


MANY = """base: paper
vary:
  actor_critic.alpha: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
learners: [combined, actor_critic]
inits: {points: [[1.0, -1.0], [-1.8, -5.0], [2.1, 11.0]]}
runs: 4
"""


def test_threads_a_local_cluster_and_a_killed_worker_give_one_table(tmp_path, capsys):
    pytest.importorskip("distributed")
    import signal

    from dual_learner import sweep_file
    from dual_learner.engine.jobs import DASK, close_dask, use_dask
    path = _write(tmp_path, MANY)
    assert cli.main(["sweep", path, "--out", str(tmp_path / "threads")]) == 0
    assert cli.main(["sweep", path, "--out", str(tmp_path / "cluster"), "--dask", "local:2"]) == 0
    assert "dashboard" in capsys.readouterr().err
    assert DASK["client"] is None  # closed with the command
    want = _table(tmp_path / "threads")
    assert any(s == "diverged" for s in want["status"])  # NaN weights, compared by their bits
    assert _same(_table(tmp_path / "cluster"), want)
    assert not (tmp_path / "threads" / "maps.npz").exists()  # points, not a grid
    # A worker killed while it runs a task: Dask reruns the task elsewhere, the table is the same.
    # The first worker to start a task kills itself there (a plugin's transition hook), so the
    # kill always lands on a running task, however fast the sweep.
    import cloudpickle
    from distributed.diagnostics.plugin import WorkerPlugin

    class KillOnFirstTask(WorkerPlugin):
        def __init__(self, marker):
            self.marker = marker

        def transition(self, key, start, finish, **kwargs):
            if finish == "executing":
                try:
                    os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL))
                except FileExistsError:
                    return
                os.kill(os.getpid(), signal.SIGKILL)
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    marker = str(tmp_path / "killed")
    client = use_dask("local:2")
    try:
        client.register_plugin(KillOnFirstTask(marker))
        sweep_file.run(sweep_file.load(path, cli.preset_paths), str(tmp_path / "killed_run"))
    finally:
        close_dask()
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert os.path.exists(marker)
    assert _same(_table(tmp_path / "killed_run"), want)


def test_a_slurm_cluster_writes_its_job_script_and_takes_the_sweeps():
    # As far as SLURM can be tested here: the README's cluster object builds, its job script starts
    # Dask workers for its scheduler, and --dask's client connects to that scheduler.
    jq = pytest.importorskip("dask_jobqueue")
    from dual_learner.engine.jobs import DASK, close_dask, use_dask
    cluster = jq.SLURMCluster(cores=8, processes=8, memory="16GB", walltime="02:00:00",
                              job_extra_directives=["--partition=short"])
    try:
        script = cluster.job_script()
        assert "#SBATCH --cpus-per-task=8" in script and "#SBATCH --partition=short" in script
        assert "dask_worker" in script and cluster.scheduler_address in script and "--nworkers 8" in script
        client = use_dask(cluster.scheduler_address)
        assert DASK["client"] is client and client.status == "running"
    finally:
        close_dask()
        cluster.close()
    assert DASK["client"] is None


def test_a_bad_dask_option_is_one_line_and_exit_2(tmp_path, capsys):
    pytest.importorskip("distributed")
    assert cli.main(["sweep", _write(tmp_path, SMALL), "--out", str(tmp_path / "o"), "--dask", "local:0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--dask local:0" in err[0] and "at least one worker" in err[0], err
    assert not (tmp_path / "o").exists()


def test_a_grid_sweep_writes_its_maps(tmp_path):
    text = SMALL.replace("{points: [[1.0, -1.0], [-1.8, -5.0]]}", "{grid: [3, 5]}").replace("runs: 3", "runs: 2")
    out = tmp_path / "out"
    assert cli.main(["sweep", _write(tmp_path, text), "--out", str(out)]) == 0
    t = _table(out)
    with np.load(out / "maps.npz") as z:
        assert z["theta_deg"].tolist() == [-12.0, 0.0, 12.0] and len(z["x_m"]) == 5
        for k, alpha in enumerate((0.1, 0.5)):  # the map is the runs' success rate per grid point
            ok = np.array([s == "success" for s, a in zip(t["status"], t["actor_critic.alpha"]) if a == alpha])
            assert np.array_equal(z[f"rate_{k}"], ok.reshape(3 * 5, 2).mean(axis=1).reshape(3, 5))


ROBOT = """base: robot
variants:
  - {label: the preset}
  - {label: ICO threshold 0.3 rad, set: {ico_learner.threshold: 0.3}}
vary:
  robot_sim.max_trials: [40]
learners: [combined, ico]
runs: 4
"""


def test_a_robot_sweep_of_named_variants_holds_the_engines_runs(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(["sweep", _write(tmp_path, ROBOT), "--out", str(out)]) == 0
    t = _table(out)
    assert len(t["run"]) == 2 * 2 * 4 and "x_m" not in t
    base = cli.config_mod.load(cli.preset_paths("robot"))
    for label, over in (("the preset", {}), ("ICO threshold 0.3 rad", {"ico_learner.threshold": 0.3})):
        for learner in ("combined", "ico"):
            rows = [i for i, (v, ln) in enumerate(zip(t["variant"], t["learner"]))
                    if v.startswith(label) and ln == learner]
            r = run_robot_batch(learner_cfg(base.with_overrides({**over, "robot_sim.max_trials": 40}), learner),
                                np.arange(4), progress=False)
            assert [t["success_trial"][i] for i in rows] == r["success_trial"].tolist()
            assert [t["steps"][i] for i in rows] == r["steps"].tolist()
            assert [t["w_G"][i] for i in rows] == r["weights"][:, 2].tolist()
    assert t["robot_sim.max_trials"] == [40] * 16
    md = (out / "table.md").read_text()
    assert "| the preset, robot_sim.max_trials = 40 |" in md and "ICO threshold 0.3 rad" in md
    assert sum(line.startswith("| ") for line in md.splitlines()) == 3  # the header, two variants
    ok = [i for i, (v, ln, st) in enumerate(zip(t["variant"], t["learner"], t["status"]))
          if v.startswith("the preset") and ln == "combined" and st == "success"]
    assert ok  # some runs succeeded: the table's cell is their share and mean trials
    trials = np.mean([t["success_trial"][i] for i in ok])
    se = 100 * (len(ok) / 4 * (1 - len(ok) / 4) / 4) ** 0.5
    assert f"| the preset, robot_sim.max_trials = 40 | {100 * len(ok) / 4:.0f} ± {se:.0f} %, {trials:.0f} |" in md
    assert (out / "sweep.png").stat().st_size > 0


def test_fig14_on_a_local_cluster_gives_the_threads_summary(tmp_path, capsys):
    pytest.importorskip("distributed")
    import json

    def summary(out):
        with open(out / "summary.json") as f:
            doc = json.load(f)
        for s in doc["learners"].values():
            s.pop("core_s")
        return {k: v for k, v in doc.items() if k not in ("wall_time_s", "provenance")}
    args = ["fig14", "--runs", "4", "--max-trials", "12", "--learners", "combined", "actor_critic"]
    assert cli.main(args + ["--out", str(tmp_path / "threads")]) == 0
    assert cli.main(args + ["--out", str(tmp_path / "dask"), "--dask", "local:1"]) == 0
    assert "dashboard" in capsys.readouterr().err
    assert summary(tmp_path / "dask") == summary(tmp_path / "threads")


@pytest.mark.parametrize("name", sorted(f for f in os.listdir(os.path.join(os.path.dirname(__file__), "..", "config",
                                                                         "sweeps")) if f.endswith(".yaml")))
def test_the_shipped_sweep_files_pass_the_schema(name):
    from dual_learner import sweep_file
    sw = sweep_file.load(os.path.join(os.path.dirname(__file__), "..", "config", "sweeps", name), cli.preset_paths)
    assert sw.variants and sw.learners and sw.runs >= 1
    assert len({label for label, _, _ in sw.variants}) == len(sw.variants)  # every row of its table named apart
