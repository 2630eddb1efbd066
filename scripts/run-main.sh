#!/usr/bin/env bash
# README quick start, command 1: install what is missing, build, and run the main job on the
# embedded default calibration. Results and figures go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build
./build/apps/granflow compare examples/compare_ar.toml
