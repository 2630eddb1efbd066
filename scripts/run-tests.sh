#!/usr/bin/env bash
# README quick start, command 2 (and .ci/run): install what is missing, build, run every test.
#   scripts/run-tests.sh             Release build in build/ (then scripts/check-without-mpi.sh)
#   scripts/run-tests.sh --sanitize  ASan + UBSan build in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  bash scripts/build.sh "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANFLOW_SANITIZE=ON
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  dir=build
  bash scripts/build.sh "$dir"
fi
ctest --test-dir "$dir" -j "$(nproc)" --output-on-failure
# The suite above runs with MPI (a 2-rank campaign); granflow must also build and run without it.
if [ "${1:-}" != "--sanitize" ]; then bash scripts/check-without-mpi.sh; fi
