"""Figures of a 2-D `granflow runout` on a raster DEM (output dir): the hazard maps (peak depth,
peak speed, peak pressure, arrival time, deposit) over a hillshade of the DEM with the release
outline and the path; and the profile along the path with the peak depth and the angle of reach."""
import csv
import os
import sys

from figlib import crop_limits, hillshade, plt, save
import h5py
import numpy as np


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def read_summary(d):
    out = {}
    with open(os.path.join(d, "summary.csv")) as f:
        for row in csv.reader(line for line in f if not line.startswith("#")):
            if len(row) == 2 and row[0] != "key":
                out[row[0]] = float(row[1])
    return out


def main(d):
    with h5py.File(os.path.join(d, "runout.h5"), "r") as f:
        x, y, z = f["/mesh/x"][:], f["/mesh/y"][:], f["/mesh/z"][:]
        inside = f["/mesh/inside"][:] > 0
        fields = [
            (f["/peak/depth"][:], "peak thickness (m)", "viridis"),
            (f["/peak/speed"][:], "peak speed (m/s)", "plasma"),
            (f["/peak/pressure"][:], "peak pressure (kPa)", "inferno"),
            (f["/peak/arrival_time"][:], "arrival time (s)", "cividis"),
            (f["/deposit/h"][:], "deposit thickness (m)", "viridis"),
        ]
        rx, ry = f["/terrain/release_x"][:], f["/terrain/release_y"][:]
        rstart = f["/terrain/release_ring_start"][:].astype(int)
        px, py = f["/terrain/path_x"][:], f["/terrain/path_y"][:]
        crs = text(f["/terrain"].attrs["crs"])
        law = text(f.attrs["friction_law"])
        threshold = float(f["/terrain"].attrs["depth_threshold_m"])
    dx = x[1] - x[0]
    extent = [x[0] - dx / 2, x[-1] + dx / 2, y[0] - dx / 2, y[-1] + dx / 2]
    zf = np.where(inside, z, np.nan)
    shade = np.where(inside, hillshade(z, dx), np.nan)
    reached = fields[0][0] > threshold
    # The view: what the flow reached and the deposit (the whole grid if the flow reached nothing).
    xlim, ylim = crop_limits((reached | (fields[4][0] > 0)) if reached.any() else reached, x, y, 15)
    aspect = (ylim[1] - ylim[0]) / max(xlim[1] - xlim[0], 1e-9)
    width = 3.3
    fig, axes = plt.subplots(1, len(fields), figsize=(width * len(fields), min(width * aspect + 1.2, 11)),
                             constrained_layout=True)
    ends = list(rstart[1:]) + [len(rx)]
    for ax, (field, label, cmap) in zip(axes, fields):
        ax.imshow(shade, origin="lower", extent=extent, cmap="gray", vmin=0, vmax=1, interpolation="bilinear")
        ax.contour(x, y, zf, levels=np.arange(np.floor(np.nanmin(zf) / 100) * 100, np.nanmax(zf) + 100, 100),
                   colors="0.35", linewidths=0.3)
        shown = np.where(reached if "deposit" not in label else field > threshold, field, np.nan)
        im = ax.imshow(shown, origin="lower", extent=extent, cmap=cmap, interpolation="nearest", alpha=0.85)
        for a, b in zip(rstart, ends):
            ax.plot(rx[a:b], ry[a:b], color="white", lw=1.2)
        ax.plot(px, py, color="tab:cyan", lw=0.8, ls="--")
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        ax.set_title(label, fontsize=9)
        fig.colorbar(im, ax=ax, shrink=0.6, location="bottom", pad=0.03)
    axes[0].set_ylabel(f"northing (m, {crs})", fontsize=7)
    fig.suptitle(f"{law}\nrelease outline white, path cyan dashed, 100 m contours; coloured where h > {threshold:g} m",
                 fontsize=8)
    save(fig, os.path.join(d, "hazard_maps.png"))

    # The profile along the path.
    rows = []
    with open(os.path.join(d, "path_profile.csv")) as f:
        reader = csv.DictReader(line for line in f if not line.startswith("#"))
        rows = [{k: float(v) for k, v in r.items()} for r in reader]
    s = np.array([r["s"] for r in rows])
    zb = np.array([r["z"] for r in rows])
    peak = np.array([r["peak_depth_across"] for r in rows])
    dep = np.array([r["deposit_depth_across"] for r in rows])
    summ = read_summary(d)
    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    ax.plot(s, zb, "k-", lw=1, label="bed under the path")
    top_s, top_z = summ["release_top_along_m"], summ["release_top_z_m"]
    reach_s, reach_z = summ["reach_along_m"], summ["reach_z_m"]
    ax.plot([top_s, reach_s], [top_z, reach_z], "tab:green", lw=1, ls="--",
            label=f"angle of reach {summ['angle_of_reach_deg']:.1f} deg")
    ax.plot([top_s], [top_z], "v", color="tab:green")
    ax.plot([reach_s], [reach_z], "o", color="tab:green")
    ax.set_xlabel("horizontal distance along the path (m)")
    ax.set_ylabel("elevation (m)")
    ax2 = ax.twinx()
    ax2.fill_between(s, 0, peak, color="tab:blue", alpha=0.35, label="peak thickness (largest across the flow)")
    ax2.plot(s, dep, "tab:red", lw=1, label="deposit thickness (largest across)")
    ax2.set_ylabel("thickness (m, normal to the bed)")
    ax2.set_ylim(0, max(3 * np.nanmax(peak), 1e-6))
    ax.set_zorder(ax2.get_zorder() + 1)
    ax.patch.set_visible(False)
    l1, l2 = ax.get_legend_handles_labels(), ax2.get_legend_handles_labels()
    ax.legend(l1[0] + l2[0], l1[1] + l2[1], fontsize=8, loc="upper right")
    ax.set_title(f"travel angle of the centre of mass {summ['travel_angle_deg']:.1f} deg; "
                 f"{100 * summ['outflow_fraction']:.1f} % of the release left the domain", fontsize=9)
    save(fig, os.path.join(d, "path_profile.png"))


if __name__ == "__main__":
    main(sys.argv[1])
