"""The mobile robot's figures (Figs. 13-20 and the robot graph demo), drawn like the paper's."""
import numpy as np

from dual_learner.plots import TITLES, footer, plt, save

END_COLOURS = {"goal": "tab:green", "blue": "tab:blue", "wall": "0.35", "time": "tab:orange",
               "invalid command": "red"}


def _arena(ax, cfg):
    from matplotlib.patches import Circle, Rectangle
    r = cfg["robot_sim"]
    rw = cfg["robot_world"]
    h = 0.5 * rw["arena_size"]
    ax.add_patch(Rectangle((-h, -h), 2 * h, 2 * h, fill=False, lw=2, color="k"))
    circle = (1 - rw["reward_d"]) * rw["sense_range"]
    reach = (1 - rw["reset_d"]) * rw["sense_range"]
    for key, col in (("goal", "tab:green"), ("blue", "tab:blue")):
        x, y = r[key]
        ax.add_patch(Circle((x, y), rw["object_radius"], color=col))
        ax.add_patch(Circle((x, y), circle, fill=False, ls="--", color=col))
        ax.add_patch(Circle((x, y), reach, fill=False, ls=":", lw=0.8, color=col))
    ax.plot(*rw["start"], "ko", ms=6)
    ax.set_xlim(-h - 0.1, h + 0.1)
    ax.set_ylim(-h - 0.1, h + 0.1)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)
    ax.set_xlabel("x [m]", fontsize=7)
    ax.set_ylabel("y [m]", fontsize=7)


def _arena_legend(ax, ends=()):
    """What the marks of an arena mean, and the colours of the trials' ends."""
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], marker="o", color="tab:green", ls="none", label="goal (green)"),
               Line2D([], [], marker="o", color="tab:blue", ls="none", label="object to avoid (blue)"),
               Line2D([], [], marker="o", color="k", ls="none", ms=5, label="start"),
               Line2D([], [], color="0.4", ls="--", lw=0.8, label="reward circle"),
               Line2D([], [], color="0.4", ls=":", lw=0.8, label="reset circle")]
    handles += [Line2D([], [], color=END_COLOURS[e], lw=1.2, label=f"trial ends: {e}") for e in ends]
    ax.legend(handles=handles, fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)


def plot_arena(cfg, path, title=None, note=""):
    r = cfg["robot_sim"]
    rw = cfg["robot_world"]
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    _arena(ax, cfg)
    _arena_legend(ax)
    sx, sy = rw["start"]
    for dh in (-rw["heading_range_deg"], 0.0, rw["heading_range_deg"]):
        a = np.radians(rw["start_heading_deg"] + dh)
        ax.annotate("", (sx + 0.8 * np.cos(a), sy + 0.8 * np.sin(a)), (sx, sy),
                    arrowprops=dict(arrowstyle="->", color="0.4"))
    circle = (1 - rw["reward_d"]) * rw["sense_range"]
    ax.set_title(title or "Arena", fontsize=9)
    ax.text(0, -0.5 * rw["arena_size"] + 0.15, f"reward circles r = {circle:.2f} m (dashed), reset r = "
            f"{(1 - r['reset_d']) * r['sense_range']:.2f} m (dotted)", ha="center", fontsize=7)
    footer(fig, note)
    save(fig, path)


def plot_fig14(summary, path, note=""):
    """Success rates with their 95 % (Wilson) intervals, and the trials to success as median and
    interquartile range: neither reaches below zero."""
    names = list(summary["learners"])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.4, 3.4))
    fig.subplots_adjust(wspace=0.4)
    S = [summary["learners"][n] for n in names]
    labels = [TITLES.get(n, n).replace(" alone", "\nalone") for n in names]
    x = np.arange(len(names))
    rates = np.array([100 * s["success_rate"] for s in S])
    lo = np.array([100 * s["success_rate_ci95"][0] for s in S])
    hi = np.array([100 * s["success_rate_ci95"][1] for s in S])
    a1.bar(x, rates, color="0.6", yerr=[rates - lo, hi - rates], capsize=4)
    a1.set_ylabel(f"success rate over {summary['runs']} runs [%]")
    a1.set_title("success (bars: 95 % interval)", fontsize=8)
    a1.set_ylim(0, 100)
    med = np.array([s["trials_to_success_quartiles"][1] if s["trials_to_success_quartiles"] else np.nan for s in S])
    q1 = np.array([s["trials_to_success_quartiles"][0] if s["trials_to_success_quartiles"] else np.nan for s in S])
    q3 = np.array([s["trials_to_success_quartiles"][2] if s["trials_to_success_quartiles"] else np.nan for s in S])
    a2.bar(x, np.nan_to_num(med), color="0.6", yerr=[np.nan_to_num(med - q1), np.nan_to_num(q3 - med)], capsize=4)
    a2.set_ylabel("learning trials to success")
    a2.set_title("median, bars: interquartile range", fontsize=8)
    for ax in (a1, a2):
        ax.set_xticks(x, labels, fontsize=8)
    footer(fig, note)
    save(fig, path)


def plot_robot_weights(runs, path, note=""):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.4))
    for name, r in runs.items():
        thick = name == "combined"
        kw = dict(lw=2.0 if thick else 1.0, alpha=1.0 if thick else 0.45)
        t = r["cum_steps"]
        if name != "actor_critic":
            a1.plot(t, r["rho"][:, 0], color="tab:green", **kw, label=f"rho_G ({TITLES[name]})")
            a1.plot(t, r["rho"][:, 1], color="tab:blue", **kw, label=f"rho_B ({TITLES[name]})")
        if name != "ico":
            a2.plot(t, r["w"][:, 0], color="tab:green", **kw, label=f"w_G ({TITLES[name]})")
            a2.plot(t, r["w"][:, 1], color="tab:blue", **kw, label=f"w_B ({TITLES[name]})")
        if thick and r["success_trial"]:
            for ax in (a1, a2):
                ax.axvline(t[r["success_trial"] - 1], color="k", ls="--", lw=0.8)
    a1.set_title("ICO weights", fontsize=9)
    a2.set_title("actor weights", fontsize=9)
    from matplotlib.ticker import FuncFormatter, MaxNLocator
    for ax in (a1, a2):
        ax.set_xlabel("time steps [thousands]")
        # Six-digit step counts side by side ran into each other.
        ax.xaxis.set_major_locator(MaxNLocator(6))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v / 1000:g}"))
        ax.legend(fontsize=6)
    footer(fig, note)
    save(fig, path)


def plot_trajectories(cfg, panels, summary, path, note=""):
    states = list(summary["states"])
    cnames = list(next(iter(summary["states"].values()))["controllers"])
    fig, axes = plt.subplots(len(states), len(cnames), figsize=(3.4 * len(cnames), 3.7 * len(states)),
                             squeeze=False)
    for i, key in enumerate(states):
        st = summary["states"][key]
        wt = st["weights"]
        for j, cn in enumerate(cnames):
            ax = axes[i, j]
            _arena(ax, cfg)
            for end, tr in panels[(key, cn)]:
                ax.plot(tr[:, 1], tr[:, 2], color=END_COLOURS.get(end, "k"), lw=0.9)
            rate = st["controllers"][cn]["goal_rate"]
            where = f"after trial {st['after_trial']} ({st['at_step']} steps)" if "after_trial" in st else "paper's Fig. 20"
            ax.set_title(f"{key}\n{cn}\n{where}, goal {100 * rate:.0f} %\nrho=({wt['rho_G']:.3f}, {wt['rho_B']:.3f}) "
                         f"w=({wt['w_G']:.3f}, {wt['w_B']:.3f})", fontsize=8.5)
    _arena_legend(axes[0, -1], [e for e in END_COLOURS if e != "invalid command"])
    fig.tight_layout()
    footer(fig, note)
    save(fig, path, dpi=110)


def plot_robot_demo(cfg, rho, w, trials, trace, path, note=""):
    """Weights after every trial, numbered as the console prints them, and every trial's path:
    the learning trials lighter the earlier they came, the last success test bold."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4), gridspec_kw={"width_ratios": [1.0, 1.25]})
    n = min(len(rho), len(w)) if len(rho) and len(w) else max(len(rho), len(w))
    t = np.arange(n)
    for arr, labels, ls in ((rho, ("rho_G", "rho_B"), "-"), (w, ("w_G", "w_B"), "--")):
        if len(arr):
            a1.plot(t, arr[:n, 0], ls, color="tab:green", label=labels[0])
            a1.plot(t, arr[:n, 1], ls, color="tab:blue", label=labels[1])
    for s in trials[:n]:
        if s["check_trial"]:
            a1.axvspan(s["trial"] - 0.5, s["trial"] + 0.5, color="0.9", lw=0)
    a1.set_xlabel("trial (as printed; grey: check trials of the success test)")
    a1.set_ylabel("weight after the trial")
    a1.legend(fontsize=7)
    _arena(a2, cfg)
    ends = {s["trial"]: s["end"] for s in trials}
    learning = [s["trial"] for s in trials if not s["check_trial"]]
    last_test = []
    for s in reversed(trials):  # the trials of the last success test
        if not s["check_trial"]:
            break
        last_test.append(s["trial"])
    for k in np.unique(trace[:, 0]).astype(int):
        seg = trace[trace[:, 0] == k]
        bold = k in last_test
        age = (learning.index(k) + 1) / len(learning) if k in learning else 0.5
        a2.plot(seg[:, 3], seg[:, 4], color=END_COLOURS.get(ends.get(k), "k"), lw=1.6 if bold else 0.8,
                alpha=1.0 if bold else 0.25 + 0.5 * age)
    a2.set_title(f"{len(learning)} learning trials (lighter: earlier); bold: the last success test", fontsize=8)
    _arena_legend(a2, sorted({ends[k] for k in ends}))
    footer(fig, note)
    save(fig, path)
