"""Figures of `granflow fit --out DIR`: h_stop fits, Fr vs h/h_stop, PJFR, beta(AR) sigmoid
(paper Figs. 2, 3, 7a, 11a)."""
import os
import sys

from figlib import ar_colors, hstop, plt, read_csv, save
import h5py
import numpy as np


def band(f, p, cov, x, eps=1e-6):
    """One-sigma band of f(x; p) by the delta method with the full covariance."""
    y = f(x, p)
    g = []
    for k in range(len(p)):
        dp = np.array(p, dtype=float)
        step = eps * max(1.0, abs(dp[k]))
        dp[k] += step
        g.append((f(x, dp) - y) / step)
    g = np.array(g)
    return y, np.sqrt(np.maximum(np.einsum("ix,ij,jx->x", g, cov, g), 0.0))


def main(d):
    with h5py.File(os.path.join(d, "calibration.h5"), "r") as h5:
        hcov = h5["/calibration/hstop_covariance"][:]
        pjfr_beta = h5["/calibration/beta_pjfr"][:] if "/calibration/beta_pjfr" in h5 else None
        scov = h5["/sigmoid/covariance"][:] if "/sigmoid/covariance" in h5 else None
    cal = read_csv(os.path.join(d, "calibration.csv"))
    pts = read_csv(os.path.join(d, "steady_points.csv"))
    hp = read_csv(os.path.join(d, "hstop_points.csv"))
    ars = list(cal["AR"])
    col = ar_colors(ars)

    fig, ax = plt.subplots(figsize=(5.5, 4))
    for i, a in enumerate(ars):
        m = hp["AR"] == a
        ax.errorbar(hp["theta_stop_deg"][m], hp["H"][m], xerr=hp["theta_stop_err"][m], fmt="o", ms=3, color=col[a])
        th = np.linspace(cal["theta1"][i] + 0.05, min(cal["theta2"][i], 60.0), 300)
        y, e = band(lambda t, q: hstop(t, *q), [cal["theta1"][i], cal["theta2"][i], cal["A"][i]], hcov[i], th)
        ax.plot(th, y, color=col[a], label=f"AR {a:g}")
        # Near theta1 h_stop diverges and the linearised band stops meaning anything (its error
        # exceeds the value): draw it only where it is smaller than the curve.
        ax.fill_between(th, y - e, y + e, where=e < y, color=col[a], alpha=0.15, lw=0)
    ax.set_ylim(0, 1.1 * max(hp["H"]))
    ax.set_xlabel(r"$\theta$ (deg)")
    ax.set_ylabel(r"$h_{stop}/d$")
    ax.set_title("h_stop data and Eq. 1 fits, ±1σ bands (paper Fig. 2a, d)")
    ax.legend(fontsize=7, ncol=2)
    save(fig, os.path.join(d, "hstop.png"))

    fig, ax = plt.subplots(figsize=(5.5, 4))
    for i, a in enumerate(ars):
        m = pts["AR"] == a
        ax.errorbar(pts["h_over_hstop"][m], pts["Fr"][m], yerr=pts["Fr_err"][m], fmt="o", ms=3, color=col[a])
        x = np.linspace(0, max(pts["h_over_hstop"][m]) * 1.05, 10)
        g = cal["gamma"][i] if "gamma" in cal else 0.0
        ax.plot(x, cal["beta"][i] * x - g, color=col[a], label=rf"AR {a:g}: $\beta$={cal['beta'][i]:.3f}")
    ax.set_xlabel(r"$h/h_{stop}$")
    ax.set_ylabel(r"$Fr = u/\sqrt{gh}$")
    ax.set_title("Pouliquen flow rule, Eq. 2 (paper Figs. 2c, 3a)")
    ax.legend(fontsize=7, ncol=2)
    save(fig, os.path.join(d, "froude.png"))

    fig, ax = plt.subplots(figsize=(5.5, 4))
    for i, a in enumerate(ars):
        m = pts["AR"] == a
        ax.errorbar(pts["pjfr_x"][m], pts["Fr"][m], yerr=pts["Fr_err"][m], fmt="o", ms=3, color=col[a])
        if pjfr_beta is not None:
            x = np.linspace(0, max(pts["pjfr_x"][m]) * 1.05, 10)
            ax.plot(x, pjfr_beta[i] * x, color=col[a], label=rf"AR {a:g}: $\beta_{{PJFR}}$={pjfr_beta[i]:.3f}")
    ax.set_xlabel(r"$h\tan^2\theta/(h_{stop}\tan^2\theta_1)$")
    ax.set_ylabel(r"$Fr$")
    ax.set_title("PJFR, Eq. 9 (paper Fig. 11a)")
    ax.legend(fontsize=7, ncol=2)
    save(fig, os.path.join(d, "pjfr.png"))

    sig_path = os.path.join(d, "sigmoid.csv")
    if os.path.exists(sig_path):
        s = read_csv(sig_path)
        a0, a1, a2, p = s["A0"][0], s["A1"][0], s["A2"][0], s["p"][0]
        ar = np.linspace(min(ars), max(ars), 300)
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.errorbar(cal["AR"], cal["beta"], yerr=cal["beta_err"], fmt="o", label="fitted per AR")

        def sigmoid(x, q):
            return q[2] + (q[1] - q[2]) / (1 + (x / q[0]) ** q[3])
        y, e = band(sigmoid, [a0, a1, a2, p], scov, ar) if scov is not None else (sigmoid(ar, [a0, a1, a2, p]), 0 * ar)
        ax.fill_between(ar, y - e, y + e, color="0.8", lw=0, label="±1σ (parameter covariance)")
        ax.plot(ar, y, "k-", label=rf"Eq. 4: $A_0$={a0:.3f} $A_1$={a1:.3f} $A_2$={a2:.3f} $p$={p:.1f}")
        ax.set_xlabel("AR")
        ax.set_ylabel(r"$\beta$")
        ax.set_title(r"$\beta$(AR) sigmoid (paper Fig. 7a)")
        ax.legend(fontsize=7)
        save(fig, os.path.join(d, "beta_sigmoid.png"))


if __name__ == "__main__":
    main(sys.argv[1])
