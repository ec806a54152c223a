#!/usr/bin/env bash
# Builds the whole suite with AddressSanitizer and UndefinedBehaviorSanitizer (-DDROGUE_SANITIZE=ON,
# -O1 -g, no benchmarks) into build-asan/ and runs every ctest test under them: any leak, bad
# access or undefined behaviour fails its test. Too slow for CI on 2 cores (see README,
# "Reliability"). Extra arguments go to ctest, e.g. -R camera/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DDROGUE_SANITIZE=ON -DDROGUE_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
# UBSan fails the test at its first report (by default it only prints); ASan always does,
# leaks included, except the third-party ones of scripts/lsan.supp.
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# Full stacks at each allocation, so that a suppression can match OpenCV's frame under libusb.
export ASAN_OPTIONS=fast_unwind_on_malloc=0
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0
cd build-asan && ctest --output-on-failure -j"$(nproc)" --timeout 3000 "$@"
