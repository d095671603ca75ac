"""The gym task's figure: every run's trials per learner, successes filled, runs that reached the
trial limit hollow at the limit."""
import numpy as np

from ...plots import TITLES, footer, plt, save


def plot_runs(summary, path, foot=""):
    learners = list(summary["learners"])
    fig, ax = plt.subplots(figsize=(6.4, 3.2))
    for j, ln in enumerate(learners):
        s = summary["learners"][ln]
        trials, ok = np.asarray(s["trials"]), np.asarray(s["status"]) == 1
        x = j + np.linspace(-0.3, 0.3, len(trials))
        ax.scatter(x[ok], trials[ok], s=14, color=f"C{j}")
        ax.scatter(x[~ok], trials[~ok], s=14, facecolors="none", edgecolors=f"C{j}")
        if ok.any():
            ax.hlines(np.median(trials[ok]), j - 0.35, j + 0.35, color=f"C{j}", lw=1)
    ax.set_xticks(range(len(learners)),
                  [f"{TITLES[ln]}\n{summary['learners'][ln]['successes']} of {summary['learners'][ln]['runs']}"
                   for ln in learners])
    ax.set_yscale("log")
    ax.set_ylabel("trials (filled: to success; hollow: the limit, no success)")
    ax.set_title(f"{summary['env_id']}: the runs (line: median trials to success)", fontsize=10)
    footer(fig, foot)
    save(fig, path)
