"""Figures of a 2-D `granflow compare` (output dir): the exceedance-probability map of each AR
(the fraction of the Monte Carlo samples whose peak depth passed the threshold) over a hillshade
of the bed, with the nominal run's footprint; and the path quantities against AR with their
5-95 % bands."""
import os
import sys

from figlib import crop_limits, hillshade, plt, save
import h5py
import numpy as np


def main(d):
    with h5py.File(os.path.join(d, "compare.h5"), "r") as f:
        x, y, z = f["/mesh/x"][:], f["/mesh/y"][:], f["/mesh/z"][:]
        inside = f["/mesh/inside"][:] > 0
        h0 = f["/initial/h"][:]
        ars = f["/AR"][:]
        thr = float(f.attrs["threshold_m"])
        runs = {}
        for a in ars:
            g = f[f"/runs/AR_{a:.2f}"]
            runs[a] = (g["exceedance"][:], g["peak_depth"][:])
        nominal = {k: f["/nominal/" + k][:] for k in ("reach_length_m", "angle_of_reach_deg", "travel_angle_deg")}
        samples = {k: f["/samples/" + k][:] for k in nominal}
        how = f.attrs["uncertainty"]
        how = how.decode() if isinstance(how, bytes) else str(how)
    dx = x[1] - x[0]
    extent = [x[0] - dx / 2, x[-1] + dx / 2, y[0] - dx / 2, y[-1] + dx / 2]
    shade = np.where(inside, hillshade(z, dx), np.nan)
    reached = np.zeros_like(z, dtype=bool)
    for e, p in runs.values():
        reached |= (e > 0) | (p > thr)
    xlim, ylim = crop_limits(reached, x, y, 8)
    aspect = (ylim[1] - ylim[0]) / max(xlim[1] - xlim[0], 1e-9)
    w = 3.4
    fig, axes = plt.subplots(1, len(ars), figsize=(w * len(ars), min(w * aspect + 1.3, 11)), constrained_layout=True,
                             squeeze=False)
    for ax, a in zip(axes[0], ars):
        e, p = runs[a]
        ax.imshow(shade, origin="lower", extent=extent, cmap="gray", vmin=0, vmax=1, interpolation="bilinear")
        im = ax.imshow(np.where(e > 0, e, np.nan), origin="lower", extent=extent, cmap="magma_r", vmin=0, vmax=1,
                       interpolation="nearest", alpha=0.85)
        ax.contour(x, y, p, levels=[thr], colors="tab:cyan", linewidths=0.8)
        ax.contour(x, y, h0, levels=[1e-9], colors="white", linewidths=1.0)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        ax.set_title(f"AR {a:g}", fontsize=10)
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.6, location="bottom",
                 label=f"probability that the peak depth exceeds {thr:g} m")
    fig.suptitle(f"exceedance over the samples; nominal footprint cyan, release white\n{how}", fontsize=8)
    save(fig, os.path.join(d, "compare_exceedance.png"))

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for ax, (key, label) in zip(axes, (("reach_length_m", "reach along the path (m)"),
                                       ("angle_of_reach_deg", "angle (deg)"))):
        s = samples[key]
        lo, hi = np.percentile(s, 5, axis=1), np.percentile(s, 95, axis=1)
        ax.fill_between(ars, lo, hi, color="tab:blue", alpha=0.25, label="samples 5-95 %")
        ax.plot(ars, nominal[key], "o-", color="tab:blue", label="nominal" if key == "reach_length_m" else "angle of reach")
        if key == "angle_of_reach_deg":
            t = samples["travel_angle_deg"]
            ax.fill_between(ars, np.percentile(t, 5, axis=1), np.percentile(t, 95, axis=1), color="tab:red", alpha=0.2)
            ax.plot(ars, nominal["travel_angle_deg"], "s-", color="tab:red", label="travel angle (centre of mass)")
        ax.set_xlabel("aspect ratio AR")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    fig.suptitle("path quantities against particle shape", fontsize=9)
    save(fig, os.path.join(d, "compare_reach.png"))


if __name__ == "__main__":
    main(sys.argv[1])
