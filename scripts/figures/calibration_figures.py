"""Figures of `granflow calibration DIR`: beta(AR) sigmoid, h_stop(theta) per AR, mu_b map."""
import os
import sys

from figlib import ar_colors, plt, read_csv, save
import numpy as np


def main(d):
    cal = read_csv(os.path.join(d, "calibration.csv"))
    beta = read_csv(os.path.join(d, "beta_sigmoid.csv"))

    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(beta["AR"], beta["beta"], "k-", label="Eq. 4, refit to the rows")
    ok = np.isfinite(beta["beta_err"])
    if ok.any():
        ax.fill_between(beta["AR"][ok], (beta["beta"] - 2 * beta["beta_err"])[ok],
                        (beta["beta"] + 2 * beta["beta_err"])[ok], color="0.8", label="±2σ (parameter covariance)")
    ax.plot(beta["AR"], beta["beta_published"], "--", color="tab:red", label="Eq. 4, published parameters")
    ax.errorbar(cal["AR"], cal["beta"], yerr=cal["beta_err"], fmt="o", color="tab:blue", label="calibration rows")
    ax.set_xlabel("aspect ratio AR")
    ax.set_ylabel(r"$\beta$ (slope of $Fr$ vs $h/h_{stop}$)")
    ax.legend(fontsize=8)
    ax.set_title(r"$\beta$(AR) sigmoid (paper Fig. 7a, Eq. 4)")
    save(fig, os.path.join(d, "beta_sigmoid.png"))

    hs = read_csv(os.path.join(d, "hstop_curves.csv"))
    ars = sorted(set(hs["AR"]))
    col = ar_colors(ars)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for a in ars:
        m = hs["AR"] == a
        ax.plot(hs["theta_deg"][m], hs["hstop"][m], color=col[a], label=f"AR {a:g}")
        e, h = hs["hstop_err"][m], hs["hstop"][m]
        # The band only where it is defined (no fill across the NaN at theta1) and on a log axis,
        # from the full covariance of (theta1, theta2, A) (the calibration's, or one rebuilt from
        # published marginal errors).
        ok = np.isfinite(e) & np.isfinite(h) & (h > 0)
        if ok.any():
            lo = np.where(ok, np.maximum(h - e, h / 20), np.nan)
            ax.fill_between(hs["theta_deg"][m], lo, np.where(ok, h + e, np.nan), where=ok, color=col[a],
                            alpha=0.15, lw=0)
    ax.set_yscale("log")
    ax.set_ylim(0.3, 60)
    ax.set_yticks([0.5, 1, 2, 5, 10, 20, 50])
    ax.set_yticklabels(["0.5", "1", "2", "5", "10", "20", "50"])
    ax.minorticks_off()
    ax.set_xlabel(r"$\theta$ (deg)")
    ax.set_ylabel(r"$h_{stop}/d$")
    ax.set_title(r"$h_{stop}(\theta)$, Eq. 1; bands ±1σ from the full covariance")
    ax.legend(fontsize=7, ncol=2)
    save(fig, os.path.join(d, "hstop_curves.png"))

    mu = read_csv(os.path.join(d, "mu_map.csv"))
    h = np.unique(mu["h"])
    fr = np.unique(mu["Fr"])
    z = mu["mu_b"].reshape(len(h), len(fr))
    fig, ax = plt.subplots(figsize=(5.5, 4))
    pc = ax.pcolormesh(fr, h, z, shading="auto", cmap="magma")
    cs = ax.contour(fr, h, z, colors="w", linewidths=0.6, levels=10)
    ax.clabel(cs, fontsize=6, fmt="%.3f")
    fig.colorbar(pc, ax=ax, label=r"$\mu_b$")
    ax.set_xlabel(r"$Fr = u/\sqrt{gh}$")
    ax.set_ylabel(r"$h/d$")
    with open(os.path.join(d, "mu_map.csv")) as f:
        law = [l[len("# law:"):].split(";")[0].strip() for l in f if l.startswith("# law:")]
    ax.set_title(r"$\mu_b(h, Fr)$" + (": " + law[0].split(" tan")[0] if law else ""), fontsize=9)
    save(fig, os.path.join(d, "mu_map.png"))


if __name__ == "__main__":
    main(sys.argv[1])
