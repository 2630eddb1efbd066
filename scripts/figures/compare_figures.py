"""Figures of `granflow compare` (output dir): deposits by AR, front against time by AR,
runout against AR with its Monte Carlo band."""
import os
import sys

import numpy as np

from figlib import ar_colors, plt, read_csv, save


def main(d):
    dep = read_csv(os.path.join(d, "compare_deposits.csv"))
    fr = read_csv(os.path.join(d, "compare_fronts.csv"))
    cmp_ = read_csv(os.path.join(d, "compare.csv"))
    ars = list(cmp_["AR"])
    col = ar_colors(ars)

    fig, ax = plt.subplots(figsize=(8, 3.5))
    first = dep["AR"] == ars[0]
    ax.fill_between(dep["x"][first], 0, dep["h_initial"][first] * 1e3, color="0.85", label="release")
    wet = np.zeros_like(dep["x"][first], dtype=bool)
    for a in ars:
        m = dep["AR"] == a
        ax.plot(dep["x"][m], dep["deposit_depth"][m] * 1e3, color=col[a], label=f"AR {a:g}")
        wet |= dep["deposit_depth"][m] > 1e-3 * dep["deposit_depth"][m].max()
    wet |= dep["h_initial"][first] > 0
    xs = dep["x"][first][wet]
    ax.set_xlim(xs.min() - 0.05, xs.max() + 0.05)
    ax.set_xlabel("horizontal distance x (m)")
    ax.set_ylabel("deposit thickness (mm)")
    ax.set_title("deposits by aspect ratio (nominal calibration)")
    ax.legend(fontsize=7, ncol=2)
    save(fig, os.path.join(d, "compare_deposits.png"))

    fig, ax = plt.subplots(figsize=(6, 4))
    for a in ars:
        m = fr["AR"] == a
        ax.plot(fr["t"][m], fr["front_x"][m], color=col[a], label=f"AR {a:g}")
    ax.set_xscale("symlog", linthresh=0.1)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("front position x (m)")
    ax.set_title("front against time")
    ax.legend(fontsize=7)
    save(fig, os.path.join(d, "compare_fronts.png"))

    fig, ax = plt.subplots(figsize=(5.5, 4))
    ar = cmp_["AR"]
    ax.fill_between(ar, cmp_["runout_m_p05"], cmp_["runout_m_p95"], color="tab:blue", alpha=0.2,
                    label="5–95 % of Monte Carlo samples")
    ax.errorbar(ar, cmp_["runout_m"], yerr=cmp_["runout_m_sd"], fmt="o-", color="tab:blue",
                label="nominal ± 1 sd")
    ax.set_xlabel("aspect ratio AR")
    ax.set_ylabel("runout of the front (m)")
    ax.set_title("runout against particle elongation")
    ax.legend(fontsize=8)
    save(fig, os.path.join(d, "compare_runout.png"))


if __name__ == "__main__":
    main(sys.argv[1])
