"""Figures of a 2-D `granflow runout` (output dir): the peak-depth map with the release and
deposit outlines over the bed's contours, and the thalweg profile (bed elevation and peak depth
along the line of deepest peak flow down the fall line)."""
import os
import sys

from figlib import crop_limits, plt, save
import h5py
import numpy as np


def depth_unit(values_m):
    """Millimetres below 0.5 m, metres above."""
    top = float(np.nanmax(values_m)) if values_m.size else 0.0
    return (1e3, "mm") if top < 0.5 else (1.0, "m")


def main(d):
    with h5py.File(os.path.join(d, "runout.h5"), "r") as f:
        x, y, z = f["/mesh/x"][:], f["/mesh/y"][:], f["/mesh/z"][:]
        peak, speed = f["/peak/depth"][:], f["/peak/speed"][:]
        h0, h1 = f["/initial/h"][:], f["/deposit/h"][:]
        t_end = f["/snapshots/t"][-1]
        surface = f.attrs["surface"]
        surface = surface.decode() if isinstance(surface, bytes) else str(surface)
    scale, unit = depth_unit(peak)
    dx = x[1] - x[0]
    extent = [x[0] - dx / 2, x[-1] + dx / 2, y[0] - dx / 2, y[-1] + dx / 2]
    wet = peak > 0
    xlim, ylim = crop_limits(wet, x, y, 5)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), constrained_layout=True)
    for ax, field, label, s in ((axes[0], peak, f"peak flow thickness ({unit}, normal to the bed)", scale),
                                (axes[1], speed, "peak speed along the bed (m/s)", 1.0)):
        shown = np.where(wet, field * s, np.nan)
        im = ax.imshow(shown, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
        ax.contour(x, y, z, levels=12, colors="0.6", linewidths=0.5)
        ax.contour(x, y, h0, levels=[1e-9], colors="white", linewidths=1.2)
        ax.contour(x, y, h1, levels=[max(1e-3 * h0.max(), 1e-12)], colors="tab:red", linewidths=1.0)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        fig.colorbar(im, ax=ax, shrink=0.85, label=label)
    axes[0].set_title("peak thickness; release (white), deposit at the end (red)", fontsize=9)
    axes[1].set_title(f"peak speed; bed contours grey; to t = {t_end:.3g} s", fontsize=9)
    fig.suptitle(surface, fontsize=9)
    save(fig, os.path.join(d, "peak_depth.png"))

    # Thalweg: per grid column along x, the row of deepest peak flow (for a fall line near the x
    # axis; the figure says which row it follows).
    cols = np.nonzero(wet.any(axis=0))[0]
    fig, ax = plt.subplots(figsize=(8, 3.6), constrained_layout=True)
    if cols.size:
        rows = peak[:, cols].argmax(axis=0)
        xs = x[cols]
        zb = z[rows, cols]
        ax.plot(xs, zb, "k-", lw=1, label="bed along the thalweg")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("bed elevation z (m)")
        ax2 = ax.twinx()
        ax2.fill_between(xs, 0, h0[rows, cols] * scale, color="0.8", label="release")
        ax2.plot(xs, peak[rows, cols] * scale, "tab:blue", label="peak thickness")
        ax2.plot(xs, h1[rows, cols] * scale, "tab:red", label="thickness at the end")
        ax2.set_ylabel(f"thickness ({unit}, normal to the bed)")
        ax2.set_ylim(bottom=0)
        ax.set_zorder(ax2.get_zorder() + 1)  # the bed line above the filled release
        ax.patch.set_visible(False)
        lines = ax.get_legend_handles_labels()
        lines2 = ax2.get_legend_handles_labels()
        ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="upper right")
        ax.set_title("thalweg: in each column the cell of deepest peak flow", fontsize=9)
    save(fig, os.path.join(d, "thalweg.png"))


if __name__ == "__main__":
    main(sys.argv[1])
