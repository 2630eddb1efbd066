#!/usr/bin/env bash
# MPI is optional (cmake -DGRANFLOW_MPI=OFF): builds granflow without it in build-nompi/ and
# checks that it runs a campaign on local workers, and that under an MPI launcher it refuses
# instead of running the whole campaign once per rank. Called by scripts/run-tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build-nompi
log=build-nompi/build.log
bash scripts/build.sh build-nompi -DGRANFLOW_MPI=OFF -DGRANFLOW_TESTS=OFF > "$log" 2>&1 || { cat "$log"; exit 1; }
grep -q "MPI campaigns OFF" "$log"
g=build-nompi/apps/granflow
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The smoke example cut to an h_stop run per AR and a warm-start pair of AR 1 steady runs, on 2 workers.
small=(--set campaign.fit=false --set "campaign.ar[0].hstop_thickness_d=[3.0]"
       --set "campaign.ar[0].steady_theta_deg=[23.0, 25.0]" --set "campaign.ar[1].hstop_thickness_d=[3.0]"
       --set "campaign.ar[1].steady_theta_deg=[]" --set "campaign.ar[1].steady_thickness_d=[]" --set campaign.warm_start=true)
"$g" campaign run examples/campaign_smoke.toml "${small[@]}" --set "output.dir=$out/c" --jobs 2 > "$out/run.txt"
grep -q "4 to run on 2 job(s)" "$out/run.txt"
grep -q "runs finished: 4 done, 0 failed" "$out/run.txt"
# Under mpirun (its environment) a build without MPI says so and exits 2, running nothing.
set +e
OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$g" campaign run examples/campaign_smoke.toml "${small[@]}" --set "output.dir=$out/m" > "$out/mpi.txt" 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "built without MPI" "$out/mpi.txt" && [ ! -e "$out/m" ] || { cat "$out/mpi.txt"; exit 1; }
echo "check-without-mpi: granflow without MPI runs a campaign on local workers and refuses mpirun (exit 2)"
