#!/bin/bash
# Command (2) of the README: set up and run the test suite (ctest, both cores).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cd build
# Tests run side by side on all cores, each single-threaded (OpenMP for SPH, TBB for deal.II):
# teams of several threads in parallel tests oversubscribe the cores, and OpenMP's spin-waiting
# makes the physics tests 5x slower.
OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive DEAL_II_NUM_THREADS=1 ctest --output-on-failure -j"$(nproc)" "$@"
