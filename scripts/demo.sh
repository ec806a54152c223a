#!/usr/bin/env bash
# The main job on an embedded default: builds drogue, renders the paper-protocol suite with
# the simulator (10 groups of robot-arm sweeps, 100 stereo pairs at 1936x1456), runs every
# center method through the pipeline on the same frames and prints the accuracy table
# (the paper's Table 1 beside its published figures). Output and plots go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/src/drogue/exe/drogue experiment --out out/demo "$@"
