#!/usr/bin/env bash
# make bench: the benchmarks with their figures on stdout and as JSON in BUILD/bench/results/.
set -euo pipefail
build=${1:-build}
out="$build/bench/results"
mkdir -p "$out"
echo "== orientation update throughput (one core) =="
"$build/bench/bench_orientation_update" --benchmark_min_time=1 \
  --benchmark_out="$out/orientation_update.json" --benchmark_out_format=json
echo
echo "== latency IMU -> SETPOINT over LCM, 1 kHz for ${FOREARM_BENCH_LATENCY_S:-60} s =="
"$build/bench/bench_latency" --duration "${FOREARM_BENCH_LATENCY_S:-60}" --rate 1000 --out "$out/latency.json"
echo "results in $out"
