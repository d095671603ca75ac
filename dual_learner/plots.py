"""What the tasks' figures share: matplotlib without a display, the learners' names, atomic saving
(each task draws its figures in tasks/<task>/plots.py)."""
import os

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TITLES = {"combined": "combinatorial", "actor_critic": "actor-critic alone", "ico": "ICO alone"}


def footer(fig, text):
    """The figure's provenance (preset, grid, runs, seed, version) in small grey type below it."""
    if text:
        fig._dl_footer = fig.text(0.01, 0.0, text, fontsize=6.5, color="0.35", ha="left", va="top",
                                  transform=fig.transFigure)


def save(fig, path, dpi=110):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    # Hidden, and not *.png, while it is written (the report globs a folder's *.png).
    tmp = os.path.join(os.path.dirname(os.path.abspath(path)), "." + os.path.basename(path) + ".tmp")
    foot = getattr(fig, "_dl_footer", None)
    if foot is not None:
        # Below everything else (x labels reach under the figure's bottom edge), at the left edge.
        foot.set_visible(False)
        fig.canvas.draw()
        bb = fig.get_tightbbox(fig.canvas.get_renderer())  # inches
        foot.set_visible(True)
        foot.set_position((bb.x0 / fig.get_figwidth(), (bb.y0 - 0.04) / fig.get_figheight()))
    fig.savefig(tmp, dpi=dpi, bbox_inches="tight", format=os.path.splitext(path)[1][1:] or "png")
    plt.close(fig)
    os.replace(tmp, path)


def plot_sweep(sw, summary, maps, path, summ):
    """A sweep at a glance: for a cart-pole grid, each (variant, learner)'s success-rate map; else
    each variant's success (summ.bar: the area under the mean rate, or the success rate) per learner;
    summ: the task's tasks.common.SweepSummary."""
    res = summary["results"]
    L, V = len(sw.learners), len(sw.variants)
    if maps and V * L <= 60:
        # A row per variant and a column per learner; one learner: the variants in rows of four.
        cols = L if L > 1 else min(4, V)
        rows = -(-V * L // cols)
        fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols + 0.8, 2.5 * rows), squeeze=False,
                                 layout="constrained")
        thetas, xs = sw.grid
        for k, r in enumerate(res):
            ax = axes.flat[k]
            im = ax.imshow(maps[f"rate_{k}"], origin="lower", cmap="gray", vmin=0, vmax=1, aspect="auto",
                           extent=[xs[0], xs[-1], thetas[0], thetas[-1]], interpolation="nearest")
            a = r["areas_percent"]
            ax.set_title(f"{r['variant'][:44]}\n{TITLES[r['learner']]}: mean {a['mean_rate']:.0f} %, "
                         f"any {a['any_success']:.0f} %", fontsize=7)
            ax.tick_params(labelsize=6)
            ax.set_xlabel("x [m]", fontsize=7)
            ax.set_ylabel("theta [deg]", fontsize=7)
        for ax in axes.flat[len(res):]:
            ax.set_visible(False)
        fig.colorbar(im, ax=axes, label="success rate", shrink=0.5)
        save(fig, path)
        return
    bar = summ.bar
    fig, ax = plt.subplots(figsize=(8, 0.5 + 0.32 * V * L + 0.2 * V))
    height = 0.8 / L
    for j, ln in enumerate(sw.learners):
        vals = [bar(r)[0] for r in res[j::L]]
        ax.barh(np.arange(V) + (j - (L - 1) / 2) * height, vals, height=height, label=TITLES[ln])
    ax.set_yticks(np.arange(V), [r["variant"][:70] for r in res[::L]], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 100)
    ax.set_xlabel(bar(res[0])[1])
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(axis="x", alpha=0.3)
    save(fig, path)


def plot_sweep_curves(sw, done, path, summ):
    """Learning curves of a sweep without a grid: the share of runs that have succeeded against the
    trials, a line per (variant, learner), a panel per initial point (the cart-pole) or one (the robot)."""
    L = len(sw.learners)
    points = [None] if sw.inits is None else list(range(len(sw.inits)))
    fig, axes = plt.subplots(1, len(points), figsize=(6.0 * len(points), 4.0), squeeze=False)
    from .config import holder, sim_section
    max_trials = sw.base[holder(sim_section(sw.base), "max_trials")]["max_trials"]
    trials_key = summ.trials_key
    t = np.arange(0, max_trials + 1)
    for ax, p in zip(axes[0], points):
        for k, res in enumerate(done):
            label, learner = sw.variants[k // L][0], sw.learners[k % L]
            ok = res["status"] == 1
            tr = res[trials_key]
            if p is not None:
                sel = np.repeat(np.arange(len(sw.inits)), sw.runs) == p
                ok, tr = ok[sel], tr[sel]
            tt = np.where(ok, tr, np.inf)
            ax.step(t, 100 * (tt[None, :] <= t[:, None]).mean(axis=1), where="post",
                    label=f"{label[:40]}" + (f" ({TITLES[learner]})" if L > 1 else ""))
        ax.set_xscale("symlog", linthresh=10)
        ax.set_xlim(0, max_trials)
        ax.set_ylim(-2, 102)
        ax.set_xlabel("trials")
        ax.set_ylabel("runs succeeded [%]")
        if p is not None:
            ax.set_title(f"x = {sw.inits[p][0]:g} m, theta = {sw.inits[p][1]:g} deg", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0][-1].legend(fontsize=6, loc="lower right")
    save(fig, path)
