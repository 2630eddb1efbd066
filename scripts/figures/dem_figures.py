"""Figures of `granflow dem` (output dir): the time series, and a side view of the last
snapshot coloured by the velocity along the slope."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from figlib import chute_title, plt, save  # noqa: E402
import granflow_dem  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402


def main(d):
    run = granflow_dem.load(os.path.join(d, "dem.h5"))
    ts = run["time_series"]
    title = chute_title(run["attributes"])
    fig, axes = plt.subplots(3, 1, figsize=(7, 5.8), sharex=True)
    names = ["pluviation", "acceleration", r"flow at $\theta$"]
    for ax, key, label in zip(axes, ["kinetic_energy", "u", "h"], ["KE per particle\n($m g d$)", "mean $u$\n" + r"($\sqrt{gd}$)", r"$h$ ($d$)"]):
        for ph in range(3):
            m = ts["phase"] == ph
            if m.any():
                ax.plot(ts["t"][m], ts[key][m], lw=1, label=names[ph])
        ax.set_ylabel(label)
    axes[0].set_yscale("log")
    axes[0].set_title(f"{title}: pluviation, acceleration, flow", fontsize=10)
    axes[0].legend(fontsize=7)
    axes[2].set_xlabel(r"$t$ ($\tau$)")
    save(fig, os.path.join(d, "timeseries.png"))

    pos, vel, r = run["position"][-1], run["velocity"][-1], run["radius"]
    flowing = ~run["fixed"]
    fig, ax = plt.subplots(figsize=(9, 4))
    order = pos[:, 1].argsort()  # draw back to front
    patches = [Circle((pos[i, 0], pos[i, 2]), r[i]) for i in order]
    col = PatchCollection(patches, cmap="viridis", edgecolor="none")
    values = vel[order, 0]
    col.set_array(values)
    span = values[flowing[order]]
    if span.size:
        col.set_clim(span.min(), max(span.max(), span.min() + 1e-9))
    ax.add_collection(col)
    ax.set_xlim(0, run["box"][0])
    ax.set_ylim(-1.6, max(pos[flowing, 2].max() + 1.0, 2.0) if flowing.any() else 2.0)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x$ ($d$)")
    ax.set_ylabel(r"$z$ ($d$)")
    ax.set_title(rf"{title}: side view at $t$ = {run['time'][-1]:.1f} $\tau$", fontsize=10)
    fig.colorbar(col, ax=ax, label=r"$u_x$ ($\sqrt{gd}$)", shrink=0.8)
    save(fig, os.path.join(d, "side_view.png"))


if __name__ == "__main__":
    main(sys.argv[1])
