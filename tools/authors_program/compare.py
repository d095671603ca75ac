"""The authors' cart-pole program against the package's `authors_code` preset, condition by condition.

    python tools/authors_program/compare.py [--conditions 10] [--draw-seed 2026 ...] [--program-seeds 5]
        [--runs 25] [--out docs/results/authors_program] [--learners combined actor_critic ico]
        [--program-draw sum12|normal] [--set actor_critic.unit_draw=normal ...]

Build the program first (tools/authors_program/build.sh). Initial conditions are drawn at random
from the paper's 25 x 49 grid (theta -12..12 deg, x -2.4..2.4 m) with the draw seed. At each, every
learner runs in the program with seeds 1..S (its rand() and its own 50,000-step trials) and in the
package for R runs (run indices 0..R-1 of the preset's seed). Per condition and learner: the success
share in each and Fisher's exact test of their difference; the trials to success (all trials, both
50,000-step ones included, as the program counts them: ntrial + reset - 1) in each and the
Mann-Whitney U test. The p-values are corrected for the number of tests by Holm's method. Pooled:
the shares, and the medians of the trials to success. Writes summary.json and table.md, and keeps
every program run in program_runs.json (a rerun with more seeds runs only the new ones).
--program-draw normal runs the program's Box-Muller variant (build.sh's _normal binaries); --set
overrides a parameter of the preset (key=value, the value read as YAML).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, ROOT)
BINARIES = {"combined": "cart_pole_combination", "actor_critic": "cart_pole_acrl", "ico": "cart_pole_ico"}


def draw_conditions(n, seed):
    """n distinct points of the 25 x 49 grid, drawn with `seed`: (x [m], theta [deg])."""
    rng = np.random.default_rng(seed)
    cells = rng.choice(25 * 49, size=n, replace=False)
    thetas, xs = np.linspace(-12.0, 12.0, 25), np.linspace(-2.4, 2.4, 49)
    return [(round(float(xs[c % 49]), 1), float(thetas[c // 49])) for c in cells]


def run_program(binary, x, theta, seed):
    """One run of the program: (success, trials, bases). It writes three data files a step into its
    working folder: they go to /dev/null."""
    with tempfile.TemporaryDirectory() as d:
        for f in ("save_data.dat", "save_data2.dat", "save_dataico.dat"):
            os.symlink(os.devnull, os.path.join(d, f))
        r = subprocess.run([binary, repr(x), repr(theta), str(seed)], cwd=d, stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, text=True, timeout=3600)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("result ")]
    if r.returncode != 0 or not line:
        raise RuntimeError(f"{binary} {x} {theta} {seed}: exit {r.returncode}: {r.stderr[-500:]}")
    f = dict(kv.split("=", 1) for kv in line[-1].split()[1:])
    ntrial, reset = int(f["ntrial"]), int(f["reset"])
    success = reset >= 2
    return success, (ntrial + reset - 1) if success else None, int(f["nbasis"])


def run_package(cfg, learner, x, theta, runs):
    from dual_learner.tasks.cartpole.batch import run_batch
    from dual_learner.tasks.cartpole.experiments import learner_cfg
    from dual_learner.tasks.common import SUCCESS
    r = run_batch(learner_cfg(cfg, learner), [(x, theta)] * runs, np.arange(runs), progress=False)
    ok = r["status"] == SUCCESS
    return [bool(o) for o in ok], [int(t) if o else None for t, o in zip(r["trials"], ok)], r["bases"].tolist()


def holm(p):
    """Holm's step-down correction of the p-values p (None: no test)."""
    idx = [i for i, v in enumerate(p) if v is not None]
    order = sorted(idx, key=lambda i: p[i])
    m = len(order)
    out, running = list(p), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        out[i] = running
    return out


def median(v):
    v = [t for t in v if t is not None]
    return float(np.median(v)) if v else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--conditions", type=int, default=10)
    ap.add_argument("--draw-seed", type=int, nargs="+", default=[2026],
                    help="--conditions drawn with each seed in turn (a condition drawn twice counts once)")
    ap.add_argument("--program-seeds", type=int, default=5)
    ap.add_argument("--runs", type=int, default=25)
    ap.add_argument("--learners", nargs="+", default=list(BINARIES), choices=list(BINARIES))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="program runs at once")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "results", "authors_program"))
    ap.add_argument("--preset", default="authors_code")
    ap.add_argument("--program-draw", choices=("sum12", "normal"), default="sum12",
                    help="the program's unit draw: its own sum of twelve uniforms, or Box-Muller")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a parameter of the preset overridden (e.g. actor_critic.unit_draw=normal)")
    args = ap.parse_args()
    from scipy.stats import fisher_exact, mannwhitneyu

    from dual_learner import config
    from dual_learner.cli import preset_paths
    from dual_learner.io import atomic_json, atomic_write_text
    from dual_learner.provenance import now, provenance
    build = os.path.join(HERE, "build")
    suffix = "_normal" if args.program_draw == "normal" else ""
    binaries = {ln: b + suffix for ln, b in BINARIES.items()}
    missing = [b for b in binaries.values() if not os.access(os.path.join(build, b), os.X_OK)]
    if missing:
        sys.exit(f"compare.py: {', '.join(missing)} not built: run tools/authors_program/build.sh first")
    cfg = config.load(preset_paths(args.preset))
    if args.set:
        import yaml
        try:
            cfg = cfg.with_overrides({k: yaml.safe_load(v) for k, _, v in (a.partition("=") for a in args.set)})
        except (config.ConfigError, ValueError) as exc:
            sys.exit(f"compare.py: --set: {exc}")
    started, t0 = now(), time.monotonic()
    conds = []
    for seed in args.draw_seed:
        conds += [c for c in draw_conditions(args.conditions, seed) if c not in conds]
    jobs = [(c, ln, s) for c in conds for ln in args.learners for s in range(1, args.program_seeds + 1)]
    # Every program run is kept as it ends (a run is a pure function of its binary, condition and
    # seed), so that an interrupted comparison, or another with more seeds, runs only the rest.
    os.makedirs(args.out, exist_ok=True)
    kept_path = os.path.join(args.out, "program_runs.json")
    kept = {}
    if os.path.exists(kept_path):
        with open(kept_path) as f:
            kept = json.load(f)

    def key(job):
        (x, th), ln, s = job
        return f"{binaries[ln]} {x!r} {th!r} {s}"
    done = {job: tuple(kept[key(job)]) for job in jobs if key(job) in kept}
    todo = [job for job in jobs if job not in done]
    print(f"program runs: {len(done)} of {len(jobs)} kept in {kept_path}", file=sys.stderr)

    def one(job):
        (x, th), ln, s = job
        return job, run_program(os.path.join(build, binaries[ln]), x, th, s)
    with ThreadPoolExecutor(args.jobs) as ex:
        for k, (job, res) in enumerate(ex.map(one, todo), 1):
            done[job] = kept[key(job)] = res
            if k % 10 == 0 or k == len(todo):
                atomic_json(kept_path, kept)
            print(f"\rprogram runs {k}/{len(todo)}, {time.monotonic() - t0:.0f} s", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    program_s = time.monotonic() - t0
    rows = []
    for x, th in conds:
        for ln in args.learners:
            prog = [done[((x, th), ln, s)] for s in range(1, args.program_seeds + 1)]
            p_ok, p_tr, p_nb = [r[0] for r in prog], [r[1] for r in prog], [r[2] for r in prog]
            k_ok, k_tr, k_nb = run_package(cfg, ln, x, th, args.runs)
            a, b = sum(p_ok), sum(k_ok)
            fisher = fisher_exact([[a, len(p_ok) - a], [b, len(k_ok) - b]])[1]
            pt, kt = [t for t in p_tr if t is not None], [t for t in k_tr if t is not None]
            mw = mannwhitneyu(pt, kt, alternative="two-sided").pvalue if len(pt) >= 2 and len(kt) >= 2 else None
            rows.append({"x_m": x, "theta_deg": th, "learner": ln,
                         "program": {"success": a, "runs": len(p_ok), "median_trials": median(p_tr),
                                     "trials": p_tr, "bases_median": median(p_nb)},
                         "package": {"success": b, "runs": len(k_ok), "median_trials": median(k_tr),
                                     "trials": k_tr, "bases_median": median(k_nb)},
                         "p_share": float(fisher), "p_trials": None if mw is None else float(mw)})
            print(f"({x:+.1f} m, {th:+.0f} deg) {ln:12s} program {a}/{len(p_ok)} {median(p_tr)}  package "
                  f"{b}/{len(k_ok)} {median(k_tr)}", file=sys.stderr, flush=True)
    ps = [r[k] for r in rows for k in ("p_share", "p_trials")]
    adj = holm(ps)
    for i, r in enumerate(rows):
        r["p_share_holm"], r["p_trials_holm"] = adj[2 * i], adj[2 * i + 1]
    pooled = {}
    for ln in args.learners:
        sel = [r for r in rows if r["learner"] == ln]
        pt = [t for r in sel for t in r["program"]["trials"] if t is not None]
        kt = [t for r in sel for t in r["package"]["trials"] if t is not None]
        pa, pn = sum(r["program"]["success"] for r in sel), sum(r["program"]["runs"] for r in sel)
        ka, kn = sum(r["package"]["success"] for r in sel), sum(r["package"]["runs"] for r in sel)
        pm, km = median(pt), median(kt)
        pooled[ln] = {"program_share": pa / pn, "package_share": ka / kn, "program_runs": pn, "package_runs": kn,
                      "program_median_trials": pm, "package_median_trials": km,
                      "median_ratio": None if not pm or km is None else km / pm,
                      "p_share": float(fisher_exact([[pa, pn - pa], [ka, kn - ka]])[1]),
                      "p_trials": (float(mannwhitneyu(pt, kt, alternative="two-sided").pvalue)
                                   if len(pt) >= 2 and len(kt) >= 2 else None)}
    significant = [r for r in rows if (r["p_share_holm"] or 1) < 0.05 or (r["p_trials_holm"] or 1) < 0.05]
    draw_seed = args.draw_seed[0] if len(args.draw_seed) == 1 else args.draw_seed
    summary = {"conditions": conds, "draw_seed": draw_seed, "program_seeds": args.program_seeds,
               "package_runs": args.runs, "preset": args.preset, "overrides": args.set,
               "program_draw": args.program_draw, "rows": rows, "pooled": pooled,
               "significant_after_holm": len(significant), "tests": sum(p is not None for p in ps),
               "program_wall_s": round(program_s, 1), "wall_s": round(time.monotonic() - t0, 1)}
    summary["provenance"] = provenance(cfg, started, argv=sys.argv[1:])
    os.makedirs(args.out, exist_ok=True)
    atomic_json(os.path.join(args.out, "summary.json"), summary)
    atomic_write_text(os.path.join(args.out, "table.md"), table(summary))
    print(table(summary))


def _t(v):
    return "-" if v is None else f"{v:.0f}"


def _p(v):
    return "-" if v is None else f"{v:.2f}"


def table(s):
    from dual_learner.plots import TITLES
    draw = "" if s.get("program_draw", "sum12") == "sum12" else ", its unit draw Box-Muller"
    over = "".join(f", `{o}`" for o in s.get("overrides", []))
    lines = [f"Program{draw}: {s['program_seeds']} seeds a condition; package (`{s['preset']}`{over}): "
             f"{s['package_runs']} runs. "
             "Trials to success: median over the successful runs. p: Fisher's exact test (success) and the "
             f"Mann-Whitney U test (trials), Holm-corrected over the {s['tests']} tests.", "",
             "| condition (x, θ) | learner | program: success, median trials | package: success, median trials "
             "| p success | p trials |", "|---|---|---|---|---|---|"]
    for r in s["rows"]:
        p, k = r["program"], r["package"]
        lines.append(f"| ({r['x_m']:+.1f} m, {r['theta_deg']:+.0f}°) | {TITLES[r['learner']]} | {p['success']}/{p['runs']}, "
                     f"{_t(p['median_trials'])} | {k['success']}/{k['runs']}, {_t(k['median_trials'])} | "
                     f"{_p(r['p_share_holm'])} | {_p(r['p_trials_holm'])} |")
    lines += ["", "| learner | program: success, median trials | package: success, median trials | package / program "
              "median | p success | p trials |", "|---|---|---|---|---|---|"]
    for ln, q in s["pooled"].items():
        ratio = "-" if q["median_ratio"] is None else f"{q['median_ratio']:.2f}"
        lines.append(f"| {TITLES[ln]} | {100 * q['program_share']:.0f} % of {q['program_runs']}, "
                     f"{_t(q['program_median_trials'])} | {100 * q['package_share']:.0f} % of {q['package_runs']}, "
                     f"{_t(q['package_median_trials'])} | {ratio} | {_p(q['p_share'])} | {_p(q['p_trials'])} |")
    lines += ["", f"Conditions that differ significantly after Holm's correction: {s['significant_after_holm']}."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
