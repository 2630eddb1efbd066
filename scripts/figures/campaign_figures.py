"""Figures of `granflow campaign run` in the style of the paper's Figs. 2 and 3, with the paper's
Table 2 (dashed) beside the campaign's own fit (solid):
  campaign_fig2_ar<AR>.png  per AR: (a) h_stop(theta) data and Eq. 1, (b) u/sqrt(gd) against h/d
                            by angle, (c) Fr against h/h_stop with Eq. 2;
  campaign_fig3.png         all AR: (a) h_stop curves, (b) Fr against h/h_stop, (c) theta1(AR),
                            (d) beta(AR).
Usage: campaign_figures.py CAMPAIGN_DIR (it holds calibration.csv, steady_points.csv,
hstop_points.csv and table2_reference.csv)."""
import os
import sys

from figlib import ar_colors, hstop, plt, read_csv, save
import numpy as np


def row(table, ar):
    """Index of the row of `table` at this AR, or None."""
    idx = np.where(np.abs(table["AR"] - ar) < 1e-9)[0]
    return int(idx[0]) if len(idx) else None


def curve(ax, cal, i, color, style, label, theta_max):
    t1, t2, a = cal["theta1"][i], cal["theta2"][i], cal["A"][i]
    th = np.linspace(t1 + 0.02, min(t2, theta_max) - 1e-6, 400)
    ax.plot(th, hstop(th, t1, t2, a), style, color=color, lw=1.3, label=label)


def fig2(d, cal, ref, pts, hp, ar, color):
    i, j = row(cal, ar), row(ref, ar)
    fig, axs = plt.subplots(1, 3, figsize=(13, 3.9))
    m = np.abs(hp["AR"] - ar) < 1e-9
    ax = axs[0]
    ax.errorbar(hp["theta_stop_deg"][m], hp["H"][m], xerr=hp["theta_stop_err"][m], fmt="o", ms=4, color=color,
                capsize=2, label="campaign: h_stop runs")
    theta_max = max(hp["theta_stop_deg"][m].max() + 4.0, cal["theta1"][i] + 6.0)
    curve(ax, cal, i, color, "-", f"Eq. 1 fit: θ1 = {cal['theta1'][i]:.2f}°", theta_max)
    if j is not None:
        curve(ax, ref, j, "0.35", "--", f"Table 2: θ1 = {ref['theta1'][j]:.2f}°", theta_max)
    ax.set_ylim(0, 1.25 * hp["H"][m].max())
    ax.set_xlabel("θ (deg)")
    ax.set_ylabel(r"$h_{stop}/d$")
    ax.set_title(f"(a) AR {ar:g}: h_stop(θ) (paper Fig. 2a, d)")
    ax.legend(fontsize=7)

    m = np.abs(pts["AR"] - ar) < 1e-9
    ax = axs[1]
    thetas = sorted(set(pts["theta_deg"][m]))
    cmap = plt.get_cmap("plasma")
    for k, th in enumerate(thetas):
        mm = m & (pts["theta_deg"] == th)
        ax.plot(pts["h"][mm], pts["u"][mm], "o", ms=4, color=cmap(0.85 * k / max(1, len(thetas) - 1)), label=f"θ = {th:g}°")
    ax.set_xlabel("h/d")
    ax.set_ylabel(r"$u/\sqrt{gd}$")
    ax.set_title("(b) mean velocity (paper Fig. 2b, e)")
    ax.legend(fontsize=7)

    ax = axs[2]
    ax.errorbar(pts["h_over_hstop"][m], pts["Fr"][m], yerr=pts["Fr_err"][m], fmt="o", ms=4, color=color, capsize=2,
                label="campaign: steady runs")
    x = np.linspace(0.0, 1.08 * pts["h_over_hstop"][m].max(), 10)
    g = cal["gamma"][i] if "gamma" in cal else 0.0
    ax.plot(x, cal["beta"][i] * x - g, "-", color=color, label=f"Eq. 2 fit: β = {cal['beta'][i]:.3f} ± {cal['beta_err'][i]:.3f}")
    if j is not None:
        ax.plot(x, ref["beta"][j] * x, "--", color="0.35", label=f"Table 2: β = {ref['beta'][j]:.3f}")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.set_xlabel(r"$h/h_{stop}$ (campaign's h_stop)")
    ax.set_ylabel(r"$Fr = u/\sqrt{gh}$")
    ax.set_title("(c) Pouliquen flow rule (paper Fig. 2c, f)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, os.path.join(d, f"campaign_fig2_ar{ar:.2f}.png"))


def fig3(d, cal, ref, pts, hp, col):
    ars = list(cal["AR"])
    fig, axs = plt.subplots(2, 2, figsize=(10, 7.6))
    ax = axs[0, 0]
    theta_max = max(hp["theta_stop_deg"].max() + 4.0, max(cal["theta1"]) + 6.0)
    for i, a in enumerate(ars):
        m = np.abs(hp["AR"] - a) < 1e-9
        ax.errorbar(hp["theta_stop_deg"][m], hp["H"][m], xerr=hp["theta_stop_err"][m], fmt="o", ms=3, color=col[a], capsize=2)
        curve(ax, cal, i, col[a], "-", f"AR {a:g}", theta_max)
        j = row(ref, a)
        if j is not None:
            curve(ax, ref, j, col[a], "--", None, theta_max)
    ax.set_ylim(0, 1.25 * hp["H"].max())
    ax.set_xlabel("θ (deg)")
    ax.set_ylabel(r"$h_{stop}/d$")
    ax.set_title("(a) h_stop: campaign (solid), Table 2 (dashed)")
    ax.legend(fontsize=7, ncol=2)
    ax = axs[0, 1]
    for i, a in enumerate(ars):
        m = np.abs(pts["AR"] - a) < 1e-9
        ax.errorbar(pts["h_over_hstop"][m], pts["Fr"][m], yerr=pts["Fr_err"][m], fmt="o", ms=3, color=col[a], capsize=2)
        x = np.linspace(0.0, 1.08 * pts["h_over_hstop"][m].max(), 10)
        ax.plot(x, cal["beta"][i] * x, "-", color=col[a], label=f"AR {a:g}")
        j = row(ref, a)
        if j is not None:
            ax.plot(x, ref["beta"][j] * x, "--", color=col[a])
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.set_xlabel(r"$h/h_{stop}$")
    ax.set_ylabel(r"$Fr$")
    ax.set_title("(b) Fr = β h/h_stop: campaign (solid), Table 2 (dashed)")
    ax.legend(fontsize=7, ncol=2)
    for ax, key, label, title in ((axs[1, 0], "theta1", r"$\theta_1$ (deg)", "(c) θ1(AR) (paper Fig. 3c)"),
                                  (axs[1, 1], "beta", r"$\beta$", "(d) β(AR) (paper Fig. 3d)")):
        ax.plot(ref["AR"], ref[key], "s--", color="0.45", ms=4, label="Table 2")
        ax.errorbar(cal["AR"], cal[key], yerr=cal[key + "_err"], fmt="o", color="C3", capsize=3, label="campaign (±1 s.e.)")
        # The axis spans the values; an error bar larger than that (a parameter the data cannot
        # pin down, flagged by the fit) runs off it and is labelled.
        vals = np.concatenate([ref[key], cal[key]])
        lo, hi = vals.min(), vals.max()
        pad = 0.15 * (hi - lo) + 1e-3
        ax.set_ylim(lo - pad, hi + pad)
        for a, v, e in zip(cal["AR"], cal[key], cal[key + "_err"]):
            if e > 0.5 * (hi - lo + 2 * pad):
                ax.annotate(f"±{e:.3g} (unconstrained)", (a, v), textcoords="offset points", xytext=(6, -10), fontsize=7, color="C3")
        ax.set_xlabel("AR")
        ax.set_ylabel(label)
        ax.set_title(title)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, os.path.join(d, "campaign_fig3.png"))


def main(d):
    cal = read_csv(os.path.join(d, "calibration.csv"))
    ref = read_csv(os.path.join(d, "table2_reference.csv"))
    pts = read_csv(os.path.join(d, "steady_points.csv"))
    hp = read_csv(os.path.join(d, "hstop_points.csv"))
    col = ar_colors(list(cal["AR"]))
    for a in cal["AR"]:
        fig2(d, cal, ref, pts, hp, a, col[a])
    fig3(d, cal, ref, pts, hp, col)


if __name__ == "__main__":
    main(sys.argv[1])
