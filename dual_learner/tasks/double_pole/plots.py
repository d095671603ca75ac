"""The double pole's figures: the success map, the comparison at two starts, the weights."""
import numpy as np

from dual_learner.plots import TITLES, footer, plt, save

NAMES = ["x", "x_dot", "theta1", "theta1_dot", "theta2", "theta2_dot"]


def plot_map(maps, longest, th, summary, path, note=""):
    """Per learner: the success share (top) and the median longest trial (bottom) per start."""
    fig, axes = plt.subplots(2, len(maps), figsize=(4.4 * len(maps), 7.0), squeeze=False)
    fig.subplots_adjust(hspace=0.45, wspace=0.35)
    half = 0.5 * (th[1] - th[0]) if len(th) > 1 else 1.0
    ext = [th[0] - half, th[-1] + half] * 2
    top = max(1e-9, max(float(v.max()) for v in longest.values()))
    for i, (name, rate) in enumerate(maps.items()):
        s = summary["learners"][name]
        ax = axes[0, i]
        im = ax.imshow(rate.T, origin="lower", cmap="gray", vmin=0, vmax=1, extent=ext, interpolation="nearest")
        ax.set_title(f"{TITLES[name]}: success {100 * s['success_rate']:.0f} %", fontsize=9)
        ax.set_xlabel("theta1 [deg]")
        ax.set_ylabel("theta2 [deg]")
        fig.colorbar(im, ax=ax, label="success rate")
        ax = axes[1, i]
        im = ax.imshow(longest[name].T, origin="lower", cmap="viridis", vmin=0, vmax=top, extent=ext,
                       interpolation="nearest")
        ax.set_title(f"median longest trial (max {s['longest_trial_s']['max']:.1f} s)", fontsize=9)
        ax.set_xlabel("theta1 [deg]")
        ax.set_ylabel("theta2 [deg]")
        fig.colorbar(im, ax=ax, label="s")
    footer(fig, note)
    save(fig, path)


def plot_fig7(summary, path, note=""):
    """Per start and learner: the success share with its 95 % interval, and the longest trials."""
    keys = list(summary["points"])
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    width = 0.8 / 3
    for j, key in enumerate(keys):
        for i, (name, s) in enumerate(summary["points"][key]["learners"].items()):
            xpos = j + (i - 1) * width
            lo, hi = s["success_ci95"]
            axes[0].bar(xpos, 100 * s["success_rate"], width, color=f"C{i}", label=TITLES[name] if j == 0 else None)
            p = s["success_rate"]
            # the Wilson interval at 0 or 1 may cross p by a rounding
            axes[0].errorbar(xpos, 100 * p, yerr=[[100 * max(0.0, p - lo)], [100 * max(0.0, hi - p)]], color="k", capsize=3)
            q = s["longest_trial_s"]
            axes[1].bar(xpos, q["median"], width, color=f"C{i}")
            axes[1].errorbar(xpos, q["median"], yerr=[[q["median"] - q["q25"]], [q["q75"] - q["median"]]], color="k", capsize=3)
    for ax in axes:
        ax.set_xticks(range(len(keys)))
        ax.set_xticklabels([f"theta1 {summary['points'][k]['theta1_deg']}, theta2 {summary['points'][k]['theta2_deg']} deg"
                            for k in keys], fontsize=8)
    axes[0].set_ylabel(f"runs succeeded of {summary['runs']} [%] (95 % Wilson)")
    axes[0].set_ylim(0, 105)
    axes[0].legend(fontsize=8)
    axes[1].set_ylabel("longest trial [s]: median, quartiles")
    footer(fig, note)
    save(fig, path)


def plot_weights(runs, path, title, note=""):
    """rho (left) and w (right) after each trial, one row per learner."""
    fig, axes = plt.subplots(len(runs), 2, figsize=(10, 2.8 * len(runs)), squeeze=False)
    fig.subplots_adjust(hspace=0.55)
    for row, (name, r) in zip(axes, runs.items()):
        t = np.arange(1, r["trials"] + 1)
        for k in range(6):
            row[0].plot(t, r["rho"][:, k], label=f"rho_{NAMES[k]}")
            row[1].plot(t, r["w"][:, k], label=f"w_{NAMES[k]}")
        row[0].set_title(f"{TITLES[name]}: ICO's rho ({r['status']}, {r['trials']} trials)", fontsize=9)
        row[1].set_title(f"{TITLES[name]}: the actor's w", fontsize=9)
        for ax in row:
            ax.set_xlabel("trial")
            ax.legend(fontsize=6, ncol=2)
    fig.suptitle(title)
    footer(fig, note)
    save(fig, path)
