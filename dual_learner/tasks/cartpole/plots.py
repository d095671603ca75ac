"""The cart-pole's figures (Figs. 6-12 and the graph demo), drawn like the paper's."""
import numpy as np

from dual_learner.plots import TITLES, footer, plt, save

# Run statuses as a reader says them.
STATUS_WORDS = {"success": "success", "trial_limit": "no success", "diverged": "diverged"}
NAMES = ["x", "x_dot", "theta", "theta_dot"]
SYMLOG_TRIALS = "trials (symmetric log scale: linear up to 10)"


def outcome(r):
    return (f"success after {r['trials']} trials" if r["status"] == "success" else
            f"{STATUS_WORDS.get(r['status'], r['status'])} in {r['trials']} trials")


def plot_fig6(maps, thetas, xs, summary, path, note=""):
    fig, axes = plt.subplots(1, len(maps), figsize=(4.8 * len(maps), 3.6), squeeze=False)
    fig.subplots_adjust(wspace=0.35)
    for ax, (name, rate) in zip(axes[0], maps.items()):
        a = summary["learners"][name]["areas_percent"]
        im = ax.imshow(rate, origin="lower", cmap="gray", vmin=0, vmax=1, aspect="auto",
                       extent=[xs[0] - 0.05, xs[-1] + 0.05, thetas[0] - 0.5, thetas[-1] + 0.5],
                       interpolation="nearest")
        ax.set_title(f"{TITLES.get(name, name)} (paper {summary['paper_areas_percent'][name]:.0f} %)\n"
                     f"mean {a['mean_rate']:.0f} %, any {a['any_success']:.0f} %, >=50 % {a['majority']:.0f} %",
                     fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("theta [deg]")
    fig.colorbar(im, ax=axes[0].tolist(), label="success rate")
    footer(fig, note)
    save(fig, path)


def plot_fig7(curves, summary, max_trials, path, note=""):
    keys = list(summary["points"])
    fig, axes = plt.subplots(1, len(keys), figsize=(5.5 * len(keys), 3.8), squeeze=False)
    t = np.arange(0, max_trials + 1)
    for ax, key in zip(axes[0], keys):
        p = summary["points"][key]
        for i, (name, st) in enumerate(p["learners"].items()):
            tr = curves[(key, name)]
            rate = (tr[None, :] <= t[:, None]).mean(axis=1) * 100
            # Later curves thinner and on top: a learner whose curve lies under another's stays visible.
            line, = ax.step(t, rate, where="post", lw=2.6 - 0.7 * i, zorder=3 + i,
                            label=f"{TITLES[name]}: {100 * st['success_rate']:.0f} %")
            mt = st["mean_trials_to_success"]
            if mt is not None:
                ax.axvline(mt, color=line.get_color(), ls="--", lw=0.9, alpha=0.7, zorder=1)
                ax.plot([mt], [104], marker="v", color=line.get_color(), clip_on=False, zorder=6,
                        label=f"mean trials to success {mt:.0f}", ls="none")
        ax.set_xscale("symlog", linthresh=10)
        # symlog pads below 0 by default: no negative trial counts on the axis.
        ax.set_xlim(0, max_trials)
        ax.set_title(f"x = {p['x_m']} m, theta = {p['theta_deg']} deg", pad=12)
        ax.set_xlabel(SYMLOG_TRIALS)
        ax.set_ylabel(f"runs succeeded of {summary['runs']} [%]")
        ax.set_ylim(-2, 102)
        ax.legend(fontsize=7, loc="center right", title="dashed, v: mean trials", title_fontsize=7)
    footer(fig, note)
    save(fig, path)


def plot_weights(runs, path, title, note="", mark_trial=None):
    """The weights after each trial (Fig. 8's and Fig. 12's view), a column per run: rho above, w
    below; a learner that does not run has no panel."""
    fig, axes = plt.subplots(2, len(runs), figsize=(4.8 * len(runs), 5.6), squeeze=False, sharex="col")
    for col, (name, r) in enumerate(runs.items()):
        trial = np.arange(1, r["trials"] + 1)
        for row, key in enumerate(("rho", "w")):
            ax = axes[row, col]
            if not np.any(r[key]):
                ax.axis("off")
                ax.text(0.5, 0.5, f"no {'ICO' if key == 'rho' else 'actor'} weights: this learner does not run",
                        ha="center", va="center", fontsize=8, color="0.4", transform=ax.transAxes)
                continue
            for k in range(4):
                ax.plot(trial, r[key][:, k], label=f"{key}_{NAMES[k]}")
            if mark_trial is not None and mark_trial < len(trial):
                ax.axvline(mark_trial + 0.5, color="k", ls="--", lw=0.8)
            ax.set_title(f"{TITLES.get(name, name)}: {outcome(r)}", fontsize=9)
            ax.set_ylabel(f"{key} after the trial")
            ax.set_xlabel("trial")
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    footer(fig, note)
    save(fig, path)


def plot_traces(traces, summary, theta_limit_deg, path, note=""):
    """Figs. 9-11: the states and the force of each fixed-weight run; the pole's failure limits
    dashed."""
    labels = ["x [m]", "x_dot [m/s]", "theta [deg]", "theta_dot [rad/s]", "F [N]"]
    names = {"fig9_both": "Fig. 9: ICO and actor parts", "fig10_rho_only": "Fig. 10: the ICO part (rho) alone",
             "fig11_w_only": "Fig. 11: the actor part (w) alone"}
    fig, axes = plt.subplots(5, len(traces), figsize=(4.6 * len(traces), 9.0), squeeze=False, sharex="col")
    for col, (key, tr) in enumerate(traces.items()):
        case = summary["cases"][key]
        t = tr[:, 0]
        for row in range(5):
            ax = axes[row, col]
            if row == 4:  # the force of each step; the last state has no step after it
                ax.plot(t[:-1], tr[:-1, 5])
            else:
                ax.plot(t, np.degrees(tr[:, 3]) if row == 2 else tr[:, row + 1])
            ax.set_ylabel(labels[row])
        for lim in (-theta_limit_deg, theta_limit_deg):
            axes[2, col].axhline(lim, color="tab:red", ls="--", lw=0.8)
        ends = ("balanced for the whole run" if case["balanced"] else
                f"fails at t = {case['fail_time_s']:.2f} s, theta {case['fail_theta_deg']:.1f} deg")
        axes[0, col].set_title(f"{names.get(key, key)}\nrho = {_fmt(case['rho'])}\nw = {_fmt(case['w'])}\n{ends}",
                               fontsize=8)
        if t[-1] > 20:
            for ax in axes[:, col]:
                ax.set_xscale("symlog", linthresh=1.0)
                ax.set_xlim(0, t[-1])
            axes[-1, col].set_xlabel("t [s] (symmetric log scale: linear up to 1 s)")
        else:
            axes[-1, col].set_xlabel("t [s]")
    fig.tight_layout()
    footer(fig, note)
    save(fig, path)


def _fmt(v):
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def plot_graph_demo(rho, w, trace, path, note=""):
    """Weights after each trial (Fig. 8's view) and the last trial's states and force (Fig. 9's view)."""
    fig, axes = plt.subplots(2, 3, figsize=(14, 6))
    for ax, arr, key, t in ((axes[0, 0], rho, "rho", "ICO weights"), (axes[1, 0], w, "w", "actor weights")):
        if not len(arr):
            ax.axis("off")
            ax.text(0.5, 0.5, f"no {t}: this learner does not run", ha="center", va="center", color="0.4")
            continue
        for k in range(arr.shape[1]):
            ax.plot(np.arange(len(arr)), arr[:, k], label=f"{key}_{NAMES[k]}")
        ax.set_title(f"{t} after each trial")
        ax.set_xlabel("trial (numbered as printed)")
        ax.legend(fontsize=7)
    if len(trace):
        t = trace[:, 0]
        panels = [(axes[0, 1], 1, "x [m]"), (axes[0, 2], 3, "theta [deg]"), (axes[1, 1], 2, "x_dot [m/s]"),
                  (axes[1, 2], 5, "F [N]")]
        for ax, col, label in panels:
            n = len(t) - 1 if col == 5 else len(t)  # the last state has no force after it
            y = np.degrees(trace[:n, col]) if col == 3 else trace[:n, col]
            ax.plot(t[:n], y)
            ax.set_xscale("symlog", linthresh=1.0)
            ax.set_xlim(0, max(t[-1], 1.0))
            ax.set_ylabel(label)
            ax.set_xlabel("t in the last trial [s] (symmetric log: linear up to 1 s)")
    fig.tight_layout()
    footer(fig, note)
    save(fig, path)
