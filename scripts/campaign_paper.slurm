#!/bin/bash
# The paper's Table 1 campaign (examples/campaign_paper.toml) on a SLURM cluster, one run per
# MPI rank. `granflow campaign plan examples/campaign_paper.toml --jobs 64` gives 387 runs,
# 1.03e3 CPU-hours (at most 3.45e3), 73 h of wall time on 64 workers at the reference rates of
# 2026-12-24: the longest warm-start chain (AR 3, H = 40 d, five angles one after another) sets
# it, so more ranks help little (59 h on 128). Thick h_stop layers run longer than the estimate
# (1.2-1.4 times its steps at H = 28-38 d in the AR 1 validation). At a 48 h limit
# that is two to four jobs: submit this script again, e.g.
#   sbatch --dependency=afterany:<previous job id> scripts/campaign_paper.slurm
# until `granflow campaign status out/campaign_paper` shows every run done. Each job continues
# where the last stopped: finished runs are kept, the others resume from their checkpoints.
# Five minutes before the limit SLURM signals this script (--signal=B:USR1@300), which passes
# SIGUSR1 to mpirun; mpirun forwards it to every rank, every run writes a checkpoint at its next
# sample (a fraction of a tau) and the campaign exits 75 ("interrupted, resumable"). Without the
# signal, a job killed at its limit loses at most 10 tau (checkpoint_interval_tau) per run.
#SBATCH --job-name=granflow-table1
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=48:00:00
#SBATCH --output=campaign_paper_%j.log
#SBATCH --signal=B:USR1@300
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
# Rank 0 holds out/campaign_paper/campaign.lock and writes the tables; every rank runs runs in
# its own runs/<id>/ (the directory must be on a file system all nodes share). With
# [campaign] threads_per_run = T, ask --cpus-per-task=T and give each rank its T cores:
#   mpirun --map-by slot:PE=T --bind-to core granflow campaign run ...
mpirun --bind-to core granflow campaign run examples/campaign_paper.toml &
pid=$!
trap 'kill -USR1 $pid' USR1
status=0
wait $pid || status=$?
[ "$status" -gt 128 ] && { wait $pid; status=$?; }  # the signal interrupted the first wait
granflow campaign status out/campaign_paper
exit $status
