"""The cart-pole's figures (Figs. 6-12 and the graph demo), drawn like the paper's."""
import numpy as np

from dual_learner.plots import TITLES, plt, save


def plot_fig6(maps, thetas, xs, summary, path):
    fig, axes = plt.subplots(1, len(maps), figsize=(4.8 * len(maps), 3.6), squeeze=False)
    fig.subplots_adjust(wspace=0.35)
    for ax, (name, rate) in zip(axes[0], maps.items()):
        a = summary["learners"][name]["areas_percent"]
        im = ax.imshow(rate, origin="lower", cmap="gray", vmin=0, vmax=1, aspect="auto",
                       extent=[xs[0] - 0.05, xs[-1] + 0.05, thetas[0] - 0.5, thetas[-1] + 0.5],
                       interpolation="nearest")
        ax.set_title(f"{TITLES.get(name, name)}\nmean {a['mean_rate']:.0f} %, any {a['any_success']:.0f} %, "
                     f">=50 % {a['majority']:.0f} %", fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("theta [deg]")
    fig.colorbar(im, ax=axes[0].tolist(), label="success rate")
    save(fig, path)


def plot_fig7(curves, summary, max_trials, path):
    keys = list(summary["points"])
    fig, axes = plt.subplots(1, len(keys), figsize=(5.5 * len(keys), 3.6), squeeze=False)
    t = np.arange(0, max_trials + 1)
    for ax, key in zip(axes[0], keys):
        p = summary["points"][key]
        for name, st in p["learners"].items():
            tr = curves[(key, name)]
            rate = (tr[None, :] <= t[:, None]).mean(axis=1) * 100
            line, = ax.step(t, rate, where="post", label=TITLES[name])
            if st["mean_trials_to_success"] is not None:
                ax.axvline(st["mean_trials_to_success"], color=line.get_color(), ls="--", lw=0.8)
        ax.set_xscale("symlog", linthresh=10)
        # symlog pads below 0 by default: no negative trial counts on the axis.
        ax.set_xlim(0, max_trials)
        ax.set_title(f"x = {p['x_m']} m, theta = {p['theta_deg']} deg")
        ax.set_xlabel("trials")
        ax.set_ylabel("success rate [%]")
        ax.set_ylim(-2, 102)
        ax.legend(fontsize=8)
    save(fig, path)


def plot_weights(runs, path, title, mark_trial=None):
    names = ["x", "x_dot", "theta", "theta_dot"]
    fig, axes = plt.subplots(2, len(runs), figsize=(4.8 * len(runs), 5.6), squeeze=False, sharex="col")
    for col, (name, r) in enumerate(runs.items()):
        for row, key in enumerate(("rho", "w")):
            ax = axes[row, col]
            for k in range(4):
                ax.plot(r["cum_steps"], r[key][:, k], label=f"{key}_{names[k]}")
            if mark_trial is not None and mark_trial < len(r["cum_steps"]):
                ax.axvline(r["cum_steps"][mark_trial - 1], color="k", ls="--", lw=0.8)
            ax.set_title(f"{TITLES.get(name, name)}: {r['status']} after {r['trials']} trials", fontsize=9)
            ax.set_ylabel(key)
            ax.legend(fontsize=7)
        axes[1, col].set_xlabel("time steps (at trial ends)")
    fig.suptitle(title)
    save(fig, path)


def plot_traces(traces, path):
    labels = ["x [m]", "x_dot [m/s]", "theta [deg]", "theta_dot [rad/s]", "F [N]"]
    fig, axes = plt.subplots(5, len(traces), figsize=(4.6 * len(traces), 8.5), squeeze=False, sharex="col")
    for col, (name, tr) in enumerate(traces.items()):
        t = tr[:, 0]
        for row in range(5):
            y = np.degrees(tr[:, 3]) if row == 2 else tr[:, row + 1]
            axes[row, col].plot(t, y)
            axes[row, col].set_ylabel(labels[row])
        axes[0, col].set_title(name)
        axes[-1, col].set_xlabel("t [s]")
        if t[-1] > 20:
            for ax in axes[:, col]:
                ax.set_xscale("symlog", linthresh=1.0)
    save(fig, path)


def plot_graph_demo(rho, w, cum_steps, trace, path):
    """Weights per trial (Fig. 8's view) and the last trial's states and force (Fig. 9's view)."""
    names = ["x", "x_dot", "theta", "theta_dot"]
    fig, axes = plt.subplots(2, 3, figsize=(14, 6))
    for k in range(rho.shape[1] if rho.size else 0):
        axes[0, 0].plot(cum_steps[:len(rho)], rho[:, k], label=f"rho_{names[k]}")
    for k in range(w.shape[1] if w.size else 0):
        axes[1, 0].plot(cum_steps[:len(w)], w[:, k], label=f"w_{names[k]}")
    for ax, t in ((axes[0, 0], "ICO weights"), (axes[1, 0], "actor weights")):
        ax.set_title(t)
        ax.set_xlabel("time steps (at trial ends)")
        ax.legend(fontsize=7)
    if len(trace):
        t = trace[:, 0]
        panels = [(axes[0, 1], 1, "x [m]"), (axes[0, 2], 3, "theta [deg]"), (axes[1, 1], 2, "x_dot [m/s]"),
                  (axes[1, 2], 5, "F [N]")]
        for ax, col, label in panels:
            y = np.degrees(trace[:, col]) if col == 3 else trace[:, col]
            ax.plot(t, y)
            ax.set_xscale("symlog", linthresh=1.0)
            ax.set_ylabel(label)
            ax.set_xlabel("t in the last trial [s]")
    fig.tight_layout()
    save(fig, path)
