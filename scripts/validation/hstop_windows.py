#!/usr/bin/python3
"""The h_stop protocol study of README > Validation: long trials at fixed theta (one
`granflow dem` run each: the h_stop trial's pluviation, 16 tau at 60 deg, then theta for
1000 tau), classified after the fact by granflow's h_stop rule with several observation windows.

  hstop_windows.py OUT.png RUN_DIR [RUN_DIR ...] [--windows 10 50 150] [--observe 200 1000]
  hstop_windows.py OUT.png docs/validation/hstop_protocol/trial_theta*.csv

Each RUN_DIR holds dem.h5 (or, while it runs, checkpoints/); --export DIR writes each trial's
series as DIR/trial_theta<theta>.csv, which this script reads back. The rule is dem/src/ChuteProtocols.cpp's
(runTrial): stopped once the mean u over the last window is below stopped_u; flowing once two
windows have passed, the window's mean u is above 10 stopped_u and its least-squares change over
the window is above -tolerance times its mean; else decided at observe_tau. Prints, per window and
observe time, each trial's verdict with the time it was reached, and the theta_stop bracket
(largest stopping angle, smallest flowing angle); draws u(t) per trial with the verdicts.
"""
import argparse
import glob
import os
import re

import h5py
import numpy as np


def series(run):
    """(theta, t since the start at theta, u, finished) of a run directory, or of a trial_theta<X>.csv
    it exported (docs/validation/hstop_protocol)."""
    if run.endswith(".csv"):
        head = open(run).readline()
        a = np.loadtxt(run, delimiter=",", comments="#", skiprows=2)
        return float(re.findall(r"theta = ([0-9.]+)", head)[0]), a[:, 0], a[:, 1], "finished" in head
    path = os.path.join(run, "dem.h5")
    if not os.path.exists(path):
        cps = sorted(glob.glob(os.path.join(run, "checkpoints", "*.h5")), key=lambda p: int(re.findall(r"(\d+)\.h5$", p)[0]))
        path = cps[-1]
    with h5py.File(path, "r") as f:
        g = f["time_series"] if "time_series" in f else f["run/series"]
        t, u, phase = g["t"][:], g["u"][:], g["phase"][:]
        scene = f.attrs.get("scene", b"")
    scene = scene.decode() if isinstance(scene, bytes) else scene
    m = re.search(r"^theta_deg = ([0-9.]+)", scene, re.M)
    theta = float(m.group(1)) if m else float(re.findall(r"theta([0-9.]+)", run)[0])
    at = phase == 2
    return theta, t[at] - t[at][0] + (t[at][1] - t[at][0]), u[at], path.endswith("dem.h5")


def classify(t, u, window, observe, stopped_u=5e-3, tol=0.05):
    """granflow's rule on the samples up to observe: ('stopped'|'flowing'|'flowing, decelerating'|'undecided', time)."""
    for k in range(len(t)):
        if t[k] > observe:
            break
        if t[k] < window:
            continue
        w = (t >= t[k] - window) & (t <= t[k])
        mean = u[w].mean()
        if abs(mean) < stopped_u:
            return "stopped", t[k]
        if t[k] >= 2 * window and mean > 10 * stopped_u:
            slope = np.polyfit(t[w], u[w], 1)[0]
            if slope * window >= -tol * mean:
                return "flowing", t[k]
    if t[-1] < observe:
        return "undecided", t[-1]
    k = np.searchsorted(t, observe)
    w = (t >= t[k - 1] - window) & (t <= t[k - 1])
    return ("flowing, decelerating" if abs(u[w].mean()) >= stopped_u else "stopped"), observe


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("png")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--windows", type=float, nargs="+", default=[10.0, 50.0, 150.0])
    ap.add_argument("--observe", type=float, nargs="+", default=[200.0, 1000.0])
    ap.add_argument("--export", help="write each trial's (t, u) as DIR/trial_theta<theta>.csv")
    ap.add_argument("--label", default="AR 1, H = 10 d (settled 9.25 d), paper preset", help="what the exported trials are")
    a = ap.parse_args()
    trials = sorted(series(r) + (r,) for r in a.runs)
    if a.export:
        os.makedirs(a.export, exist_ok=True)
        for theta, t, u, done, run in trials:
            np.savetxt(os.path.join(a.export, f"trial_theta{theta:.1f}.csv" if theta * 10 == round(theta * 10) else f"trial_theta{theta:g}.csv"),
                       np.c_[t, u], delimiter=",", comments="",
                       header=f"# theta = {theta} deg, {a.label}; "
                              f"{'finished' if done else 'so far'}\nt_tau,u")
    for theta, t, u, done, run in trials:
        stop = next((t[k] for k in range(len(t)) if t[k] >= 5 and abs(u[(t >= t[k] - 5) & (t <= t[k])].mean()) < 5e-3), None)
        print(f"theta {theta:5.2f}: {t[-1]:6.1f} tau at theta{'' if done else ' (running)'}; u at 20/100/300 tau = "
              + " / ".join(f"{u[min(len(u) - 1, np.searchsorted(t, x))]:.3g}" for x in (20, 100, 300))
              + f"; mean u below 5e-3 over 5 tau from t = {stop:.1f} tau" if stop is not None else
              f"theta {theta:5.2f}: {t[-1]:6.1f} tau, still moving: u(end) = {u[-1]:.3g}")
    print()
    for observe in a.observe:
        for window in a.windows:
            if window > observe:
                continue
            verdicts = [(theta,) + classify(t, u, window, observe) for theta, t, u, done, run in trials]
            stopped = [th for th, v, _ in verdicts if v == "stopped"]
            flowing = [th for th, v, _ in verdicts if v.startswith("flowing")]
            lo, hi = (max(stopped) if stopped else None), (min(flowing) if flowing else None)
            text = ", ".join(f"{th:g}: {v} at {tt:.0f}" for th, v, tt in verdicts)
            bracket = f"theta_stop in [{lo}, {hi}]" if lo is not None and hi is not None and lo < hi else f"stopping {stopped}, flowing {flowing}"
            print(f"window {window:5.0f} tau, observe {observe:5.0f} tau: {bracket}   ({text})")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 5))
    for theta, t, u, done, run in trials:
        line, = ax.semilogy(t, np.maximum(np.abs(u), 1e-6), label=f"{theta:g} deg")
        for window, marker in zip(a.windows, "o^s"):
            v, tt = classify(t, u, window, max(a.observe))
            k = min(len(t) - 1, np.searchsorted(t, tt))
            ax.plot(tt, max(abs(u[k]), 1e-6), marker, color=line.get_color(), mfc="none" if v.startswith("flowing") else line.get_color(),
                    ms=8)
    ax.axhline(5e-3, color="grey", ls=":", lw=1)
    ax.text(ax.get_xlim()[1], 5e-3, " stopped_u", va="center", fontsize=8, color="grey")
    ax.set_xlabel("time at theta (tau)")
    ax.set_ylabel("mean velocity u (sqrt(g d))")
    ax.set_ylim(1e-6, 20)
    handles, labels = ax.get_legend_handles_labels()
    from matplotlib.lines import Line2D
    handles += [Line2D([], [], marker=m, color="k", ls="", mfc="none", label=f"verdict, {w:g} tau window (open: flowing)")
                for w, m in zip(a.windows, "o^s")]
    ax.legend(handles=handles, fontsize=8, loc="lower left")
    ax.set_title("h_stop trials, AR 1, H = 10 d (settled 9.25 d), paper preset")
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)


if __name__ == "__main__":
    main()
