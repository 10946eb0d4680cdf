#!/usr/bin/env bash
# Latency across a two-PC rig (docs/rig.md), the PCs being two network namespaces joined by a
# veth pair (as test_process_rig): forearm-lab --demo on the "acquisition PC" (simulated IMU at
# RATE Hz for DURATION s) and forearm-lab --host disp with the headless viz on the "display PC".
# The figure is the set-point round trip acquisition -> display lab -> acquisition, on the
# acquisition side's clock minus the display's hold time (manifest "rig.round_trip_ms"; one way
# is about half), and the display's count of tracker set-points against the log's. Needs root.
# Usage: sudo bench/rig_latency.sh [BUILD_DIR] [DURATION_S] [RATE_HZ]
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
duration=${2:-20}
rate=${3:-1000}
tag=$$
a="fb${tag}a" d="fb${tag}d"
work=$(mktemp -d)
cleanup() { ip netns del "$a" 2> /dev/null || true; ip netns del "$d" 2> /dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
ip netns add "$a"
ip netns add "$d"
ip link add "va$tag" netns "$a" type veth peer name "vd$tag" netns "$d"
ip -n "$a" addr add 10.214.0.1/24 dev "va$tag"
ip -n "$d" addr add 10.214.0.2/24 dev "vd$tag"
for ns in "$a" "$d"; do ip -n "$ns" link set lo up; done
ip -n "$a" link set "va$tag" up
ip -n "$d" link set "vd$tag" up
ip -n "$a" route add 224.0.0.0/4 dev "va$tag"
ip -n "$d" route add 224.0.0.0/4 dev "vd$tag"
cat > "$work/rig.toml" << TOML
format = "forearm-rig"
version = 1
lcm_url = "udpm://239.255.78.1:$((7700 + RANDOM % 900))?ttl=1"
channel_prefix = "RIGBENCH${tag}_"
[hosts.acq]
nodes = ["record", "acquire", "track", "task"]
[hosts.disp]
nodes = ["viz"]
TOML
ip netns exec "$d" "$build/bin/forearm-lab" --rig "$work/rig.toml" --host disp \
  --session-root "$work/disp" --headless > "$work/disp.txt" 2>&1 &
display=$!
ip netns exec "$a" "$build/bin/forearm-lab" --rig "$work/rig.toml" --host acq --demo \
  --session-root "$work/acq" --rate "$rate" --duration "$duration" > "$work/acq.txt" 2>&1 ||
  { tail -n 30 "$work/acq.txt" "$work/disp.txt"; exit 1; }
wait "$display" || { tail -n 30 "$work/disp.txt"; exit 1; }
python3 - "$work" << 'PY'
import glob, json, sys
m = json.load(open(glob.glob(sys.argv[1] + "/acq/*/manifest.json")[0]))
r = m["rig"]
rt = r["round_trip_ms"]
print(f"rig round trip (acquisition -> display lab -> acquisition): p50 {rt['p50']:.3f} ms, "
      f"p99 {rt['p99']:.3f} ms, max {rt['max']:.3f} ms over {rt['count']} echoes")
print(f"tracker set-points heard on the display side: {r['setpoints_heard_on_display']} "
      f"({r['setpoints_missing_on_display']} missing by seq)")
PY
