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
echo "== orientation filter step throughput (one core): every filter and the estimator step >= 1 M/s (ratio: float Euler) =="
"$build/bench/bench_filters" --benchmark_min_time=1 \
  --benchmark_out="$out/filters.json" --benchmark_out_format=json
echo
echo "== 5-s relative-orientation drift, 10-min forearm-like motion, bmx055 and thesis noise (ekf, mahony <= 1.10, madgwick <= 1.15 x the causal floor) =="
"$build/bench/bench_drift" --seeds 3 | tee "$out/drift.txt"
echo
echo "== gyro-only bias estimation: 5-s drift / floor and |b_est - b| over time, with a wrong start-up (target <= 1.05 x the causal floor) =="
"$build/bench/bench_bias" --seeds 3 | tee "$out/bias.txt"
echo
echo "== latency IMU -> SETPOINT over LCM, 1 kHz for ${FOREARM_BENCH_LATENCY_S:-60} s =="
"$build/bench/bench_latency" --duration "${FOREARM_BENCH_LATENCY_S:-60}" --rate 1000 --out "$out/latency.json"
echo "-- the same with the full control stack (EKF + bias estimation, second-order prosthesis, control active) --"
"$build/bench/bench_latency" --duration "${FOREARM_BENCH_LATENCY_S:-60}" --rate 1000 --full-stack \
  --out "$out/latency_full_stack.json"
echo
echo "== SETPOINT (LCM) -> LSL inlet through forearm-lsl-out, 1 kHz for ${FOREARM_BENCH_LSL_S:-60} s =="
"$build/bench/bench_lsl_out" --duration "${FOREARM_BENCH_LSL_S:-60}" --rate 1000 --out "$out/lsl_out.json"
echo "== LSL source: LSL sample -> IMU message at 1 kHz for ${FOREARM_BENCH_LATENCY_S:-60} s, 0 lost, next to the simulator; CPU of the source =="
"$build/bench/bench_lsl_source" --duration "${FOREARM_BENCH_LATENCY_S:-60}" --rate 1000 --out "$out/lsl_source.json"
echo
echo "== overlapping ADEV, 12 h at 100 Hz x 6 axes, 92 log-spaced tau, with intervals =="
"$build/bench/bench_allan" --write-raw "$out/imu_12h_100hz.f64" --out "$out/allan.json"
echo "-- whole process: forearm-allan on the raw float64 file (207 MB) --"
allan_cmd=("$build/bin/forearm-allan" "$out/imu_12h_100hz.f64" --columns 6 --rate 100 --taus log:92 \
  --plots off --quiet --out "$out/allan")
if [ -x /usr/bin/time ]; then
  /usr/bin/time -f "wall %e s, peak RSS %M kB (input 207360 kB)" "${allan_cmd[@]}"
else
  time "${allan_cmd[@]}"   # no GNU time here: wall time only, no peak RSS
fi
echo "-- the same with its default plots (target <= 3 s; CPU = user + sys of it and the plot processes) --"
allan_plots_cmd=("$build/bin/forearm-allan" "$out/imu_12h_100hz.f64" --columns 6 --rate 100 --taus log:92 \
  --quiet --out "$out/allan")
if [ -x /usr/bin/time ]; then
  /usr/bin/time -f "wall %e s, CPU %U + %S s" "${allan_plots_cmd[@]}" > /dev/null
else
  time "${allan_plots_cmd[@]}" > /dev/null
fi
rm -f "$out/imu_12h_100hz.f64"
echo
echo "== calibration vs truth: 50 poses at 100 Hz (bmx055), 10 poses, 1.5-s poses, tremor; 5 seeds each =="
"$build/bench/bench_calibration" --seeds 5 --out "$out/calibration.json"
echo
echo "== viz frame time, headless 640x480 (prosthesis target <= 8 ms median) =="
"$build/bench/bench_viz" --frames 300 --out "$out/viz.json"
echo
echo "== set-point -> displayed frame, live stack, headless prosthesis scene at 60 fps (target <= one frame) =="
bash "$(dirname "$0")/frame_latency.sh" "$build" "${FOREARM_BENCH_FRAME_S:-20}" "$out/frame_latency.json"
if command -v Xvfb > /dev/null; then
  echo
  echo "== the same with the viz in a window on Xvfb at 60 Hz: latency, frame interval, dropped frames =="
  WINDOWED=1 bash "$(dirname "$0")/frame_latency.sh" "$build" "${FOREARM_BENCH_FRAME_S:-20}" \
    "$out/frame_latency_windowed.json"
fi
if [ "$(id -u)" -eq 0 ]; then
  echo
  echo "== a rig across two network namespaces: set-point round trip, set-points heard across =="
  bash "$(dirname "$0")/rig_latency.sh" "$build" 20 1000 | tee "$out/rig_latency.txt"
fi
echo
echo "== serial link through a pty at 1 kHz: samples/s, bytes/s, forearm-acquire CPU =="
"$build/bench/bench_serial" --rate 1000 --duration 10 | tee "$out/serial.txt"
echo "results in $out"
