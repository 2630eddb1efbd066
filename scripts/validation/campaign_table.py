#!/usr/bin/python3
"""The finished runs of a campaign directory against the paper's flow rule (Eq. 1 and 2 with
Table 2's fit for the AR): one markdown table of the steady points (Fr measured against
beta h / h_stop(theta)) and one of the h_stop points (theta_stop measured against Eq. 1 at the
measured H), for docs/validation/<campaign>/README.md.

  campaign_table.py docs/validation/campaign_ar1 [--ar 1.0]
"""
import argparse
import csv
import glob
import math
import os
import re

# Table 2 of the paper (the copy the embedded calibration is built from): theta1, theta2, A, beta per AR.
TABLE2_CSV = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../examples/data/paper_table2.csv")


def table2():
    return {float(r["AR"]): (float(r["theta1"]), float(r["theta2"]), float(r["A"]), float(r["beta"])) for r in rows(TABLE2_CSV)}


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def hstop(theta, t1, t2, A):
    t = math.tan(math.radians(theta))
    return A * (math.tan(math.radians(t2)) - t) / (t - math.tan(math.radians(t1)))


def theta_stop(H, t1, t2, A):
    # Eq. 1 solved for theta at h_stop = H.
    a, b = math.tan(math.radians(t1)), math.tan(math.radians(t2))
    return math.degrees(math.atan((H / A * a + b) / (H / A + 1.0)))


def cpu_hours(run):
    return float(re.findall(r"cpu_hours = ([0-9.e+-]+)", open(os.path.join(run, "outcome.toml")).read())[0])


def drift(log):
    m = re.findall(r"drift of u over the window (-?[0-9.e+-]+) %", open(log).read()) if os.path.exists(log) else []
    return float(m[-1]) if m else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--ar", type=float, default=1.0)
    a = ap.parse_args()
    t1, t2, A, beta = table2()[a.ar]
    print("| run | theta (deg) | H settled (d) | h (d) | u (sqrt(gd)) | Fr measured | Fr of the flow rule | difference | drift of u in the window | CPU-h |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for run in sorted(glob.glob(os.path.join(a.dir, "runs", "steady_*"))):
        f = os.path.join(run, "steady.csv")
        if not os.path.exists(f):
            print(f"| {os.path.basename(run)} | | | | | not steady | | | | {cpu_hours(run):.2f} |")
            continue
        r = rows(f)[0]
        th, H, h, u, uerr = (float(r[k]) for k in ("theta_deg", "H", "h", "u", "u_err"))
        fr, rule = u / math.sqrt(h), beta * h / hstop(th, t1, t2, A)
        print(f"| {os.path.basename(run)} | {th:g} | {H:.2f} | {h:.2f} | {u:.3f} ± {uerr:.3f} | {fr:.3f} ± {uerr / math.sqrt(h):.3f} | "
              f"{rule:.3f} | {100 * (fr / rule - 1):+.1f} % | {drift(os.path.join(run, 'log.txt')):+.1f} % | {cpu_hours(run):.2f} |")
    print()
    print("| run | H settled (d) | theta_stop measured (deg) | Eq. 1 at this H (deg) | difference (deg) | CPU-h |")
    print("|---|---|---|---|---|---|")
    points = []
    for run in glob.glob(os.path.join(a.dir, "runs", "hstop_*")):
        f = os.path.join(run, "hstop.csv")
        if os.path.exists(f):
            r = rows(f)[0]
            points.append((float(r["H"]), float(r["theta_stop_deg"]), float(r["theta_stop_err"]), run))
    total = 0.0
    for H, ts, err, run in sorted(points):  # thin layers first
        eq1, cost = theta_stop(H, t1, t2, A), cpu_hours(run)
        total += cost
        print(f"| {os.path.basename(run)} | {H:.2f} | {ts:.2f} ± {err:.2f} | {eq1:.2f} | {ts - eq1:+.2f} | {cost:.2f} |")
    steady = sum(cpu_hours(run) for run in glob.glob(os.path.join(a.dir, "runs", "steady_*")))
    print(f"\nCPU-hours: {total:.1f} for the h_stop runs, {steady:.1f} for the steady runs.")


if __name__ == "__main__":
    main()
