"""What a newcomer meets at the command line: a bad --out, --dask address, preset or sweep key is
one line and exit 2 before any work; Ctrl-C says what is kept and exits 130; the results folders say
where they came from."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from .conftest import CONFIG, ROOT


def _cli(*args, timeout=300):
    t = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "dual_learner.cli", *args], capture_output=True, text=True,
                       timeout=timeout, cwd=ROOT)
    return r, time.monotonic() - t


def _one_line(r):
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    return lines[0]


@pytest.mark.parametrize("cmd", [["fig7"], ["fig6", "--grid", "3", "3", "--runs", "1"], ["fig14", "--runs", "2"],
                                 ["sweep", os.path.join(CONFIG, "sweeps", "example_alpha.yaml")]])
def test_a_bad_out_is_refused_before_any_work(tmp_path, cmd):
    afile = tmp_path / "afile"
    afile.write_text("x")
    for out, words in ((str(afile / "sub"), "is a file"), (str(afile), "is a file"),
                       ("/proc/dual_learner_out", "cannot create /proc/dual_learner_out: /proc takes no new files")):
        r, dt = _cli(*cmd, "--out", out)
        line = _one_line(r)
        assert f"--out {out}" in line and words in line, line
        assert dt < 60  # refused, not run
    assert afile.read_text() == "x" and not os.path.exists("/proc/dual_learner_out")


def test_a_bad_dask_address_and_preset_are_one_line(tmp_path):
    r, dt = _cli("fig7", "--dask", "lcal:2", "--out", str(tmp_path / "o"))
    assert "expected local, local:N or a scheduler address" in _one_line(r) and dt < 30
    r, _ = _cli("fig7", "--config", "papr", "--out", str(tmp_path / "o"))
    line = _one_line(r)
    assert "papr: no such file or preset" in line and "authors_code" in line and "robot_eq5_draw" in line
    assert not (tmp_path / "o").exists()


def test_a_misspelled_vary_key_names_the_file_and_the_key(tmp_path):
    path = tmp_path / "sw.yaml"
    path.write_text(yaml.safe_dump({"base": "paper", "vary": {"actor_critic.alpah": [0.1]}, "learners": ["ico"],
                                    "inits": {"points": [[0.0, 0.0]]}, "runs": 1}))
    r, _ = _cli("sweep", str(path), "--out", str(tmp_path / "o"))
    line = _one_line(r)
    assert line == f"dual-learner: error: {path}: vary: actor_critic.alpah: unknown parameter", line


def test_ctrl_c_of_a_sweep_says_what_is_kept_and_a_rerun_resumes(tmp_path):
    sweep = tmp_path / "sw.yaml"
    sweep.write_text(yaml.safe_dump({"base": "paper", "learners": ["actor_critic"], "inits": {"grid": [13, 25]},
                                     "runs": 3}))
    out = tmp_path / "out"
    p = subprocess.Popen([sys.executable, "-m", "dual_learner.cli", "sweep", str(sweep), "--out", str(out)],
                         cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 600
    while not list(out.glob("chunks/*/*.npz")) and time.monotonic() < deadline and p.poll() is None:
        time.sleep(0.2)
    assert p.poll() is None, "the sweep ended before a chunk was kept: make it longer"
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    last = err.strip().splitlines()[-1]
    kept = sum(len(__import__("numpy").load(c)["status"]) for c in out.glob("chunks/*/*.npz"))
    assert last == f"interrupted: {kept} runs kept in {out}/chunks; rerun the same command to resume", err[-1500:]
    assert "Traceback" not in err and kept > 0


def test_a_file_being_written_is_not_seen_by_a_glob_for_the_results(tmp_path):
    # The Ctrl-C test above waits for `chunks/*/*.npz`: a temporary file that matched it was taken
    # for a kept chunk, and a Ctrl-C during its write then left none.
    import glob

    from dual_learner import io
    seen = []

    def write(f):
        seen.extend(glob.glob(str(tmp_path / "*.npz")) + glob.glob(str(tmp_path / "*.json")))
        f.write(b"x")
    io._atomic(str(tmp_path / "chunk.npz"), "wb", write)
    assert seen == [] and os.listdir(tmp_path) == ["chunk.npz"]
    io.atomic_save(str(tmp_path / "b.npz"), a=np.arange(3))
    io.atomic_json(str(tmp_path / "c.json"), {"k": 1})
    assert sorted(os.listdir(tmp_path)) == ["b.npz", "c.json", "chunk.npz"]


def test_every_results_folder_says_where_it_came_from(tmp_path):
    from dual_learner import config
    out = tmp_path / "fig9"
    r, _ = _cli("fig9", "--config", "paper_range15", "--out", str(out))
    assert r.returncode == 0, r.stderr
    with open(out / "summary.json") as f:
        prov = json.load(f)["provenance"]
    assert prov["presets"] == "paper + paper_range15" and prov["seed"] == 1 and prov["combination"] == "parallel"
    assert prov["command"].endswith(f"fig9 --config paper_range15 --out {out}")
    assert prov["numba"] and prov["machine"]["cores"] >= 1 and prov["started"] <= prov["ended"]
    if os.path.exists(os.path.join(ROOT, ".git")):
        head = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
        assert prov["git_commit"] == head and isinstance(prov["git_dirty"], bool)
    # params.yaml holds every parameter: read back, it is the run's configuration.
    from dual_learner.cli import preset_paths
    assert config.load(str(out / "params.yaml")).sections == config.load(preset_paths("paper_range15")).sections


def test_two_overlays_lie_on_one_base():
    from dual_learner import config
    from dual_learner.cli import presets_paths
    paths = presets_paths(["robot_eq5_draw", "robot_base"])
    assert [os.path.basename(p) for p in paths] == ["robot.yaml", "robot_eq5_draw.yaml", "robot_base.yaml"]
    cfg = config.load(paths)  # robot.yaml read once: robot_eq5_draw's readings survive robot_base
    assert cfg["actor_critic"]["eligibility_noise"] == "draw" and cfg["robot_sim"]["interface"] == "base"
