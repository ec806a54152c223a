#!/usr/bin/env bash
# Builds drogue and runs its whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900
