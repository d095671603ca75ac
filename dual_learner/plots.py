"""What the tasks' figures share: matplotlib without a display, the learners' names, atomic saving
(each task draws its figures in tasks/<task>/plots.py)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TITLES = {"combined": "combinatorial", "actor_critic": "actor-critic alone", "ico": "ICO alone"}


def save(fig, path, dpi=110):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
