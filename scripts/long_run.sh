#!/usr/bin/env bash
# A long run: renders the `sequence` scenario (30 frames) on the paper's rig scaled to 968x728,
# plays it through `drogue track --loop` until FRAMES frames (default 10000), and samples the
# process every INTERVAL seconds (default 5): frames done, resident memory (VmRSS of
# /proc/PID/status) and open file descriptors. Then the mean time per frame (timing_ms.total)
# per block of 1000 frames, and the spread of VmRSS and descriptors after the first 1000
# frames (the warm-up). Needs a built build/ (scripts/build.sh).
# Usage: scripts/long_run.sh [FRAMES] [INTERVAL] [track flags, e.g. --box-from-groundtruth]
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-10000}
interval=${2:-5}
shift $(($# < 2 ? $# : 2))
drogue=build/src/drogue/exe/drogue
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The paper's rig (camera/stereo_rig.h PaperRig) at half its size.
cat >"$work/calib.yaml" <<'YAML'
%YAML:1.0
---
image_width: 968
image_height: 728
K1: !!opencv-matrix { rows: 3, cols: 3, dt: d,
   data: [ 1394.136305, 0., 483.5, 0., 1394.251495, 363.5, 0., 0., 1. ] }
D1: !!opencv-matrix { rows: 1, cols: 5, dt: d, data: [ -0.05, 0.02, 0., 0., 0. ] }
K2: !!opencv-matrix { rows: 3, cols: 3, dt: d,
   data: [ 1403.060325, 0., 483.5, 0., 1402.95289, 363.5, 0., 0., 1. ] }
D2: !!opencv-matrix { rows: 1, cols: 5, dt: d, data: [ -0.05, 0.02, 0., 0., 0. ] }
R: !!opencv-matrix { rows: 3, cols: 3, dt: d, data: [
   9.9999120937831276e-01, -4.1792157267426218e-03, -3.3959094338986858e-04,
   4.1807304218641110e-03, 9.9998072981206521e-01, 4.5892807354875080e-03,
   3.2040480518434730e-04, -4.5906601310447678e-03, 9.9998941153410326e-01 ] }
T: !!opencv-matrix { rows: 3, cols: 1, dt: d,
   data: [ -2.3421569000000000e+02, 5.6396000000000002e-01, 2.8394499999999998e+00 ] }
YAML
"$drogue" render --scenario sequence --calib "$work/calib.yaml" --out "$work/data" >/dev/null
n=$(find "$work/data/left" -name '*.png' | wc -l)
loops=$(((frames + n - 1) / n))
echo "long run: $n frames x $loops loops = $((n * loops)) frames; track $*"

"$drogue" track "$work/data" --loop "$loops" --out "$work/results.jsonl" "$@" 2>"$work/track.err" &
pid=$!
SECONDS=0
printf '%8s %8s %10s %5s\n' seconds frames VmRSS_kB fds | tee "$work/samples"
while rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null) && [ -n "$rss" ]; do
  fds=$(find "/proc/$pid/fd" -mindepth 1 2>/dev/null | wc -l)
  done_frames=$(cat "$work"/results.tmp-*.jsonl 2>/dev/null | wc -l || true)
  printf '%8d %8d %10d %5d\n' "$SECONDS" "$done_frames" "$rss" "$fds" | tee -a "$work/samples"
  sleep "$interval"
done
wait "$pid" || { cat "$work/track.err" >&2; exit 1; }
sed -n '/^track: [0-9]* frames/,$p' "$work/track.err"

echo "mean time per frame (timing_ms.total), ms, per 1000 frames:"
grep -o '"total":[0-9.e+-]*' "$work/results.jsonl" | cut -d: -f2 |
  awk '{ sum += $1; n++ } n == 1000 { printf "  frames %5d-%5d  %7.2f\n", NR - 1000, NR - 1, sum / n; sum = 0; n = 0 }'
awk 'NR > 1 && $2 >= 1000 { if (!seen++ || $3 < rmin) rmin = $3; if ($3 > rmax) rmax = $3
                             if (seen == 1 || $4 < fmin) fmin = $4; if ($4 > fmax) fmax = $4 }
     END { if (seen) printf "after 1000 frames (%d samples): VmRSS %d..%d kB (spread %d kB), fds %d..%d\n",
                            seen, rmin, rmax, rmax - rmin, fmin, fmax }' "$work/samples"
