#!/usr/bin/env bash
# The real-time loop of `esplab play` at 1280x720 under Xvfb (Mesa llvmpipe on this machine):
# frame-time histogram, share of frames that held real time, ticks dropped behind real time.
# Usage: benchmarks/play_bench.sh [BUILD_DIR] [SECONDS] [OUT_DIR]
set -euo pipefail
build=${1:-build}
seconds=${2:-30}
out=${3:-out/play-bench}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
xvfb-run -a -s "-screen 0 1280x720x24" "$build/esplab" play --track race --mode normal --size 1280x720 \
  --no-lap-book --out "$out" --script-keys "$here/play_keys.txt" --duration "$seconds" \
  --screenshot "$out/last_frame.png" --stats-json "$out/stats.json"
python3 - "$out/stats.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"frames {s['frames_drawn']}, mean {s['fps_mean']:.1f} fps; frame time p50 {s['frame_ms_p50']:.1f} ms, "
      f"p95 {s['frame_ms_p95']:.1f} ms, p99 {s['frame_ms_p99']:.1f} ms, max {s['frame_ms_max']:.1f} ms")
print(f"frames that held real time {s['frames_real_time_pct']:.1f} %; ticks run {s['ticks_run']}, "
      f"dropped behind real time {s['ticks_behind']} (catch-up cap {1000*s['max_catch_up_s']:.0f} ms a frame)")
for b in s['frame_ms_histogram']:
    hi = '...' if b['to_ms'] is None else f"{b['to_ms']:g}"
    print(f"  {b['from_ms']:>6g}-{hi:<6} ms  {b['frames']}")
PY
