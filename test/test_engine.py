"""The batch engine: determinism, thread independence, the ICO map's symmetry, divergence."""
import numpy as np
import pytest

from dual_learner.engine.jobs import interleaved
from dual_learner.tasks.cartpole.batch import run_batch
from dual_learner.tasks.cartpole.dynamics import pack_plant
from dual_learner.tasks.cartpole.experiments import areas
from dual_learner.tasks.common import DIVERGED, LEARNERS, SUCCESS, learner_cfg


def _small(cfg, **ov):
    base = {"cartpole_sim.max_trial_steps": 2000, "cartpole_sim.max_trials": 60}
    base.update(ov)
    return cfg.with_overrides(base)


INITS = [(1.0, -1.0), (-1.8, -5.0), (2.1, 11.0), (0.0, 0.0), (-2.2, 8.0), (0.5, 3.0)]


def test_fixed_seed_sweep_stable_and_thread_independent(paper_cfg):
    cfg = _small(paper_cfg)
    inits = [p for p in INITS for _ in range(3)]
    runs = np.arange(len(inits))
    a = run_batch(cfg, inits, runs, threads=1, chunk=1, progress=False)
    b = run_batch(cfg, inits, runs, threads=2, chunk=4, progress=False)
    c = run_batch(cfg, inits, runs, threads=2, chunk=1, progress=False)
    for k in ("status", "trials", "steps", "weights"):
        assert np.array_equal(a[k], b[k]) and np.array_equal(a[k], c[k]), k
    # The runs differ from each other (noise streams), and some succeed.
    assert (a["status"] == SUCCESS).any()
    assert len(set(a["steps"].tolist())) > 3


@pytest.mark.parametrize("n, chunk", [(1, 4), (6, 2), (7, 3), (30625, 400)])
def test_chunks_interleave_the_runs(n, chunk):
    order = interleaved(n, chunk)
    assert np.array_equal(np.sort(order), np.arange(n))
    K = -(-n // chunk)
    steps = np.diff(order)
    assert (steps[steps > 0] == K).all()  # within a stride the runs step by K
    # Every full chunk spans the whole range of runs (the grid), not a block of neighbours.
    for a in range(0, n - chunk + 1, chunk):
        piece = order[a:a + chunk]
        assert piece.max() - piece.min() >= n - 2 * K


def test_run_is_a_function_of_its_index_not_of_its_neighbours(paper_cfg):
    cfg = _small(paper_cfg)
    full = run_batch(cfg, INITS, np.arange(6), threads=1, progress=False)
    one = run_batch(cfg, [INITS[4]], [4], threads=1, progress=False)
    assert one["steps"][0] == full["steps"][4]
    assert np.array_equal(one["weights"][0], full["weights"][4])


def test_record_trials_matches_final(paper_cfg):
    cfg = _small(paper_cfg)
    r = run_batch(cfg, [(2.1, 11.0)], [0], record_trials=True, progress=False)
    n = r["trials"][0]
    rec = r["recs"][0]
    assert rec[:n, 0].sum() == r["steps"][0]
    assert np.array_equal(rec[n - 1, 1:9], r["weights"][0])
    assert (rec[n:] == 0).all()


def test_ico_only_map_point_symmetric(paper_cfg):
    """With a sign-symmetric rule, (x, theta) -> (-x, -theta) maps the ICO-only problem onto
    itself up to the tiny initial noise: at most a few border cells may differ."""
    cfg = _small(learner_cfg(paper_cfg, "ico"), **{"ico_learner.rule": "authors",
                                                   "cartpole_sim.max_trial_steps": 3000,
                                                   "cartpole_sim.max_trials": 200})
    thetas = np.linspace(-10, 10, 9)
    xs = np.linspace(-2.0, 2.0, 9)
    T, X = np.meshgrid(thetas, xs, indexing="ij")
    pts = np.column_stack([X.ravel(), T.ravel()])
    r = run_batch(cfg, pts, np.arange(len(pts)), progress=False)
    ok = (r["status"] == SUCCESS).reshape(9, 9)
    assert 0.2 < ok.mean() < 1.0  # a map with both outcomes, so the check has teeth
    mismatches = int((ok != ok[::-1, ::-1]).sum())
    assert mismatches <= 4, mismatches


def test_diverging_run_recorded_not_raised(paper_cfg):
    # A reflex weight of 1e300 makes the force infinite at the first reflex: that run diverges.
    cfg = _small(paper_cfg, **{"ico_learner.rho0": [1e300], "cartpole_sim.force_gain": 1e4})
    r = run_batch(cfg, [(2.1, 11.0), (0.0, 0.0)], [0, 1], progress=False)
    assert r["status"][0] == DIVERGED and r["trials"][0] >= 1
    # The sweep goes on: the other run's result is the one it has alone.
    alone = run_batch(cfg, [(0.0, 0.0)], [1], progress=False)
    assert r["status"][1] == alone["status"][0] and r["steps"][1] == alone["steps"][0] > 0


def test_divergence_reason(paper_cfg):
    from dual_learner.packing import pack
    from dual_learner.tasks.cartpole.kernel import REC_COLS, Learned, run_one
    cfg = _small(paper_cfg)
    pk = pack(cfg)
    rho = np.full(4, 1e308)
    w = np.zeros(4)
    v = np.zeros(162)
    st, tr, steps, bases = run_one(pk.P, pack_plant(cfg), pk.grid, pk.reflexes, (1, 0), (0.0, 0.1),
                                   Learned(rho, w, v, np.zeros(2)),
                                   np.zeros((0, REC_COLS)), 0)
    assert st == DIVERGED and tr == 1 and bases == 162


def test_learners_differ_and_areas_rules():
    rate = np.array([[0.0, 0.2], [0.6, 1.0]])
    a = areas(rate)
    assert a == {"mean_rate": pytest.approx(45.0), "any_success": 75.0, "majority": 50.0}
    # Each learner's configuration switches on exactly its learners, whatever the file says.
    from dual_learner.config import defaults
    base = defaults().with_overrides({"/**.use_rl": False})
    on = {name: (learner_cfg(base, name)["mixer"]["use_ico"], learner_cfg(base, name)["mixer"]["use_rl"])
          for name in LEARNERS}
    assert on == {"combined": (True, True), "actor_critic": (False, True), "ico": (True, False)}


def test_resume_from_chunks(paper_cfg, tmp_path):
    cfg = _small(paper_cfg)
    a = run_batch(cfg, INITS, np.arange(6), chunk=2, chunk_dir=str(tmp_path), label="t", progress=False)
    files = sorted(tmp_path.rglob("*.npz"))
    assert len(files) == 3
    # Tamper with one stored chunk: a rerun must read it back instead of recomputing.
    import numpy as _np
    with _np.load(files[0]) as z:
        d = {k: z[k] for k in z.files}
    d["steps"] = d["steps"] + 1000
    _np.savez_compressed(files[0], **d)
    b = run_batch(cfg, INITS, np.arange(6), chunk=2, chunk_dir=str(tmp_path), label="t", progress=False)
    held = interleaved(6, 2)[:2]  # the first chunk's runs: 0 and 3
    rest = np.setdiff1d(np.arange(6), held)
    assert np.array_equal(held, [0, 3])
    assert np.array_equal(b["steps"][held], a["steps"][held] + 1000)
    assert np.array_equal(b["steps"][rest], a["steps"][rest])
    # Another chunk size does not read chunks kept with this one (their runs differ).
    c = run_batch(cfg, INITS, np.arange(6), chunk=3, chunk_dir=str(tmp_path), label="t", progress=False)
    assert np.array_equal(c["steps"], a["steps"]) and len(sorted(tmp_path.rglob("*.npz"))) == 5


def test_progress_rate_ignores_resumed_runs():
    import io

    from dual_learner.engine.jobs import Progress
    out = io.StringIO()
    p = Progress(100, "t", stream=out)
    p.resume(90)
    p.t0 -= 10.0  # 10 s for the 5 new runs below: 2 s a run, so 5 runs left take ~10 s
    p.add(5)
    line = out.getvalue().strip().splitlines()[-1]
    assert "95/100 runs (90 resumed)" in line
    assert "~10 s left" in line


def test_shape_code_round_trip_and_limits():
    from dual_learner.simd.borrow import shape_code, shape_of
    assert shape_of(shape_code([3, 3, 6, 3])) == [3, 3, 6, 3]
    assert shape_of(shape_code([255])) == [255]
    assert shape_code([256, 2]) == 0 and shape_code([1] * 8) == 0 and shape_code([]) == 0


def test_static_grid_shape_equals_runtime_shape(paper_cfg):
    """The kernel compiled for the grid's shape and the one reading it at run time perform the
    same arithmetic: every output bitwise equal."""
    from dual_learner.packing import pack
    from dual_learner.simd.borrow import shape_code
    from dual_learner.tasks.cartpole.kernel import REC_COLS, Results, run_many
    cfg = paper_cfg.with_overrides({"cartpole_sim.max_trials": 30})
    pk = pack(cfg)
    inits = np.radians(np.array([[0.0, 0.0], [0.0, 5.0], [0.0, -9.0]]))
    inits[:, 0] = [1.0, -1.8, 2.1]
    out = []
    for code in (shape_code(pk.counts), 0):
        res = Results(np.zeros(3, np.int64), np.zeros(3, np.int64), np.zeros(3, np.int64), np.zeros((3, 8)),
                      np.zeros((3, 30, REC_COLS)), np.zeros((3, 2)), np.zeros(3, np.int64))
        run_many(pk.P, pack_plant(cfg), pk.grid, pk.reflexes, pk.seed, np.arange(3, dtype=np.int64), inits, res, code)
        out.append(res)
    assert out[0][2].sum() > 1000
    for a, b in zip(*out):
        assert np.array_equal(a, b)


def test_results_files_are_whole_and_have_the_users_file_mode(tmp_path):
    import json
    import os

    from dual_learner.io import atomic_json, atomic_save
    old = os.umask(0)
    os.umask(old)
    atomic_json(str(tmp_path / "s.json"), {"a": 1})
    atomic_save(str(tmp_path / "m.npz"), x=np.arange(3))
    for name in ("s.json", "m.npz"):
        assert os.stat(tmp_path / name).st_mode & 0o777 == 0o666 & ~old  # not mkstemp's 0600
    assert json.loads((tmp_path / "s.json").read_text()) == {"a": 1}
    assert sorted(os.listdir(tmp_path)) == ["m.npz", "s.json"]  # no temporary file left
