#!/usr/bin/env bash
# The main job on an embedded default: builds drogue, renders the default sequence with the
# simulator, and reports what the pipeline finds on it. Output goes to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
out=out/demo
rm -rf "$out"
./build/src/drogue/exe/drogue render --scenario smoke --out "$out/smoke"
./build/src/drogue/exe/drogue calib show "$out/smoke/calib.yaml"
