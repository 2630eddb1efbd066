#!/bin/bash
# Packing study: granflow's pluviation against LAMMPS from the same column (seeds 1-3), and a gentler rain in LAMMPS.
cd "$(dirname "$0")"
S=/work/main/scripts/validation/lammps_pluviation.py
for seed in 1 2 3; do
  for kind in start full; do
    sed -e "s/^thickness_d.*/thickness_d = 10.0\nseed = $seed/" -e "s/dir = \"$kind\"/dir = \"${kind}_s$seed\"/" $kind.toml > ${kind}_s$seed.toml
    [ -f ${kind}_s$seed/dem.h5 ] || ./granflow dem ${kind}_s$seed.toml > ${kind}_s$seed.log 2>&1
  done
  [ -f lmp_s$seed/h_vs_t.csv ] || $S start_s$seed/checkpoints/*.h5 lmp_s$seed --tau 20 > lmp_s$seed.log 2>&1
done
[ -f lmp_gentle/h_vs_t.csv ] || $S start_s1/checkpoints/*.h5 lmp_gentle --tau 40 --viscous 1.0 > lmp_gentle.log 2>&1
F=$(ls /work/main/docs/validation/campaign_ar1/runs/steady_ar1.00_theta27.00_H20.00_seed1/final/*.h5)
[ -f lmp_flow27/h_vs_t.csv ] || $S $F lmp_flow27 --tau 80 --theta 27 > lmp_flow27.log 2>&1
