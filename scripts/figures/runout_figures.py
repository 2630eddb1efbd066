"""Figures of `granflow runout` (output dir): snapshots on the topography, deposit, envelopes."""
import os
import sys

import h5py
import numpy as np

from figlib import plt, read_csv, save


def main(d):
    dep = read_csv(os.path.join(d, "deposit.csv"))
    x, z = dep["x"], dep["z"]
    th = np.radians(dep["theta_deg"])
    # Depth is normal to the bed: draw the free surface at (x - h sin, z + h cos).
    def surface(h):
        return x - h * np.sin(th), z + h * np.cos(th)

    exaggeration = 0.2 * (x.max() - x.min()) / max(dep["peak_depth"].max(), 1e-12) / 10.0
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(x, z, "k-", lw=1, label="bed")
    with h5py.File(os.path.join(d, "runout.h5"), "r") as f:
        t = f["/snapshots/t"][:]
        hs = f["/snapshots/h"][:]
    pick = np.unique(np.linspace(0, len(t) - 1, min(8, len(t))).astype(int))
    cmap = plt.get_cmap("plasma")
    for k, i in enumerate(pick):
        sx, sz = surface(exaggeration * hs[i])
        ax.plot(sx, sz, color=cmap(k / max(1, len(pick) - 1) * 0.9), lw=1, label=f"t = {t[i]:.2f} s")
    ax.set_xlabel("horizontal distance x (m)")
    ax.set_ylabel("elevation z (m)")
    ax.set_title(f"snapshots (depth exaggerated ×{exaggeration:.0f})")
    ax.legend(fontsize=7, ncol=2)
    save(fig, os.path.join(d, "snapshots.png"))

    fig, ax = plt.subplots(figsize=(7, 3))
    m = (dep["deposit_depth"] > 0) | (dep["h_initial"] > 0)
    lo, hi = (x[m].min(), x[m].max()) if m.any() else (x.min(), x.max())
    ax.fill_between(x, 0, dep["h_initial"] * 1e3, color="0.8", label="release")
    ax.plot(x, dep["deposit_depth"] * 1e3, "tab:red", label="deposit")
    ax.set_xlim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
    ax.set_xlabel("horizontal distance x (m)")
    ax.set_ylabel("thickness h (mm)")
    ax.legend(fontsize=8)
    ax.set_title("release and deposit")
    save(fig, os.path.join(d, "deposit.png"))

    fig, ax1 = plt.subplots(figsize=(7, 3))
    ax1.plot(x, dep["peak_depth"] * 1e3, "tab:blue")
    ax1.set_ylabel("max depth (mm)", color="tab:blue")
    ax2 = ax1.twinx()
    ax2.plot(x, dep["peak_speed"], "tab:orange")
    ax2.set_ylabel("max speed (m/s)", color="tab:orange")
    ax1.set_xlabel("horizontal distance x (m)")
    ax1.set_title("hazard envelopes")
    save(fig, os.path.join(d, "envelopes.png"))


if __name__ == "__main__":
    main(sys.argv[1])
