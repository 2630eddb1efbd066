"""Figures of `granflow compare` (output dir): deposits by AR, front against time by AR,
runout against AR with its Monte Carlo band."""
import os
import sys

from figlib import ar_colors, draw_parallel, plt, read_csv, readable_log, save, thickness_unit
import numpy as np


def main(d):
    dep = read_csv(os.path.join(d, "compare_deposits.csv"))
    fr = read_csv(os.path.join(d, "compare_fronts.csv"))
    cmp_ = read_csv(os.path.join(d, "compare.csv"))
    ars = list(cmp_["AR"])
    col = ar_colors(ars)

    # Curves that coincide (AR 2 and 3 share the plateau of beta(AR)) are told apart by dashes.
    styles = ["-", "--", "-.", ":"]
    sty = {a: styles[k % len(styles)] for k, a in enumerate(ars)}

    def deposits():
        draw_deposits(dep, ars, col, sty, os.path.join(d, "compare_deposits.png"))

    def fronts():
        draw_fronts(fr, cmp_, ars, col, sty, os.path.join(d, "compare_fronts.png"))

    def runout():
        draw_runout(cmp_, os.path.join(d, "compare_runout.png"))

    # The three figures in parallel: the command waits for them (about half the wall time of one
    # after another on two cores).
    draw_parallel(deposits, fronts, runout)


def draw_deposits(dep, ars, col, sty, path):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    first = dep["AR"] == ars[0]
    x0, z0 = dep["x"][first], dep["z"][first]
    # Thickness in mm for laboratory deposits, in m for field-scale ones.
    hmax = max(dep["deposit_depth"].max(), dep["h_initial"].max())
    scale, unit = thickness_unit(hmax)
    ax.fill_between(x0, 0, dep["h_initial"][first] * scale, color="0.85", label="release")
    wet = np.zeros_like(x0, dtype=bool)
    for a in ars:
        m = dep["AR"] == a
        ax.plot(dep["x"][m], dep["deposit_depth"][m] * scale, color=col[a], ls=sty[a], lw=1.4, label=f"AR {a:g}")
        wet |= dep["deposit_depth"][m] > 1e-3 * dep["deposit_depth"][m].max()
    wet |= dep["h_initial"][first] > 0
    xs = x0[wet]
    pad = 0.05 * (xs.max() - xs.min())
    ax.set_xlim(xs.min() - pad, xs.max() + pad)
    # The slope break: where the bed becomes horizontal (the runout plane begins).
    slope = np.abs(np.gradient(z0, x0))
    flat = np.nonzero(slope < 1e-3 * slope.max())[0]
    flat = flat[flat > np.argmax(slope)] if flat.size else flat
    if flat.size:
        xb = x0[flat[0]]
        ax.set_xlim(ax.get_xlim()[0], max(ax.get_xlim()[1], xb + pad))
        ax.axvline(xb, color="0.4", ls=(0, (4, 3)), lw=0.9)
        ax.text(xb, 0.97, "slope (shaded) | horizontal plane ", transform=ax.get_xaxis_transform(),
                va="top", ha="right", fontsize=7, color="0.3")
        ax.axvspan(ax.get_xlim()[0], xb, color="0.96", zorder=0)
    ax.set_xlabel("horizontal distance x (m)")
    ax.set_ylabel(f"deposit thickness ({unit}, normal to the bed)")
    ax.set_title("deposits by aspect ratio (nominal calibration)")
    ax.legend(fontsize=7, ncol=2, loc="upper left", bbox_to_anchor=(0.0, 0.93))
    save(fig, path)


def draw_fronts(fr, cmp_, ars, col, sty, path):
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for a in ars:
        m = (fr["AR"] == a) & (fr["t"] > 0)
        ax.plot(fr["t"][m], fr["front_x"][m], color=col[a], ls=sty[a], lw=1.4, label=f"AR {a:g}")
        # Where it stops, with the Monte Carlo spread: 5-95 % of the final front (vertical) and
        # +-1 sd of the time to rest (horizontal).
        k = list(cmp_["AR"]).index(a)
        start = fr["front_x"][fr["AR"] == a][0]
        t_stop, t_sd = cmp_["stop_time_s"][k], cmp_["stop_time_s_sd"][k]
        lo, hi = start + cmp_["runout_m_p05"][k], start + cmp_["runout_m_p95"][k]
        y = start + cmp_["runout_m"][k]
        ax.errorbar([t_stop], [y], yerr=[[max(y - lo, 0)], [max(hi - y, 0)]],
                    xerr=[[min(t_sd, 0.9 * t_stop)], [t_sd]], fmt="o", ms=3.5, color=col[a], capsize=2, lw=0.9)
    ax.set_xscale("log")
    readable_log(ax, "x")  # plain numbers: also spares the mathtext parser (a third of this figure's time)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("front position x (m)")
    ax.set_title("front against time; at rest: 5–95 % of the final front, ±1 sd of the time")
    ax.title.set_fontsize(9)
    ax.legend(fontsize=7, loc="upper left")
    save(fig, path)


def draw_runout(cmp_, path):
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
    save(fig, path)


if __name__ == "__main__":
    main(sys.argv[1])
