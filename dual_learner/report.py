"""The reproduction report made from results folders: per experiment, the paper's numbers and
statements (dual_learner/data/paper_values.yaml, each with where in the paper it stands), ours, the
difference and a verdict against the stated tolerance; the figures; the exact command that made
them. report.md links the figures; report.html holds them (opens offline, references nothing)."""
import base64
import glob
import html
import json
import os
import re
import statistics

import yaml

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "paper_values.yaml")
REPRODUCED, NOT_REPRODUCED, NOT_COMPARABLE = "reproduced", "not reproduced", "not comparable"
# A tested claim whose difference the data do not show either way (a tie at this number of runs).
NOT_SHOWN = "not shown at this scale"
VERDICTS = (REPRODUCED, NOT_REPRODUCED, NOT_SHOWN, NOT_COMPARABLE)
# The level of the tested claims' verdicts, held over each figure's tests together (Holm).
LEVEL = 0.05
HEADS = ("the paper says", "ours", "the paper's value", "difference or test", "verdict")
NAMES_OF = {"combined": "combined", "actor_critic": "actor-critic", "ico": "ICO"}


def claims():
    with open(DATA) as f:
        return yaml.safe_load(f)


def get(doc, path):
    """The value at a dotted path (list entries by their index), or None where it is missing."""
    for part in str(path).split("."):
        if isinstance(doc, list) and part.isdigit() and int(part) < len(doc):
            doc = doc[int(part)]
        elif isinstance(doc, dict) and part in doc:
            doc = doc[part]
        else:
            return None
    return doc


def label(path):
    """Whose number a path holds: the learner (learners.<name>.) or the controller, else ''."""
    parts = str(path).split(".")
    for key in ("learners", "controllers"):
        if key in parts and parts.index(key) + 1 < len(parts):
            name = parts[parts.index(key) + 1]
            return NAMES_OF.get(name, name)
    return ""


def _labelled(paths, vals, sep):
    return sep.join(f"{label(p)} {v:.3g}".strip() if v is not None else f"{label(p)} -".strip()
                    for p, v in zip(paths, vals))


def pair_tests(claim, summary):
    """A tested order's pairs, each (p, in the claimed direction): a claim with `test` compares
    the runs behind each two neighbouring values of `paths`: `shares` with Fisher's exact test
    of their success shares, `trials` with the Mann-Whitney test of their successful runs' trials
    (`samples`: the per-run trials, None for a run without success). None where a sample is missing."""
    from . import stats
    vals = [get(summary, p) for p in claim["paths"]]
    if claim["test"] == "points":  # Fig. 6: the grid's points that each percentage counts
        g = summary.get("grid") or {}
        n = len(g.get("theta_deg", [])) * len(g.get("x_m", []))
        samples = [None if v is None or not n else [1] * round(v / 100 * n) + [None] * (n - round(v / 100 * n))
                   for v in vals]
    else:
        samples = [get(summary, p) for p in claim["samples"]]
    if any(s is None for s in samples) or any(v is None for v in vals):
        return None
    up = claim.get("direction", "decreasing") == "increasing"
    out = []
    for i in range(len(vals) - 1):
        a, b = samples[i], samples[i + 1]
        if claim["test"] in ("shares", "points"):
            ka, kb = sum(x is not None for x in a), sum(x is not None for x in b)
            p = stats.fisher_exact(ka, len(a), kb, len(b))
        else:
            ta, tb = [x for x in a if x is not None], [x for x in b if x is not None]
            p = stats.mann_whitney(ta, tb)[1] if ta and tb else None
            p = 1.0 if p is None else p
        right = vals[i] < vals[i + 1] if up else vals[i] > vals[i + 1]
        if right and claim.get("margin"):  # "far fewer": the larger at least margin times the smaller
            lo, hi = sorted((vals[i], vals[i + 1]))
            right = "short" if hi < claim["margin"] * lo else True
        out.append((p, right))
    return out


def verdict(claim, summary, tests=None):
    """(ours as text, the paper's as text, the difference or the tests as text, the verdict) of one
    claim. tests: a tested claim's pairs [(p Holm-adjusted, in the claimed direction)]."""
    kind = claim.get("kind", "number")
    if kind == "number":
        ours = get(summary, claim["path"])
        if ours is None:
            return "-", f"{claim['paper']}", "-", NOT_COMPARABLE
        d = ours - claim["paper"]
        ok = abs(d) <= claim["tolerance"]
        return f"{ours:.3g}", f"{claim['paper']} ± {claim['tolerance']}", f"{d:+.3g}", REPRODUCED if ok else NOT_REPRODUCED
    if kind in ("below", "above"):
        ours, sign = get(summary, claim["path"]), "<" if kind == "below" else ">"
        if ours is None:
            return "-", f"{sign} {claim['paper']}", "-", NOT_COMPARABLE
        ok = ours < claim["paper"] if kind == "below" else ours > claim["paper"]
        return f"{ours:.3g}", f"{sign} {claim['paper']}", f"{ours - claim['paper']:+.3g}", (
            REPRODUCED if ok else NOT_REPRODUCED)
    if kind == "order":
        up = claim.get("direction", "decreasing") == "increasing"
        said = ("in increasing order" if up else "in decreasing order") + (
            f", each at least {claim['margin']:g} × the {'one before' if up else 'next'}" if claim.get("margin") else "")
        vals = [get(summary, p) for p in claim["paths"]]
        if any(v is None for v in vals):
            return _labelled(claim["paths"], vals, ", "), said, "-", NOT_COMPARABLE
        sign = " < " if up else " > "
        if "test" not in claim:
            ok = all((a < b) if up else (a > b) for a, b in zip(vals[:-1], vals[1:]))
            return _labelled(claim["paths"], vals, sign if ok else ", "), said, "-", REPRODUCED if ok else NOT_REPRODUCED
        if tests is None:
            return _labelled(claim["paths"], vals, ", "), said, "-", NOT_COMPARABLE
        test = "Mann–Whitney" if claim["test"] == "trials" else "Fisher"
        ps = ", ".join(f"p = {p:.2g}" for p, _ in tests)
        sig = [p < LEVEL for p, _ in tests]
        if any(s and r is False for s, (_, r) in zip(sig, tests)):
            v = NOT_REPRODUCED  # a difference shown, the other way
        elif all(s and r is True for s, (_, r) in zip(sig, tests)):
            v = REPRODUCED
        elif all(s for s in sig) and all(r for _, r in tests):
            v = NOT_REPRODUCED  # shown, but short of the margin
        else:
            v = NOT_SHOWN
        ok = all(r for _, r in tests)  # in the order claimed (short of a margin or not)
        return (_labelled(claim["paths"], vals, sign if ok else ", "), said,
                f"{test}, {ps} (Holm over the figure, level {LEVEL:g})", v)
    if kind == "holds":
        if "expect" in claim:
            got = {p: get(summary, p) for p in claim["expect"]}
            if any(v is None for v in got.values()):
                return "-", "as stated", "-", NOT_COMPARABLE
            ok = all(got[p] == v for p, v in claim["expect"].items())
            return ", ".join(f"{v}" for v in got.values()), ", ".join(f"{v}" for v in claim["expect"].values()), "-", \
                REPRODUCED if ok else NOT_REPRODUCED
        vals = [get(summary, p) for p in claim["paths"]]
        if any(v is None for v in vals):
            return "-", f">= {claim['at_least']} each", "-", NOT_COMPARABLE
        ok = all(v >= claim["at_least"] for v in vals)
        return _labelled(claim["paths"], vals, ", "), f">= {claim['at_least']} each", "-", REPRODUCED if ok else NOT_REPRODUCED
    raise ValueError(f"{claim['id']}: unknown kind {kind!r}")


def experiment_rows(name, summary, base=None):
    """The claims of an experiment (a results folder named after it, or `base`, e.g. fig7_authors_code
    checked as fig7). The tested claims' p-values are adjusted together (Holm) over the experiment."""
    kind = base or name
    mine = [c for c in claims() if c["experiment"] == kind]
    tests = {c["id"]: pair_tests(c, summary) for c in mine if "test" in c}
    flat = [(cid, i, p) for cid, t in tests.items() if t for i, (p, _) in enumerate(t)]
    from .stats import holm
    adjusted = holm([p for *_, p in flat])
    for (cid, i, _), q in zip(flat, adjusted):
        tests[cid][i] = (q, tests[cid][i][1])
    return [(c, *verdict(c, summary, tests.get(c["id"]))) for c in mine]


def _summary(folder):
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        doc = json.load(f)
    # fig15's folder holds the sections fig15 and fig17_20.
    return doc


def _figures(folder):
    return sorted(glob.glob(os.path.join(folder, "*.png")))


def _runs_of(summary):
    """How many runs an experiment's numbers rest on, in words ('' where it has no runs count)."""
    g = summary.get("grid")
    if isinstance(g, dict) and "runs" in g:
        return f"{len(g['theta_deg'])} × {len(g['x_m'])} starts × {g['runs']} runs"
    runs = summary.get("runs")
    if isinstance(runs, int):
        return f"{runs} runs" + (" a start" if "points" in summary else " a learner" if "learners" in summary else "")
    return ""


def generate(out, experiments, scale=None):
    """report.md and report.html in `out` from the folders out/<name> of experiments [(name, title,
    base kind)]; scale: the `paper --scale` they ran at. Returns the rows [(experiment, claim id,
    ours, paper, difference, verdict)]."""
    rows, md, body = [], [], []
    md += ["# dual_learner: the reproduction, generated", "",
           "Each row is one number or statement of the paper (with where it stands), ours from the folder's "
           "summary.json (each number named by its learner), and a verdict: a number against the tolerance "
           "given; an ordering or a \"fewer\" that rests on runs by the test in its row (Fisher's exact test for "
           f"success shares, Mann–Whitney for trials, Holm-adjusted over the figure's tests, level {LEVEL:g}): "
           f"**{REPRODUCED}** when the data show it, **{NOT_REPRODUCED}** when they show the opposite (or less "
           f"than a stated margin), **{NOT_SHOWN}** when they cannot decide. The rule of each claim is in "
           "dual_learner/data/paper_values.yaml; a docs/NAME.md named in a row is that file of the dual_learner "
           "repository (this page links nothing outside itself). Generated by "
           "`dual-learner paper` (dual_learner/report.py) from the results in this folder.", ""]
    counts = dict.fromkeys(VERDICTS, 0)
    runs = []
    for name, title, base in experiments:
        folder = os.path.join(out, name)
        summary = _summary(folder)
        md += [f"## {title}", ""]
        body.append(f"<h2>{html.escape(title)}</h2>")
        if summary is None:
            md += ["Not run.", ""]
            body.append("<p>Not run.</p>")
            continue
        prov = summary.get("provenance", {})
        cmd = prov.get("command", "")
        n = _runs_of(summary)
        if n:
            runs.append(f"{name} {n}")
        md += [f"Command: `{cmd}`" + (f" ({n})" if n else ""), ""]
        body.append(f"<p>Command: <code>{html.escape(cmd)}</code>{html.escape(f' ({n})' if n else '')}</p>")
        exp_rows = experiment_rows(name, summary, base)
        if exp_rows:
            md += ["| " + " | ".join(HEADS) + " |", "|---|---|---|---|---|"]
            body.append("<table><tr>" + "".join(f"<th>{h}</th>" for h in HEADS) + "</tr>")
            for c, ours, paper, diff, v in exp_rows:
                counts[v] += 1
                unit = f" {c['unit']}" if c.get("unit") else ""
                rows.append((name, c["id"], ours, paper, diff, v))
                md.append(f"| {c['where']} | {ours}{unit} | {paper} | {diff} | **{v}** |")
                body.append(f"<tr class='{v.replace(' ', '-')}'><td>{html.escape(c['where'])}</td><td>"
                            f"{html.escape(ours + unit)}</td><td>{html.escape(paper)}</td><td>{html.escape(diff)}</td>"
                            f"<td><b>{v}</b></td></tr>")
            md.append("")
            body.append("</table>")
        for png in _figures(folder):
            rel = os.path.relpath(png, out)
            md += [f"![{name}]({rel})", ""]
            with open(png, "rb") as f:
                data = base64.b64encode(f.read()).decode()
            body.append(f"<p><img alt='{html.escape(rel)}' src='data:image/png;base64,{data}'></p>")
    head = headline(counts, scale, runs)
    md.insert(4, head)
    md.insert(5, "")
    from .io import atomic_write_text
    atomic_write_text(os.path.join(out, "report.md"), "\n".join(md) + "\n")
    style = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
             "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:4px 8px;"
             "vertical-align:top}tr.reproduced td:last-child{background:#dfd}tr.not-reproduced td:last-child"
             "{background:#fdd}tr.not-comparable td:last-child{background:#eee}"
             "tr.not-shown-at-this-scale td:last-child{background:#ffd}img{max-width:100%}")
    page = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>dual_learner: the reproduction</title>"
            f"<style>{style}</style></head><body><h1>dual_learner: the reproduction, generated</h1>"
            f"<p>{html.escape(head)}</p>{''.join(body)}</body></html>\n")
    atomic_write_text(os.path.join(out, "report.html"), page)
    return rows


def headline(counts, scale, runs):
    """The report's first line: the scale and run counts the verdicts rest on, then their counts."""
    at = {"quick": "Scale quick: reduced grids and run counts, so an ordering the runs cannot decide reads "
                   f"\"{NOT_SHOWN}\" and a number may miss its tolerance by sampling alone. ",
          "paper": "Scale paper: the paper's grids and run counts. "}.get(scale, f"Scale {scale}. " if scale else "")
    n = f"Runs: {'; '.join(runs)}. " if runs else ""
    return at + n + ", ".join(f"{counts[v]} {v}" for v in VERDICTS) + "."


# -- tables of docs/REPORT.md, made from the results they quote -----------------------------------
# A block `<!-- generated: KIND FOLDER[ FOLDER...] -->` ... `<!-- end generated -->` holds the table
# KIND made from the folders' summary.json (paths from the document's repository root).
# `dual-learner report --doc FILE` rewrites every block; `--check` lists the blocks that differ.
LEARNERS = ("combined", "actor_critic", "ico")
NAMES = {"combined": "combined", "actor_critic": "actor-critic", "ico": "ICO"}
BLOCK = re.compile(r"(<!-- generated: (?P<spec>[^>]*?) -->\n)(?P<body>.*?)(<!-- end generated -->)", re.S)


def _pct(v):
    return "-" if v is None else f"{100 * v:.0f} %"


def _num(v, fmt="{:.1f}"):
    return "-" if v is None else fmt.format(v)


def table_fig6(summaries):
    """Fig. 6's areas under the three counting rules, a row per learner and folder."""
    rows = ["| learner | grid × runs | mean rate | any | ≥ 50 % | paper | mean trials to success | diverged runs "
            "| kernel time |", "|---|---|---|---|---|---|---|---|---|"]
    for s in summaries:
        g = s["grid"]
        n = len(g["theta_deg"]) * len(g["x_m"]) * g["runs"]
        for name in LEARNERS:
            if name not in s["learners"]:
                continue
            L, a = s["learners"][name], s["learners"][name]["areas_percent"]
            core = L.get("core_s")
            rows.append(f"| {NAMES[name]} | {len(g['theta_deg'])} × {len(g['x_m'])} × {g['runs']} | "
                        f"{a['mean_rate']:.1f} % | {a['any_success']:.1f} % | {a['majority']:.1f} % | "
                        f"≈ {s['paper_areas_percent'][name]:.0f} % | {_num(L['mean_trials_to_success'])} | "
                        f"{L['diverged_runs']:,} of {n:,} | {_num(core, '{:.0f} s')} |")
    return rows


def table_fig7(summaries):
    """Fig. 7: success and trials to success at both starts."""
    rows = ["| start | learner | success | trials to success: mean; median | paper |", "|---|---|---|---|---|"]
    paper = {"a_noncritical": {"ico": "fastest", "combined": "second", "actor_critic": "slowest"},
             "b_critical": {"ico": "fails", "combined": "fewer trials than actor-critic", "actor_critic": ""}}
    for s in summaries:
        for key, p in s["points"].items():
            first = True
            for name in ("ico", "combined", "actor_critic"):
                L = p["learners"].get(name)
                if L is None:
                    continue
                t = [v for v in L.get("trials_to_success", []) if v is not None]
                med = statistics.median(t) if t else None
                start = f"({p['x_m']:.1f} m, {p['theta_deg']:.0f}°)".replace("-", "−") if first else ""
                first = False
                rows.append(f"| {start} | {NAMES[name]} | {_pct(L['success_rate'])} of {s['runs']} | "
                            f"{_num(L['mean_trials_to_success'])}; {_num(med)} | {paper.get(key, {}).get(name, '')} |")
    return rows


def table_double_pole(summaries):
    """The double pole (its fig6 and fig7 folders): per start (or the whole map) and learner, the
    success share with its binomial error and 95 % interval, the longest trial, and the combined
    learner against each lone one."""
    rows = ["| preset | starts | learner | runs | success ± se (95 % interval) | longest trial: median [quartiles], max | "
            "combined − this: success ± se; P(combined's longest trial longer) |", "|---|---|---|---|---|---|---|"]

    def deg(v):
        return f"{v:g}°".replace("-", "−")
    for s in summaries:
        if "points" in s:
            parts = [(f"(θ1, θ2) = ({deg(p['theta1_deg'])}, {deg(p['theta2_deg'])})", p["learners"], p.get("combined_versus", {}),
                      s["runs"]) for p in s["points"].values()]
        else:
            g = s["grid"]
            n = len(g["theta1_deg"])
            parts = [(f"map {n} × {n} over ±{g['theta1_deg'][-1]:g}°", s["learners"], s.get("combined_versus", {}),
                      n * n * g["runs"])]
        preset = s.get("provenance", {}).get("presets", "")
        for label, learners, vs, runs in parts:
            first = True
            for name in LEARNERS:
                L = learners.get(name)
                if L is None:
                    continue
                q = L["longest_trial_s"]
                lo, hi = L["success_ci95"]
                v = vs.get(name)
                cmp = ("" if v is None else f"{100 * v['success_difference']:+.0f} ± {100 * v['success_difference_se']:.0f} "
                       f"pp; {v['longer_trial_probability']:.2f}".replace("-", "−"))
                rows.append(f"| {preset if first else ''} | {label if first else ''} | {NAMES[name]} | {runs} | {_pct(L['success_rate'])} ± "
                            f"{_pct(L['success_rate_se'])} ({_pct(lo)}–{_pct(hi)}) | {q['median']:.2f} s "
                            f"[{q['q25']:.2f}, {q['q75']:.2f}], {q['max']:.2f} s | {cmp} |")
                first = False
    return rows


def table_fig14(summaries):
    """Fig. 14: success share with its binomial error and 95 % interval, learning trials to success
    (median and quartiles), the weight ratio at success."""
    rows = ["| learner | runs | success ± se (95 % interval) | learning trials to success: median [quartiles] | "
            "mean (sd) | ratio (ρ_G + w_G)/(ρ_B + w_B) at success: median [quartiles] |",
            "|---|---|---|---|---|---|"]
    for s in summaries:
        for name in LEARNERS:
            L = s["learners"].get(name)
            if L is None:
                continue
            se, ci = L.get("success_rate_se"), L.get("success_rate_ci95")
            err = "" if se is None else f" ± {100 * se:.1f}" + ("" if ci is None else
                                                                  f" ({100 * ci[0]:.0f}–{100 * ci[1]:.0f} %)")
            q = L.get("trials_to_success_quartiles") or [None] * 3
            r = L.get("weight_ratio") or {}
            rq = r.get("quartiles") or [None] * 3
            rows.append(f"| {NAMES[name]} | {s['runs']} | {_pct(L['success_rate'])}{err} | {_num(q[1], '{:g}')} "
                        f"[{_num(q[0], '{:g}')}, {_num(q[2], '{:g}')}] | {_num(L['mean_trials_to_success'])} "
                        f"({_num(L['sd_trials_to_success'])}) | {_num(r.get('median'), '{:.2f}')} "
                        f"[{_num(rq[0], '{:.2f}')}, {_num(rq[2], '{:.2f}')}] over {r.get('n', 0)} |")
    return rows


def table_orderings(summaries):
    """Fig. 14's pairs of learners: which differences are significant (two-sided, 0.05)."""
    rows = ["| pair | success difference ± se | p (shares) | median trials | p (trials, Mann–Whitney) |",
            "|---|---|---|---|---|"]
    for s in summaries:
        for pair, o in s.get("orderings", {}).items():
            a, b = pair.split(" vs ")
            m = o["median_trials"]
            star = lambda sig: " **(significant)**" if sig else ""  # noqa: E731
            pt = "-" if o["p_trials"] is None else f"{o['p_trials']:.3f}"
            rows.append(f"| {NAMES[a]} − {NAMES[b]} | {100 * o['share_difference']:+.1f} ± "
                        f"{100 * o['share_difference_se']:.1f} points | {o['p_share']:.3f}{star(o['share_significant'])}"
                        f" | {_num(m[0], '{:g}')} vs {_num(m[1], '{:g}')} | {pt}{star(o['trials_significant'])} |")
    return rows


def table_sweep(folders):
    """A sweep's own table.md, as the sweep wrote it."""
    out = []
    for f in folders:
        with open(os.path.join(f, "table.md")) as fh:
            out += [line for line in fh.read().strip().splitlines()]
    return out


def table_claims(folders):
    """The paper's claims checked against a `dual-learner paper` folder (its experiments' rows)."""
    from .paper_experiments import EXPERIMENTS
    rows = ["| experiment | " + " | ".join(HEADS) + " |", "|---|---|---|---|---|---|"]
    for root in folders:
        for name, (title, *_rest) in EXPERIMENTS.items():
            s = _summary(os.path.join(root, name))
            if s is None:
                continue
            for c, ours, paper, diff, v in experiment_rows(name, s, EXPERIMENTS[name][3]):
                unit = f" {c['unit']}" if c.get("unit") else ""
                rows.append(f"| {name} | {c['where']} | {ours}{unit} | {paper} | {diff} | **{v}** |")
    return rows


def table_bridge(folders):
    """Learning through the base bridge beside the lockstep engine (scripts/bench_bridge.py
    learning: a bridge_factor<F>.json per real-time factor). Each factor's row counts the runs that
    ended; the engine's row below it has the same runs (one row for factors that share them)."""
    rows = ["| run through | real-time factor | runs | success ± se | learning trials to success: median [quartiles] "
            "| late ticks | p (shares, Fisher) | p (trials, Mann–Whitney) |", "|---|---|---|---|---|---|---|---|"]

    def trials(q):
        return "-" if q is None else f"{q[1]:g} [{q[0]:g}, {q[2]:g}]"
    groups = {}  # the engine's row -> the bridge's rows beside it
    for folder in folders:
        found = sorted(glob.glob(os.path.join(folder, "bridge_factor*.json")))
        if not found:
            raise ValueError(f"generated block bridge: no bridge_factor*.json in {folder}")
        for path in found:
            with open(path) as f:
                r = json.load(f)
            b, e = r["bridge"], r["engine"]
            late = "-" if r.get("late_share") is None else f"{100 * r['late_share']:.1f} %"
            pt = "-" if r.get("p_trials") is None else f"{r['p_trials']:.2f}"
            unfinished = f" of {r['runs_asked']} ({r['unfinished']} not ended)" if r.get("unfinished") else ""
            engine = (f"| the engine (lockstep), the same runs | - | {r['runs']} | {100 * e['success']['share']:.0f} ± "
                      f"{100 * e['success']['se']:.0f} % | {trials(e['trials_to_success_quartiles'])} | - | | |")
            groups.setdefault(engine, []).append(
                f"| the bridge (free-running) | {r['real_time_factor']:g} | {r['runs']}{unfinished} | "
                f"{100 * b['success']['share']:.0f} ± {100 * b['success']['se']:.0f} % | "
                f"{trials(b['trials_to_success_quartiles'])} | {late} | {r['p_share']:.2f} | {pt} |")
    for engine, bridge in groups.items():
        rows += bridge + [engine]
    return rows


def table_gym(folders):
    """The gym task's runs (`dual-learner gym_runs`, a summary.json per environment): each learner's
    success share, trials to success and steps per second through the roles, and the combined
    learner's steps per second through the node graph with whether its runs equal the roles'."""
    rows = ["| environment | learner | runs | success ± se | trials to success: median [quartiles] | steps/s, roles "
            "| steps/s, graph (runs equal to the roles') |", "|---|---|---|---|---|---|---|"]
    for s in _summaries(folders, "gym"):
        for ln, r in s["learners"].items():
            q = r["trials_to_success_quartiles"]
            rate = "-" if r["steps_per_s"] is None else f"{r['steps_per_s']:.0f}"
            graph = ""
            if ln == "combined" and s.get("graph"):
                g = s["graph"]
                rates = [x["steps_per_s"] for x in g if x["steps_per_s"]]
                graph = (f"{statistics.median(rates):.0f} ({sum(x['equal'] for x in g)} of {len(g)} equal)" if rates
                         else f"- ({sum(x['equal'] for x in g)} of {len(g)} equal)")
            rows.append(f"| {s['env_id']} | {NAMES[ln]} | {r['runs']} | {100 * r['success']['share']:.0f} ± "
                        f"{100 * r['success']['se']:.0f} % | {'-' if q is None else f'{q[1]:g} [{q[0]:g}, {q[2]:g}]'} "
                        f"| {rate} | {graph} |")
    return rows


def _summaries(folders, kind):
    for folder in folders:
        s = _summary(folder)
        if s is None:
            raise ValueError(f"generated block {kind}: no summary.json in {folder}")
        yield s


def table_compare(folders):
    """`dual-learner compare`: per plant and learner the success share within the step budget,
    the environment steps and trials to the first successful trial (median [quartiles], a failed
    run counted as beyond the budget), the CPU seconds of a run, and where the settings came from."""
    from .compare import TITLES
    from .compare import fmt_quartiles as _q
    rows = ["| plant | learner | runs | success ± se | steps to first success | trials to first success "
            "| CPU s a run: median | settings |", "|---|---|---|---|---|---|---|---|"]
    for s in _summaries(folders, "compare"):
        for p in s["plants"].values():
            for ln, r in p["learners"].items():
                src = "ours (" + ", ".join(r["ours_presets"]) + ")" if r["settings"] is None else r["settings"]["source"]
                sh = r["success"]
                runs = f"{r['runs']}" + (f" ({r['diverged']} diverged)" if r.get("diverged") else "")
                rows.append(f"| {p['title']} | {TITLES[ln]} | {runs} | {100 * sh['share']:.0f} ± {100 * sh['se']:.0f} % "
                            f"| {_q(r['steps_to_success_quartiles'])} | {_q(r['trials_to_success_quartiles'])} "
                            f"| {r['cpu_s_median']:.1f} | {src} |")
    return rows


TABLES = {"fig6": table_fig6, "fig7": table_fig7, "fig14": table_fig14, "orderings": table_orderings,
          "double_pole": table_double_pole}
FOLDER_TABLES = {"sweep": table_sweep, "claims": table_claims, "bridge": table_bridge, "gym": table_gym,
                 "compare": table_compare}


def table_topics(args):
    """docs/INTERFACE.md's topics of one graph (`topics GRAPH NAMESPACE`), from nodes/topics.py."""
    from .nodes.topics import doc_table
    return doc_table(*args)


ARG_TABLES = {"topics": table_topics}  # their words are arguments, not folders


def block(spec, root):
    """The lines of one generated block, `spec` = 'KIND FOLDER ...' (folders relative to root)."""
    kind, *folders = spec.split()
    if kind in ARG_TABLES:
        return ARG_TABLES[kind](folders)
    paths = [os.path.join(root, f) for f in folders]
    if kind in FOLDER_TABLES:
        return FOLDER_TABLES[kind](paths)
    if kind not in TABLES:
        raise ValueError(f"generated block {spec!r}: unknown table {kind!r} (known: "
                         f"{', '.join([*TABLES, *FOLDER_TABLES, *ARG_TABLES])})")
    docs = []
    for p in paths:
        s = _summary(p)
        if s is None:
            raise ValueError(f"generated block {spec!r}: no summary.json in {p}")
        docs.append(s)
    return TABLES[kind](docs)


def update_doc(path, root=None, check=False):
    """Rewrite (or, with check, only compare) every generated block of the markdown file `path`.
    Returns [(spec, old lines, new lines)] of the blocks that differed."""
    root = root or _repo_root(path)
    with open(path) as f:
        text = f.read()
    stale = []

    def fill(m):
        new = "\n".join(block(m["spec"], root)) + "\n"
        if new != m["body"]:
            stale.append((m["spec"], m["body"].splitlines(), new.splitlines()))
        return m.group(1) + new + m.group(4)
    out = BLOCK.sub(fill, text)
    if stale and not check:
        from .io import atomic_write_text
        atomic_write_text(path, out)
    return stale


def blocks_in(path):
    with open(path) as f:
        return [m["spec"] for m in BLOCK.finditer(f.read())]


def _repo_root(path):
    d = os.path.dirname(os.path.abspath(path))
    while d != os.path.dirname(d):
        if os.path.exists(os.path.join(d, "setup.py")) or os.path.exists(os.path.join(d, ".git")):
            return d
        d = os.path.dirname(d)
    return os.path.dirname(os.path.abspath(path))
