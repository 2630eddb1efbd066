#!/bin/bash
# Runs (or resumes) the trials one after another; ./run.sh again continues where it stopped.
cd "$(dirname "$0")"
for th in "$@"; do
  if [ -f theta$th/dem.h5 ]; then continue; fi
  r=""; [ -d theta$th/checkpoints ] && r="--resume"
  nice -n 10 ./granflow dem theta$th.toml $r >> theta$th.log 2>&1
done
