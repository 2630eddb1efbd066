#!/usr/bin/python3
"""The flow-rule validation figure of a campaign fit (docs/validation/campaign_ar1/fit/flowrule_validation.png):
granflow's h_stop points with its own Eq. 1 fit and the paper's (Table 2); each point's
theta_stop minus Eq. 1 with Table 2's parameters at its own H; and the steady points' Froude
numbers against h/h_stop with Table 2's h_stop and with granflow's own (Eq. 2).

    scripts/validation/flowrule_validation_figure.py FIT_DIR [AR] [TABLE2_CSV (default examples/data/paper_table2.csv)]
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../figures"))
from figlib import hstop, np, plt, read_csv, save, theta_stop  # noqa: E402


def main():
    d = sys.argv[1]
    ar = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    ref_path = sys.argv[3] if len(sys.argv) > 3 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "../../examples/data/paper_table2.csv")
    pts, cal, ref = read_csv(os.path.join(d, "hstop_points.csv")), read_csv(os.path.join(d, "calibration.csv")), read_csv(ref_path)
    flows = read_csv(os.path.join(d, "steady_points.csv"))
    m = pts["AR"] == ar
    H, th, err = pts["H"][m], pts["theta_stop_deg"][m], pts["theta_stop_err"][m]
    i, j = int(np.argmin(abs(cal["AR"] - ar))), int(np.argmin(abs(ref["AR"] - ar)))
    own = (cal["theta1"][i], cal["theta2"][i], cal["A"][i])
    paper = (ref["theta1"][j], ref["theta2"][j], ref["A"][j])

    fig, (a, b, c) = plt.subplots(1, 3, figsize=(16, 4.4))
    a.errorbar(th, H, xerr=err, fmt="o", ms=5, color="C3", zorder=5, label=f"granflow DEM, {m.sum()} points (settled H)")
    hmax = 1.15 * H.max()
    for p, s, lab, col in ((own, cal["theta1_err"][i], "granflow fit", "C0"), (paper, ref["theta1_err"][j], "paper, Table 2", "k")):
        x = np.linspace(theta_stop(hmax, *p), p[1], 400)
        a.plot(x, hstop(x, *p), color=col, ls="-" if col == "C0" else "--",
               label=f"{lab}: θ1 = {p[0]:.2f} ± {s:.2f}°, θ2 = {p[1]:.1f}°, A = {p[2]:.2f}")
        a.axvline(p[0], color=col, lw=0.6, ls=":")
    a.set_xlim(min(own[0], paper[0]) - 0.5, max(th) + 3.5)
    a.set_ylim(0, hmax)
    a.set_xlabel(r"$\theta$ (deg)")
    a.set_ylabel(r"$h_{stop}/d$")
    a.set_title(f"h_stop(θ), AR {ar:g}, paper preset (Eq. 1)")
    a.legend(fontsize=7, loc="center right")

    off = th - theta_stop(H, *paper)
    b.errorbar(H, off, yerr=err, fmt="o", ms=5, color="C3", zorder=5,
               label="θ_stop − Eq. 1 (Table 2) at the point's H (bar: half the final bracket)")
    hh = np.linspace(0.8 * H.min(), 1.05 * H.max(), 200)
    b.plot(hh, theta_stop(hh, *own) - theta_stop(hh, *paper), color="C0", label="granflow fit − Table 2")
    b.axhline(0.0, color="k", lw=0.8, ls="--")
    b.set_ylim(min(off.min(), -0.6) - 0.3, max(off.max(), 0.0) + 0.1)
    b.set_xlabel("H settled (d)")
    b.set_ylabel("offset (deg)")
    b.set_title(f"θ_stop against the paper's Eq. 1 (mean {off.mean():+.2f}°)")
    b.legend(fontsize=7, loc="lower right")

    f = flows["AR"] == ar
    fr, fr_err, th_s, h_s = flows["Fr"][f], flows["Fr_err"][f], flows["theta_deg"][f], flows["h"][f]
    x_paper, x_own = h_s / hstop(th_s, *paper), h_s / hstop(th_s, *own)
    beta_paper, beta_own = ref["beta"][j], cal["beta"][i]
    # Eq. 2 through the origin, least squares on Table 2's h_stop (what "beta against Table 2's h_stop" means)
    beta_fit = float(np.sum(x_paper * fr) / np.sum(x_paper * x_paper))
    xx = np.linspace(0.0, 1.08 * max(x_paper.max(), x_own.max()), 10)
    c.errorbar(x_paper, fr, yerr=fr_err, fmt="o", ms=5, color="C3", zorder=5, label=f"granflow, h_stop of Table 2: β = {beta_fit:.4f}")
    c.plot(xx, beta_paper * xx, "k--", label=f"paper, Table 2: β = {beta_paper:.3f}")
    c.errorbar(x_own, fr, yerr=fr_err, fmt="s", ms=4, mfc="none", color="C0", label=f"granflow, its own h_stop: β = {beta_own:.3f}")
    c.plot(xx, beta_own * xx, color="C0", lw=0.8)
    c.set_xlabel(r"$h/h_{stop}(\theta)$")
    c.set_ylabel(r"$Fr = u/\sqrt{gh}$")
    c.set_title(f"steady flows, Eq. 2 ({f.sum()} settled points)")
    c.legend(fontsize=7, loc="upper left")
    out = os.path.join(d, "flowrule_validation.png")
    save(fig, out)
    print(out)


if __name__ == "__main__":
    main()
