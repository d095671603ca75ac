"""`dual-learner sweep SWEEP.yaml --out DIR`: learning runs over named variants and the Cartesian
product of any parameters' values, one row per run in a Parquet table.

A sweep file names its base experiment (a preset or a file, or a list of them, overlaid in
order), the variants it runs (named sets of overrides, one at a time, and/or `vary`: every
combination of the values listed; every name and value checked against the schema before
anything runs), the learners, for the cart-pole the initial conditions (a grid like Fig. 6's, or
a list of points), and the runs per point:

    base: paper
    variants:                        # optional; each is combined with every `vary` combination
      - {label: the preset}
      - {label: mu = 0.5, set: {ico_learner.mu: 0.5}}
    vary:
      actor_critic.alpha: [0.1, 0.5]
    learners: [combined, actor_critic]
    inits: {grid: [13, 25]}          # or {points: [[1.0, -1.0], [-1.8, -5.0]]}  (x in m, theta in deg)
    runs: 5

What a task's sweep takes and how it is summarised is the task's (its experiments module's SWEEP,
a SweepSummary): the cart-pole's runs start at `inits`; a robot base (/**.task robot), or a task
without a SWEEP, takes no `inits`: its runs start as its file says, `runs` per learner, as in
Fig. 14. Every (variant, learner) runs on the batch engine at once, one pool for
all, with its chunks kept under DIR/chunks, so that rerunning the same command resumes.
"""
import itertools
import json
import os
import time

import numpy as np
import yaml

from . import config as config_mod
from . import tasks
from .config import ConfigError
from .engine.jobs import LAST_SWEEP, atomic_json, atomic_save, atomic_write_text, run_jobs
from .tasks.common import STATUS_NAMES, SweepSummary

KEYS = ("base", "variants", "vary", "learners", "inits", "runs")


class Sweep:
    """A checked sweep: the base config, its task, the variants ((label, overrides, varied values)),
    the varied names, learners, inits (cart-pole), grid axes (or None) and runs per point."""

    def __init__(self, base, task, names, variants, learners, inits, grid, runs, source):
        self.base, self.task, self.names, self.variants = base, task, names, variants
        self.learners, self.inits, self.grid, self.runs, self.source = learners, inits, grid, runs, source
        # Every learning run's start (cart-pole): each point `runs` times, as the rows list them.
        self.run_inits = None if inits is None else np.repeat(inits, runs, axis=0)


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


def _fmt(v):
    return json.dumps(v) if isinstance(v, (list, dict)) else str(v)


def from_dict(doc, source, preset_paths):
    from .tasks.common import LEARNERS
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
        files += [f for f in preset_paths(rel if os.path.exists(rel) else b)
                  if not any(os.path.samefile(f, g) for g in files)]  # two overlays on one base
    cfg = config_mod.load(files)
    task = cfg["mixer"]["task"]

    named = doc.get("variants", [{"label": "base"}])
    if not isinstance(named, list) or not named:
        _fail(source, "variants: a non-empty list of {label: ..., set: {section.name: value}}")
    labels = []
    for v in named:
        if not (isinstance(v, dict) and isinstance(v.get("label"), str) and set(v) <= {"label", "set"}
                and isinstance(v.get("set", {}), dict)):
            _fail(source, "variants: each is {label: TEXT, set: {section.name: value, ...}}")
        labels.append(v["label"])
    if len(set(labels)) != len(labels):
        _fail(source, f"variants: the label {next(lb for lb in labels if labels.count(lb) > 1)!r} is used twice")
    vary = doc.get("vary") or {}
    if not isinstance(vary, dict):
        _fail(source, "vary: a mapping of section.name: [values]")
    for name, values in vary.items():
        if not isinstance(values, list) or not values:
            _fail(source, f"vary: {name}: a non-empty list of values")
    names = list(vary)
    variants = []
    for v in named:
        for combo in itertools.product(*(vary[n] for n in names)):
            varied = dict(zip(names, combo))
            over = {**v.get("set", {}), **varied}
            label = ", ".join([v["label"]] * (len(named) > 1 or not names) +
                              [f"{n} = {_fmt(x)}" for n, x in varied.items()])
            try:
                cfg.with_overrides(over)  # the schema's check of each name and value, and the cross-checks
            except ConfigError as exc:
                reason = str(exc).removeprefix("override ")
                bad = next((k for k in over if reason.startswith(k + ":")), None)
                where = (f"vary: {reason}" if bad in varied else
                         f"variants: {v['label']!r}: {reason}" if bad is not None else
                         f"{'variant ' + repr(v['label']) if v.get('set') else 'vary'}: {reason}")
                _fail(source, where)
            variants.append((label, over, varied))
    learners = doc.get("learners", list(LEARNERS))
    if not isinstance(learners, list) or not learners or any(ln not in LEARNERS for ln in learners):
        _fail(source, f"learners: a list of {', '.join(LEARNERS)}")
    runs = doc.get("runs", tasks.get(task).runs)
    if not isinstance(runs, int) or isinstance(runs, bool) or runs < 1:
        _fail(source, "runs: a count of at least 1")
    summ = summary_of(task)
    if not summ.inits:
        if "inits" in doc:
            _fail(source, f"inits: the {task} task's runs start where its file says")
        return Sweep(cfg, task, names, variants, list(learners), None, None, runs, source)
    pts, grid = summ.parse_inits(doc.get("inits", summ.default_inits), source)
    return Sweep(cfg, task, names, variants, list(learners), pts, grid, runs, source)


def summary_of(task):
    """The task's SweepSummary (tasks.common; its experiments module's SWEEP, or the default)."""
    return getattr(tasks.get(task).load("experiments"), "SWEEP", None) or SweepSummary()


def _jobs(sw, out):
    from .tasks.common import learner_cfg
    task = tasks.get(sw.task)
    chunk_dir = os.path.join(out, "chunks")
    jobs = []
    runs = np.arange(sw.runs if sw.run_inits is None else len(sw.run_inits))
    for i, (_, over, _) in enumerate(sw.variants):
        cfg = sw.base.with_overrides(over)
        for learner in sw.learners:
            jobs.append(task.load("batch").sweep_job(learner_cfg(cfg, learner), sw.run_inits, runs, chunk=task.chunk,
                                                     label=f"sweep {i + 1} {learner}", chunk_dir=chunk_dir))
    return jobs


def run(sw, out, threads=None):
    """Run every (variant, learner) on one pool; write DIR/runs.parquet (one row per learning
    run), DIR/summary.json, DIR/table.md, DIR/sweep.png and, for a grid, DIR/maps.npz.
    Returns the summary."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from .provenance import now, provenance, write_params
    summ = summary_of(sw.task)
    os.makedirs(out, exist_ok=True)
    started, t0 = now(), time.monotonic()
    done = run_jobs(_jobs(sw, out), threads, label="sweep")
    core_s, resumed = LAST_SWEEP["job_busy_s"], LAST_SWEEP["resumed_runs"]
    weights = tasks.get(sw.task).weights
    cols = {k: [] for k in ["variant", "overrides", *sw.names, "learner", *summ.head_cols, "run", "status",
                            "trials", "steps", *summ.tail_cols, *weights]}
    cols.update({"zeta_ico": [], "zeta_rl": []})
    summary = {"source": sw.source, "task": sw.task, "varied": sw.names, "runs_per_point": sw.runs,
               "points": None if sw.inits is None else len(sw.inits), "results": []}
    maps = {}
    for k, res in enumerate(done):
        (label, over, varied), learner = sw.variants[k // len(sw.learners)], sw.learners[k % len(sw.learners)]
        n = len(res["status"])
        cols["variant"] += [label] * n
        cols["overrides"] += [json.dumps(over, sort_keys=True)] * n
        for name in sw.names:
            cols[name] += [varied[name]] * n
        cols["learner"] += [learner] * n
        entry = {"variant": label, "overrides": over, "learner": learner}
        summ.rows(sw, res, cols)
        rate_map = summ.entry(sw, res, entry)
        if rate_map is not None:
            maps[f"rate_{k}"] = rate_map
        cols["status"] += [STATUS_NAMES[int(s)] for s in res["status"]]
        cols["trials"] += res["trials"].tolist()
        cols["steps"] += res["steps"].tolist()
        for j, w in enumerate(weights):
            cols[w] += res["weights"][:, j].tolist()
        cols["zeta_ico"] += res["zetas"][:, 0].tolist()
        cols["zeta_rl"] += res["zetas"][:, 1].tolist()
        entry["mean_zeta"] = res["zetas"].mean(axis=0).tolist()  # the combination's final output weights
        entry.update(total_steps=int(res["steps"].sum()), core_s=round(core_s[k], 1))
        summary["results"].append(entry)
    summary["wall_time_s"] = round(time.monotonic() - t0, 1)
    summary["resumed_runs"] = resumed  # read from kept chunks, not run: the wall time leaves them out
    summary["provenance"] = provenance(sw.base, started, sweep_file=os.path.abspath(sw.source),
                                       core_s=round(sum(core_s), 1))
    write_params(sw.base, out)
    tmp = os.path.join(out, "runs.parquet.tmp")
    tab = pa.table(cols)
    pq.write_table(tab.replace_schema_metadata({"dual_learner.provenance": json.dumps(summary["provenance"])}), tmp)
    os.replace(tmp, os.path.join(out, "runs.parquet"))
    if sw.grid is not None:
        # Fig. 6-style success-rate maps (theta rows, x columns), rate_K for summary["results"][K].
        atomic_save(os.path.join(out, "maps.npz"), theta_deg=sw.grid[0], x_m=sw.grid[1], **maps)
    atomic_write_text(os.path.join(out, "table.md"), table(sw, summary))
    from .plots import plot_sweep, plot_sweep_curves
    plot_sweep(sw, summary, maps, os.path.join(out, "sweep.png"), summ)
    if sw.grid is None:
        plot_sweep_curves(sw, done, os.path.join(out, "curves.png"), summ)
    atomic_json(os.path.join(out, "summary.json"), summary)
    return summary


def table(sw, summary):
    """A Markdown table, a row per variant and a column (or two) per learner."""
    summ = summary_of(sw.task)
    res = summary["results"]
    L = len(sw.learners)
    head = summ.head(sw)
    adaptive = any(over.get("/**.combination") == "adaptive" for _, over, _ in sw.variants)
    if adaptive:
        head.append("final ζ_ICO, ζ_RL (mean)")
    lines = ["| variant | " + " | ".join(head) + " |", "|---" * (len(head) + 1) + "|"]
    for i in range(len(sw.variants)):
        row = res[i * L:(i + 1) * L]
        cells = summ.cells(sw, row)
        if adaptive:
            cells.append(" / ".join(f"{r['mean_zeta'][0]:.2f}, {r['mean_zeta'][1]:.2f}" for r in row))
        lines.append(f"| {row[0]['variant']} | " + " | ".join(cells) + " |")
    where = "" if sw.inits is None else (f" over {len(sw.grid[0])} θ × {len(sw.grid[1])} x" if sw.grid is not None
                                         else f" at {len(sw.inits)} points")
    lines.append("")
    kept = f" ({summary['resumed_runs']} runs resumed from kept chunks)" if summary.get("resumed_runs") else ""
    lines.append(f"{sw.runs} runs per learner and variant{where}; {summary['wall_time_s']:.0f} s{kept}.")
    return "\n".join(lines) + "\n"
