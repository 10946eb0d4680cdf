#!/usr/bin/env bash
# Set-point → displayed frame latency of the live stack (target: ≤ one frame; also IMU sample →
# set-point → frame, p50 / p99 / max): forearm-acquire (simulated, 1 kHz) → forearm-track →
# forearm-viz (headless OSMesa, prosthesis scene, 60 fps) on a multicast port of its own, for
# DURATION seconds. The viz measures each frame that shows a new set-point (see VizStats in
# src/viz/viz_node.hpp) and writes the figures as JSON.
# With WINDOWED=1 the viz is a real window (GLFW, vsync, no multisampling) on an Xvfb of its own
# (a free display from -displayfd), and the figures include its frame interval and dropped
# frames at 60 Hz; MSAA=4 draws with multisampling as a lab monitor would.
# Usage: [WINDOWED=1] [MSAA=0] bench/frame_latency.sh [BUILD_DIR] [DURATION_S] [OUT_JSON]
set -euo pipefail
build=${1:-build}
duration=${2:-20}
out=${3:-$build/bench/results/frame_latency.json}
mkdir -p "$(dirname "$out")"
url="udpm://239.255.76.67:$((7700 + RANDOM % 200))?ttl=0"
prefix="FRAMELAT$$_"
common=(--lcm-url "$url" --channel-prefix "$prefix")
surface=(--headless)
if [ "${WINDOWED:-0}" = 1 ]; then
  exec {displayfd}<> <(:)
  Xvfb -displayfd "$displayfd" -screen 0 1280x1024x24 -nolisten tcp > /dev/null 2>&1 &
  xvfb=$!
  trap 'kill "$xvfb" 2> /dev/null || true' EXIT
  read -r -t 10 -u "$displayfd" display
  export DISPLAY=":$display"
  surface=(--msaa "${MSAA:-0}")
fi
"$build/bin/forearm-viz" "${surface[@]}" --scene prosthesis --fps 60 --duration-s "$((duration + 2))" \
  --latency-out "$out" "${common[@]}" > "$out.viz.txt" 2>&1 &
viz=$!
"$build/bin/forearm-track" --duration "$((duration + 2))" "${common[@]}" > /dev/null 2>&1 &
track=$!
sleep 1
"$build/bin/forearm-acquire" --rate 1000 --duration "$duration" "${common[@]}" > /dev/null 2>&1
wait "$track" "$viz"
python3 - "$out" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
p = j["frame_period_ms"]
for key, what in (("setpoint_to_frame", "set-point -> frame"), ("sample_to_frame", "IMU sample -> frame")):
    s = j[key]
    print(f"{what}: p50 {s['p50_ms']:.1f} ms, p99 {s['p99_ms']:.1f} ms, max {s['max_ms']:.1f} ms "
          f"over {s['count']} frames; p99 = {s['p99_ms'] / p:.2f} frame periods ({p:.1f} ms, {j['backend']})")
f = j.get("frames")
if f:
    i = f["interval"]
    print(f"frames: {f['rendered']} rendered, {f['dropped']} dropped at {j['fps']:.0f} fps; interval "
          f"p50 {i['p50_ms']:.1f} ms, p99 {i['p99_ms']:.1f} ms, max {i['max_ms']:.1f} ms ({j['backend']})")
PY
