"""`dual-learner sweep SWEEP.yaml --out DIR`: learning runs over the Cartesian product of any
parameters' values, one row per run in a Parquet table.

A sweep file names its base experiment (a preset or a file, or a list of them, overlaid in
order), the parameters it varies (`section.name: [values]`, every one checked against the schema
before anything runs), the learners, the initial conditions (a grid like Fig. 6's, or a list of
points) and the runs per point:

    base: paper
    vary:
      actor_critic.alpha: [0.1, 0.5]
      cartpole_sim.input_range: [[2.4, 0.5, 0.21, 0.5], [2.4, 1.5, 0.21, 1.5]]
    learners: [combined, actor_critic]
    inits: {grid: [13, 25]}          # or {points: [[1.0, -1.0], [-1.8, -5.0]]}  (x in m, theta in deg)
    runs: 5

Each (variant, learner) runs on the batch engine with its chunks kept under DIR/chunks, so
rerunning the same command resumes; a grid also gets its success-rate maps (DIR/maps.npz). The
cart-pole task only, so far.
"""
import itertools
import os
import time

import numpy as np
import yaml

from . import config as config_mod
from .config import ConfigError
from .engine.sweep import atomic_json, atomic_save, run_batch
from .tasks.common import STATUS_NAMES, SUCCESS

KEYS = ("base", "vary", "learners", "inits", "runs")
WEIGHTS = ("rho_x", "rho_xd", "rho_th", "rho_thd", "w_x", "w_xd", "w_th", "w_thd")


class Sweep:
    """A checked sweep: the base config, the variants (override dicts), learners, inits, runs."""

    def __init__(self, base, names, variants, learners, inits, grid, runs, source):
        self.base, self.names, self.variants = base, names, variants
        self.learners, self.inits, self.grid, self.runs, self.source = learners, inits, grid, runs, source


def _fail(source, what):
    raise ConfigError(f"{source}: {what}")


def load(path, preset_paths):
    """Read and check a sweep file; preset_paths(name) -> the files of a preset (the CLI's)."""
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as exc:
        raise ConfigError(f"{path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not YAML ({exc.__class__.__name__})") from None
    return from_dict(doc, path, preset_paths)


def from_dict(doc, source, preset_paths):
    from .tasks.cartpole.experiments import LEARNERS, grid_axes
    if not isinstance(doc, dict):
        _fail(source, "a sweep file is a mapping of " + ", ".join(KEYS))
    unknown = sorted(set(doc) - set(KEYS))
    if unknown:
        _fail(source, f"unknown key {unknown[0]!r} (expected {', '.join(KEYS)})")
    base = doc.get("base", "paper")
    bases = base if isinstance(base, list) else [base]
    if not bases or not all(isinstance(b, str) for b in bases):
        _fail(source, "base: a preset name or file, or a list of them")
    here = os.path.dirname(os.path.abspath(source)) if os.path.exists(source) else "."
    files = []
    for b in bases:
        rel = os.path.join(here, b)
        files += preset_paths(rel if os.path.exists(rel) else b)
    cfg = config_mod.load(files)
    if cfg["mixer"]["task"] != "cartpole":
        _fail(source, f"base: /**.task is {cfg['mixer']['task']!r}; sweeps run the cart-pole task only, so far")
    vary = doc.get("vary") or {}
    if not isinstance(vary, dict):
        _fail(source, "vary: a mapping of section.name: [values]")
    for name, values in vary.items():
        if not isinstance(values, list) or not values:
            _fail(source, f"vary: {name}: a non-empty list of values")
    names = list(vary)
    variants = [dict(zip(names, combo)) for combo in itertools.product(*(vary[n] for n in names))]
    for v in variants:
        try:
            cfg.with_overrides(v)  # the schema's check of each name and value, and the cross-checks
        except ConfigError as exc:
            _fail(source, f"vary: {str(exc).removeprefix('override ')}")
    learners = doc.get("learners", list(LEARNERS))
    if not isinstance(learners, list) or not learners or any(ln not in LEARNERS for ln in learners):
        _fail(source, f"learners: a list of {', '.join(LEARNERS)}")
    inits = doc.get("inits", {"grid": [13, 25]})
    grid = None
    if not isinstance(inits, dict) or len(inits) != 1 or next(iter(inits)) not in ("grid", "points"):
        _fail(source, "inits: {grid: [n_theta, n_x]} or {points: [[x_m, theta_deg], ...]}")
    if "grid" in inits:
        g = inits["grid"]
        if not (isinstance(g, list) and len(g) == 2 and all(isinstance(n, int) and n >= 1 for n in g)):
            _fail(source, "inits: grid: [n_theta, n_x], two counts of at least 1")
        thetas, xs = grid_axes(*g)
        T, X = np.meshgrid(thetas, xs, indexing="ij")
        pts = np.column_stack([X.ravel(), T.ravel()])
        grid = (thetas, xs)
    else:
        p = inits["points"]
        ok = isinstance(p, list) and p and all(isinstance(q, list) and len(q) == 2 and
                                              all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in q)
                                              for q in p)
        if not ok:
            _fail(source, "inits: points: a list of [x_m, theta_deg] pairs")
        pts = np.array(p, dtype=float)
    runs = doc.get("runs", 5)
    if not isinstance(runs, int) or isinstance(runs, bool) or runs < 1:
        _fail(source, "runs: a count of at least 1")
    return Sweep(cfg, names, variants, list(learners), pts, grid, runs, source)


def run(sw, out, threads=None):
    """Run every (variant, learner); write DIR/runs.parquet (one row per learning run) and
    DIR/summary.json. Returns the summary."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from .tasks.cartpole.experiments import areas, learner_cfg
    os.makedirs(out, exist_ok=True)
    inits = np.repeat(sw.inits, sw.runs, axis=0)
    run_ids = np.arange(len(inits))
    point = np.repeat(np.arange(len(sw.inits)), sw.runs)
    cols = {n: [] for n in sw.names}
    cols.update({k: [] for k in ("learner", "x_m", "theta_deg", "point", "run", "status", "trials", "steps")})
    cols.update({k: [] for k in WEIGHTS})
    summary = {"source": sw.source, "varied": sw.names, "runs_per_point": sw.runs, "points": len(sw.inits),
               "results": []}
    maps = {}
    for i, variant in enumerate(sw.variants):
        cfg = sw.base.with_overrides(variant)
        for learner in sw.learners:
            t0 = time.monotonic()
            label = f"sweep {i + 1}/{len(sw.variants)} {learner}"
            res = run_batch(learner_cfg(cfg, learner), inits, run_ids, threads=threads, label=label,
                            chunk=200, chunk_dir=os.path.join(out, "chunks"))
            n = len(run_ids)
            for name in sw.names:
                cols[name] += [variant[name]] * n
            cols["learner"] += [learner] * n
            cols["x_m"] += inits[:, 0].tolist()
            cols["theta_deg"] += inits[:, 1].tolist()
            cols["point"] += point.tolist()
            cols["run"] += run_ids.tolist()
            cols["status"] += [STATUS_NAMES[int(s)] for s in res["status"]]
            cols["trials"] += res["trials"].tolist()
            cols["steps"] += res["steps"].tolist()
            for j, k in enumerate(WEIGHTS):
                cols[k] += res["weights"][:, j].tolist()
            ok = (res["status"] == SUCCESS).reshape(len(sw.inits), sw.runs)
            if sw.grid is not None:
                maps[f"rate_{len(summary['results'])}"] = ok.mean(axis=1).reshape(len(sw.grid[0]), len(sw.grid[1]))
            entry = {"variant": variant, "learner": learner, "areas_percent": areas(ok.mean(axis=1)),
                     "mean_trials_to_success": float(res["trials"][ok.ravel()].mean()) if ok.any() else None,
                     "total_steps": int(res["steps"].sum()), "wall_time_s": round(time.monotonic() - t0, 1)}
            summary["results"].append(entry)
    table = pa.table(cols)
    tmp = os.path.join(out, "runs.parquet.tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, os.path.join(out, "runs.parquet"))
    if sw.grid is not None:
        # Fig. 6-style success-rate maps (theta rows, x columns), rate_K for summary["results"][K].
        atomic_save(os.path.join(out, "maps.npz"), theta_deg=sw.grid[0], x_m=sw.grid[1], **maps)
    atomic_json(os.path.join(out, "summary.json"), summary)
    return summary
