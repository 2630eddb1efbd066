"""Shared helpers for granflow's figure scripts (Debian python3-matplotlib + numpy)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    """A granflow CSV ('#' comments, header line) as a dict of numpy columns."""
    with open(path) as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    header = [h.strip() for h in lines[0].split(",")]
    rows = [[float(x) for x in l.split(",")] for l in lines[1:]]
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {h: data[:, i] for i, h in enumerate(header)}


def save(fig, path):
    """Write a PNG atomically: temporary name, then rename."""
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def ar_colors(ars):
    cmap = plt.get_cmap("viridis")
    lo, hi = min(ars), max(ars)
    return {a: cmap(0.0 if hi == lo else (a - lo) / (hi - lo) * 0.9) for a in ars}
