#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds drogue into build/ (Release).
# Extra arguments go to the CMake configure step, e.g. -DDROGUE_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)"
