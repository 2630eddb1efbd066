#!/usr/bin/python3
"""docs/validation/packing/packing.png from the CSVs of the packing study (docs/validation/packing/README.md)."""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

d = sys.argv[1] if len(sys.argv) > 1 else "docs/validation/packing"
load = lambda name: np.loadtxt(os.path.join(d, name), delimiter=",", skiprows=1)
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
for s, c in zip((1, 2, 3), ("C0", "C1", "C2")):
    g, l = load(f"granflow_pluviation_seed{s}.csv"), load(f"lammps_pluviation_seed{s}.csv")
    a.plot(g[:, 0], g[:, 1], c, label=f"granflow, seed {s}: H = {g[-1, 1]:.3f} d")
    a.plot(l[:, 0], l[:, 1], c + "--", label=f"LAMMPS, same column: {l[-1, 1]:.3f} d")
gentle = load("lammps_pluviation_gentle_seed1.csv")
a.plot(gentle[:, 0], gentle[:, 1], "k:", label=f"LAMMPS, gentle rain (drag, 1 sqrt(gd)): {gentle[-1, 1]:.3f} d")
a.set_ylim(8.8, 10.2)
a.set_xlim(0, 42)
a.set_xlabel("time (tau)")
a.set_ylabel("h = 2<z> (d)")
a.set_title("pluviation at theta = 0, AR 1, target H = 10 d (1097 spheres)")
a.legend(fontsize=7)
f = load("lammps_flow27_H20.csv")
t = f[:, 0] - f[0, 0]
b.plot(t, f[:, 1], "C3", lw=0.8, label=f"LAMMPS from granflow's state: mean {f[t >= 20, 1].mean():.2f} d over 20-80 tau")
b.axhline(19.882, color="k", ls="--", label="granflow steady run: 19.88 +- 0.007 d (200 tau)")
b.set_xlabel("time after granflow's final state (tau)")
b.set_ylabel("h = 2<z> (d)")
b.set_title("steady flow at 27 deg, H = 20 d (2194 spheres)")
b.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(d, "packing.png"), dpi=110)
