#!/usr/bin/env bash
# granflow's own DEM calibration at AR 1 and AR 1.5, and what it does to the main job's release.
# The two validation campaigns' contract tables (AR 1: its settled steady points, as its README
# fits them; AR 1.5: the campaign's tables) are merged and fitted with `granflow fit`; then the
# lab release of examples/compare_ar.toml runs at AR 1 and 1.5 with that calibration and with the
# embedded Table 2, and a figure puts the deposits side by side.
#   scripts/validation/dem_calibration.sh [GRANFLOW] [OUT]
# (defaults: build/apps/granflow, docs/validation/dem_calibration)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
granflow=${1:-$root/build/apps/granflow}
out=${2:-$root/docs/validation/dem_calibration}
v=$root/docs/validation
mkdir -p "$out"
# One header, then the data rows of each table (comment lines dropped: provenance stays in the sources).
merge() { { grep -hv '^#' "$1" | head -n 1; grep -hv '^#' "$@" | grep -v '^AR,'; }; }
merge "$v/campaign_ar1/fit/steady_settled.csv" "$v/campaign_ar15/fit/steady.csv" > "$out/steady.csv.tmp" && mv "$out/steady.csv.tmp" "$out/steady.csv"
merge "$v/campaign_ar1/fit/hstop.csv" "$v/campaign_ar15/fit/hstop.csv" > "$out/hstop.csv.tmp" && mv "$out/hstop.csv.tmp" "$out/hstop.csv"
"$granflow" fit --steady "$out/steady.csv" --hstop "$out/hstop.csv" --out "$out/fit"
for cal in dem embedded; do
  source=embedded
  [ "$cal" = dem ] && source=$out/fit/calibration.h5
  "$granflow" compare "$root/examples/compare_ar.toml" --set "calibration.source=$source" --set 'compare.ar_list=[1.0,1.5]' \
    --set "output.dir=$out/compare_$cal"
done
"$root/scripts/validation/dem_calibration_figure.py" "$out"  # (#!/usr/bin/python3: Debian's matplotlib)
