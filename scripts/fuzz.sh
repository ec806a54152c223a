#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz/ and runs each for
# SECONDS (default 300) on one core, starting from the seed corpus of our fixtures; prints
# each run's executions, coverage and crashes. Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
# (targets: calibration scenario groundtruth results image). The corpus grown by a run is
# kept in build-fuzz/corpus/TARGET for the next; an input that crashes, leaks or hangs (10 s)
# is written to build-fuzz/artifacts/TARGET/ and the script exits 1 at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(calibration scenario groundtruth results image)
./scripts/install-deps.sh
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DDROGUE_FUZZ=ON -DDROGUE_BUILD_TESTS=OFF -DDROGUE_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

# Seeds: the committed fixtures of each format.
seeds() {
  case $1 in
    calibration) echo src/drogue/camera/testdata/*.{yml,m} data/scenarios/distorted-calib.yaml ;;
    scenario) echo data/scenarios/*.yaml ;;
    groundtruth) echo src/drogue/eval/testdata/groundtruth.csv ;;
    results) echo src/drogue/eval/testdata/results.jsonl ;;
    image) echo fuzz/corpus/image/* ;;
  esac
}

status=0
for t in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$t artifacts=build-fuzz/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  # shellcheck disable=SC2046
  cp $(seeds "$t") "$corpus/"
  log=build-fuzz/fuzz_$t.log
  SECONDS=0
  if ! build-fuzz/fuzz/fuzz_"$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" >"$log" 2>&1; then
    status=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  echo "fuzz $t: $runs executions in $SECONDS s, $cov, corpus $(ls "$corpus" | wc -l)," \
    "artifacts $(ls "$artifacts" | wc -l) (log $log)"
done
exit $status
