"""Figures of `granflow steady` (output dir): the approach to steady state with the averaging
window; with profiles, the layer profiles (paper Fig. 5) and omega_y against the shear rate
(paper Fig. 6)."""
import os
import sys

from figlib import STEADY_STATUS, chute_title, chute_value, plt, read_csv, save
import h5py
import numpy as np


def main(d):
    ts = read_csv(os.path.join(d, "steady_timeseries.csv"))
    with h5py.File(os.path.join(d, "steady.h5"), "r") as f:
        status = f.attrs["status"]
        status = status.decode() if isinstance(status, bytes) else str(status)
        title = chute_title(f.attrs)
        theta = chute_value(f.attrs, "theta_deg")
        a0, a1 = float(f.attrs["average_start_tau"]), float(f.attrs["average_end_tau"])
        prof = {k: f["/profiles/" + k][:] for k in f["/profiles"]} if "/profiles" in f else None
        kw = float(f["/profiles"].attrs["k_omega"]) if prof is not None else None
        orient = None
        if "/orientation" in f:
            g = f["/orientation"]
            orient = {k: g[k][:] for k in g}
            orient.update({k: float(v) for k, v in g.attrs.items()})
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 4.5), sharex=True)
    ax1.plot(ts["t"], ts["u"], "tab:blue", lw=1)
    ax2.plot(ts["t"], ts["h"], "tab:red", lw=1)
    for ax in (ax1, ax2):
        if a1 > a0:
            ax.axvspan(a0, a1, color="0.85", label="averaging window")
    ax1.set_ylabel(r"mean $u$ ($\sqrt{gd}$)")
    ax2.set_ylabel(r"$h = 2\langle z\rangle$ ($d$)")
    ax2.set_xlabel(r"time at $\theta$ ($\tau$)")
    ax1.set_title(f"{title}: approach to steady state ({STEADY_STATUS.get(status, status)})")
    if a1 > a0:
        ax1.legend(fontsize=8)
    save(fig, os.path.join(d, "steady_timeseries.png"))
    if prof is None:
        return
    z, inc = prof["z"], None
    p = read_csv(os.path.join(d, "profiles.csv"))
    inc = p["included"] > 0.5
    fig, axes = plt.subplots(1, 4, figsize=(11, 3.8), sharey=True)
    for ax, key, label in zip(axes, ["u", "phi", "omega_y", "mu"],
                              [r"$u$ ($\sqrt{gd}$)", r"volume fraction $\phi$", r"$\omega_y$ ($1/\tau$)", r"$\mu = |\sigma_{xz}|/\sigma_{zz}$"]):
        err = prof.get(key + "_err")  # absent in files written before the error bars
        ax.errorbar(prof[key], z, xerr=err, fmt="k.-", lw=1, elinewidth=0.8, capsize=2)
        ax.plot(prof[key][inc], z[inc], "o", mfc="none", mec="tab:blue", mew=1.5, ms=8, zorder=3, label="used in summaries")
        ax.set_xlabel(label)
    if theta is not None:
        # A steady uniform flow carries the slope's weight: sigma_xz / sigma_zz = tan(theta).
        line = axes[3].axvline(np.tan(np.radians(theta)), color="tab:red", ls="--", lw=1, label=r"$\tan\theta$")
        axes[3].legend(handles=[line], fontsize=7)
    axes[0].set_ylabel(r"$z$ ($d$)")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{title}: layer profiles ({STEADY_STATUS.get(status, status)}; ±1 standard error)", fontsize=10)
    save(fig, os.path.join(d, "profiles.png"))
    fig, ax = plt.subplots(figsize=(4.5, 4))
    g, w = prof["gamma_dot"], prof["omega_y"]
    ax.plot(g[inc], w[inc], "o", color="tab:blue", label="layers")
    gg = np.linspace(0, max(g.max(), 1e-12), 10)
    ax.plot(gg, kw * gg, "k-", label=rf"$k_\omega$ = {kw:.3f}")
    ax.plot(gg, 0.5 * gg, "k:", label=r"$\omega_y = \dot\gamma/2$")
    ax.set_xlabel(r"$\dot\gamma$ ($1/\tau$)")
    ax.set_ylabel(r"$\omega_y$ ($1/\tau$)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    save(fig, os.path.join(d, "omega_gamma.png"))
    if orient is not None:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.5), sharey=True)
        a = orient["angle_deg"]
        w = a[1] - a[0]
        a1.bar(a, orient["pdf_alpha_xz"], width=w, color="tab:blue")
        a1.set_title(rf"$\alpha_{{xz}}$: mean {orient['mean_alpha_xz_deg']:.1f}°, S = {orient['S_xz']:.2f}")
        a2.bar(a, orient["pdf_alpha_xy"], width=w, color="tab:green")
        a2.set_title(rf"$\alpha_{{xy}}$: mean {orient['mean_alpha_xy_deg']:.1f}°, S = {orient['S_xy']:.2f}")
        for ax, lab in ((a1, r"$\alpha_{xz}$ (deg)"), (a2, r"$\alpha_{xy}$ (deg)")):
            ax.set_xlabel(lab)
            ax.set_xlim(-90, 90)
        a1.set_ylabel("PDF (1/deg)")
        fig.suptitle(f"{title}: rod directors", fontsize=10)
        save(fig, os.path.join(d, "orientation.png"))


if __name__ == "__main__":
    main(sys.argv[1])
