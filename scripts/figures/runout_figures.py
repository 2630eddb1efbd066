"""Figures of `granflow runout` (output dir): snapshots on the topography, deposit, envelopes."""
import os
import sys

from figlib import plt, read_csv, save, thickness_unit
import h5py
import numpy as np


def main(d):
    dep = read_csv(os.path.join(d, "deposit.csv"))
    x, z = dep["x"], dep["z"]
    th = np.radians(dep["theta_deg"])
    # Depth is normal to the bed: draw the free surface at (x - h sin, z + h cos).
    def surface(h):
        return x - h * np.sin(th), z + h * np.cos(th)

    exaggeration = 0.2 * (x.max() - x.min()) / max(dep["peak_depth"].max(), 1e-12) / 10.0
    with h5py.File(os.path.join(d, "runout.h5"), "r") as f:
        t = f["/snapshots/t"][:]
        hs = f["/snapshots/h"][:]
    pick = np.unique(np.linspace(0, len(t) - 1, min(8, len(t))).astype(int))
    cmap = plt.get_cmap("plasma")
    scale, unit = thickness_unit(hs.max())
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 5.6), sharex=True, gridspec_kw={"height_ratios": [1.1, 1]})
    ax.plot(x, z, "k-", lw=1, label="bed")
    wet = np.zeros_like(x, dtype=bool)
    for k, i in enumerate(pick):
        c = cmap(k / max(1, len(pick) - 1) * 0.9)
        sx, sz = surface(exaggeration * hs[i])
        ax.plot(sx, sz, color=c, lw=1, label=f"t = {t[i]:.2f} s")
        # The thickness itself, against distance: what the side view can only exaggerate.
        bx.plot(x, hs[i] * scale, color=c, lw=1)
        wet |= hs[i] > 1e-3 * hs.max()
    ax.set_ylabel("elevation z (m)")
    ax.set_title(f"snapshots: free surface (top, thickness exaggerated ×{exaggeration:.0f}) and thickness (bottom)")
    ax.title.set_fontsize(9)
    ax.legend(fontsize=7, ncol=2)
    bx.set_xlabel("horizontal distance x (m)")
    bx.set_ylabel(f"thickness h ({unit}, normal to the bed)")
    if wet.any():
        lo, hi = x[wet].min(), x[wet].max()
        bx.set_xlim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
        # The side view over the same stretch of bed.
        seen = (x >= lo - 0.05 * (hi - lo)) & (x <= hi + 0.05 * (hi - lo))
        top = max((surface(exaggeration * hs[i])[1][seen]).max() for i in pick)
        bottom = z[seen].min()
        ax.set_ylim(bottom - 0.05 * (top - bottom), top + 0.05 * (top - bottom))
    fig.align_ylabels([ax, bx])
    save(fig, os.path.join(d, "snapshots.png"))

    fig, ax = plt.subplots(figsize=(7, 3))
    m = (dep["deposit_depth"] > 0) | (dep["h_initial"] > 0)
    lo, hi = (x[m].min(), x[m].max()) if m.any() else (x.min(), x.max())
    scale, unit = thickness_unit(max(dep["h_initial"].max(), dep["deposit_depth"].max()))
    ax.fill_between(x, 0, dep["h_initial"] * scale, color="0.8", label="release")
    ax.plot(x, dep["deposit_depth"] * scale, "tab:red", label="deposit")
    ax.set_xlim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
    ax.set_xlabel("horizontal distance x (m)")
    ax.set_ylabel(f"thickness h ({unit}, normal to the bed)")
    ax.legend(fontsize=8)
    ax.set_title("release and deposit")
    save(fig, os.path.join(d, "deposit.png"))

    fig, ax1 = plt.subplots(figsize=(7, 3))
    scale, unit = thickness_unit(dep["peak_depth"].max())
    ax1.plot(x, dep["peak_depth"] * scale, "tab:blue")
    ax1.set_ylabel(f"peak thickness ({unit})", color="tab:blue")
    ax2 = ax1.twinx()
    ax2.plot(x, dep["peak_speed"], "tab:orange")
    ax2.set_ylabel("peak speed (m/s)", color="tab:orange")
    ax1.set_xlabel("horizontal distance x (m)")
    ax1.set_title("hazard envelopes")
    save(fig, os.path.join(d, "envelopes.png"))


if __name__ == "__main__":
    main(sys.argv[1])
