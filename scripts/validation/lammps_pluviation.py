#!/usr/bin/python3
"""Continue a granflow DEM checkpoint in LAMMPS (same particles, base, contact law, dt) and
write the layer thickness h = 2<z> of the flowing spheres against time: the packing study of
README > Validation (does another code settle the same column to the same H, and flow as thick?).

  lammps_pluviation.py CHECKPOINT.h5 OUT_DIR --tau 20 [--theta 0] [--kn 7.5e5 --kt 7.5e5 --e 0.56 --mu 0.5]
                       [--gamma-t 0] [--dt 6.26e-5] [--viscous 0]

The state (positions, velocities, spins, radii, masses; the fixed base spheres) is the
checkpoint's; gravity is -z (theta = 0, a pluviation) or tilted by --theta (a flow; the contact
histories are not carried over, which the flow forgets within a few tau). The contact law is LAMMPS's
gran/hooke/history: Hookean normal spring, fixed gamma_n per unit effective mass, Coulomb-capped
tangential spring with history. granflow's restitution damping sets c_n from each pair's own
effective mass, so e is the same for every pair; LAMMPS's gamma_n is one value: --damping pair
(default) takes it for two unit spheres (m_eff = 1/2), as `granflow bench dem --lammps` does, so pairs heavier than two unit spheres
are a little more damped in LAMMPS (m_eff from 0.36 to 0.67 gives e from 0.61 to 0.51).
Writes OUT_DIR/{chute.data,in.chute,log.lammps,h_vs_t.csv}. Spheres only (no rods). A validation
tool: LAMMPS (`lmp`, Debian's lammps) is never a dependency of granflow.
"""
import argparse
import math
import os
import subprocess
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("checkpoint")
    ap.add_argument("out")
    ap.add_argument("--tau", type=float, required=True, help="simulated time to run (tau)")
    ap.add_argument("--kn", type=float, default=7.5e5)
    ap.add_argument("--kt", type=float, default=7.5e5)
    ap.add_argument("--e", type=float, default=0.56, help="restitution coefficient")
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--gamma-t", type=float, default=0.0, help="LAMMPS gamma_t (granflow: ct = 0)")
    ap.add_argument("--dt", type=float, default=6.26e-5)
    ap.add_argument("--every", type=float, default=0.5, help="output interval (tau)")
    ap.add_argument("--theta", type=float, default=0.0, help="slope angle (deg); 0: a pluviation")
    ap.add_argument("--viscous", type=float, default=0.0,
                    help="LAMMPS fix viscous gamma on the flowing spheres (a gentler rain: terminal speed g/gamma)")
    ap.add_argument("--lmp", default="lmp")
    a = ap.parse_args()

    f = h5py.File(a.checkpoint, "r")
    p = {k: f["engine/particles/" + k][:] for k in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius", "mass", "inv_mass")}
    t0 = float(f["engine/clock"][0])
    scene = f.attrs["scene"].decode() if isinstance(f.attrs["scene"], bytes) else f.attrs["scene"]
    if "ar = 1.0" not in scene:
        sys.exit("lammps_pluviation.py: spheres only (the checkpoint's scene has ar != 1)")
    L = float(next(l.split("=")[1] for l in scene.splitlines() if l.startswith("length_d")))
    W = float(next(l.split("=")[1] for l in scene.splitlines() if l.startswith("width_d")))
    n = len(p["x"])
    fixed = p["inv_mass"] == 0.0
    d = 2.0 * p["radius"]
    os.makedirs(a.out, exist_ok=True)
    zlo, zhi = float((p["z"] - p["radius"]).min()) - 1.0, float((p["z"] + p["radius"]).max()) + 10.0
    with open(os.path.join(a.out, "chute.data"), "w") as out:
        out.write("LAMMPS data file: a granflow checkpoint (scripts/validation/lammps_pluviation.py)\n\n")
        out.write(f"{n} atoms\n2 atom types\n\n0 {L!r} xlo xhi\n0 {W!r} ylo yhi\n{zlo!r} {zhi!r} zlo zhi\n\nAtoms # sphere\n\n")
        for i in range(n):
            rho = p["mass"][i] / (math.pi / 6.0 * d[i] ** 3)
            out.write(f"{i + 1} {2 if fixed[i] else 1} {d[i]!r} {rho!r} {p['x'][i]!r} {p['y'][i]!r} {p['z'][i]!r} 0 0 0\n")
        out.write("\nVelocities\n\n")
        for i in range(n):
            out.write(f"{i + 1} {p['vx'][i]!r} {p['vy'][i]!r} {p['vz'][i]!r} {p['wx'][i]!r} {p['wy'][i]!r} {p['wz'][i]!r}\n")
    # c_n = 2 zeta sqrt(m_eff kn) with zeta from e (granflow's restitution damping); LAMMPS
    # takes gamma_n = c_n / m_eff, here for m_eff = 1/2 (two unit spheres).
    ln = -math.log(a.e)
    zeta = ln / math.sqrt(math.pi ** 2 + ln ** 2)
    gamma_n = 2.0 * zeta * math.sqrt(0.5 * a.kn) / 0.5
    steps = int(round(a.tau / a.dt))
    every = max(1, int(round(a.every / a.dt)))
    deck = f"""# granflow checkpoint {a.checkpoint} continued by LAMMPS at theta = 0
units lj
atom_style sphere
dimension 3
boundary p p m
newton off
comm_modify vel yes
read_data chute.data
group flow type 1
group base type 2
pair_style gran/hooke/history {a.kn!r} {a.kt!r} {gamma_n!r} {a.gamma_t!r} {a.mu!r} 1
pair_coeff * *
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
timestep {a.dt!r}
fix frozen base freeze
fix move flow nve/sphere
fix gravity flow gravity 1.0 vector {math.sin(math.radians(a.theta))!r} 0 {-math.cos(math.radians(a.theta))!r}
{f"fix drag flow viscous {a.viscous!r}" if a.viscous > 0 else ""}
compute zf flow property/atom z
compute zm flow reduce ave c_zf
compute kt flow ke
compute kr flow erotate/sphere
variable h equal 2.0*c_zm
variable keper equal (c_kt+c_kr)/count(flow)
variable u equal vcm(flow,x)
thermo_style custom step time v_h v_keper v_u
thermo_modify norm no flush yes
thermo {every}
run {steps}
"""
    with open(os.path.join(a.out, "in.chute"), "w") as out:
        out.write(deck)
    r = subprocess.run([a.lmp, "-in", "in.chute", "-log", "log.lammps", "-screen", "none"], cwd=a.out)
    if r.returncode != 0:
        sys.exit(f"lammps_pluviation.py: lmp failed ({r.returncode}); see {a.out}/log.lammps")
    rows, on = [], False
    for line in open(os.path.join(a.out, "log.lammps")):
        w = line.split()
        if w[:5] == ["Step", "Time", "v_h", "v_keper", "v_u"]:
            on = True
            continue
        if on and w and w[0] == "Loop":
            break
        if on and len(w) == 5:
            rows.append([t0 + float(w[1]), float(w[2]), float(w[3]), float(w[4])])
    rows = np.array(rows)
    np.savetxt(os.path.join(a.out, "h_vs_t.csv"), rows, delimiter=",", header="t_tau,h_d,ke_per_particle,u_mass_weighted", comments="")
    print(f"LAMMPS: h = {rows[-1, 1]:.4f} d at t = {rows[-1, 0]:.2f} tau (KE/particle {rows[-1, 2]:.3g}, u {rows[-1, 3]:.4g}); gamma_n = {gamma_n:.6g}")


if __name__ == "__main__":
    main()
