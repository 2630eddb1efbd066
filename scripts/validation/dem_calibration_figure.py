#!/usr/bin/python3
"""The main job's lab release at AR 1 and 1.5 with granflow's own DEM calibration against the
embedded Table 2 (docs/validation/dem_calibration/dem_calibration.png): the nominal deposits on
the slope and the plane, and each AR's runout with its Monte Carlo spread (5-95 %).

    scripts/validation/dem_calibration_figure.py DIR   (DIR/compare_dem, DIR/compare_embedded from dem_calibration.sh)
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../figures"))
from figlib import np, plt, read_csv, save  # noqa: E402

LABELS = {"dem": "granflow's own DEM (AR 1 and AR 1.5 campaigns)", "embedded": "paper, Table 2 (embedded)"}
STYLES = {"dem": "-", "embedded": "--"}


def main():
    d = sys.argv[1]
    runs = {c: (read_csv(os.path.join(d, f"compare_{c}", "compare_deposits.csv")), read_csv(os.path.join(d, f"compare_{c}", "compare.csv")))
            for c in ("dem", "embedded")}
    ars = sorted(set(runs["dem"][1]["AR"]))
    colors = {ar: f"C{k}" for k, ar in enumerate(ars)}
    fig, (a, b) = plt.subplots(1, 2, figsize=(15, 4.6), gridspec_kw={"width_ratios": [2.3, 1]})
    dep0 = runs["dem"][0]
    m0 = dep0["AR"] == ars[0]
    a.plot(dep0["x"][m0], dep0["z"][m0], color="0.3", lw=1.0, label="bed")
    a.fill_between(dep0["x"][m0], dep0["z"][m0], dep0["z"][m0] + 10 * dep0["h_initial"][m0], color="0.85", label="release (×10)")
    for c, (dep, _) in runs.items():
        for ar in ars:
            m = dep["AR"] == ar
            a.plot(dep["x"][m], dep["z"][m] + 10 * dep["deposit_depth"][m], color=colors[ar], ls=STYLES[c], lw=1.4,
                   label=f"AR {ar:g}, {LABELS[c]}")
    a.set_xlabel("x (m)")
    a.set_ylabel("z (m); deposit depth ×10")
    a.set_title("deposits of the lab release (32° slope onto a plane), nominal calibration")
    reach = max(dep["x"][dep["deposit_depth"] > 0].max() for dep, _ in runs.values())
    a.set_xlim(0.0, reach + 0.25)
    a.legend(fontsize=7, loc="lower left")

    width = 0.35
    for k, (c, (_, tab)) in enumerate(runs.items()):
        x = np.arange(len(ars)) + (k - 0.5) * width
        val, lo, hi = tab["runout_m"], tab["runout_m_p05"], tab["runout_m_p95"]
        b.bar(x, val, width, color=[colors[ar] for ar in tab["AR"]], alpha=1.0 if c == "dem" else 0.45,
              hatch=None if c == "dem" else "//", edgecolor="k", lw=0.6, label=LABELS[c])
        b.errorbar(x, val, yerr=[val - lo, hi - val], fmt="none", ecolor="k", capsize=4, lw=1)
        for xi, v in zip(x, val):
            b.text(xi, v + 0.02, f"{v:.3f}", ha="center", va="bottom", fontsize=7)
    b.set_xticks(np.arange(len(ars)), [f"AR {ar:g}" for ar in ars])
    b.set_ylabel("runout (m; bars 5–95 % of the samples)")
    b.set_title("runout by calibration")
    b.set_ylim(0.0, 1.3 * max(tab["runout_m_p95"].max() for _, tab in runs.values()))
    b.legend(fontsize=7, loc="upper right")
    save(fig, os.path.join(d, "dem_calibration.png"))


if __name__ == "__main__":
    main()
