#!/usr/bin/env bash
# make demo: the in-silico tour. (1) The scripted live session: simulated IMU, tracker, viz,
# recorder. (2) Two short TAC cursor sessions done by the simulated participant (forearm-participant)
# through the real task runner: with the mouse, and with four-channel sEMG control through the
# real tracker. (3) forearm-report over everything, with its summary table.
# Usage: scripts/demo.sh BUILD_DIR SESSIONS_DIR
set -euo pipefail
build=${1:-build}
sessions=${2:-sessions}
bin="$build/bin"

echo "== 1/3 the scripted live session =="
"$bin/forearm-lab" --session-root "$sessions" --demo

echo
echo "== 2/3 TAC cursor task with the simulated participant (mouse, IMU control, four-channel sEMG) =="
for device in mouse imu emg4; do
  trials=6
  [ "$device" = emg4 ] && trials=4
  "$bin/forearm-lab" --session-root "$sessions" --task cursor --device "$device" \
    --simulated-participant --participant SIM01 --group able-bodied --participant-seed 1 \
    --runs 1 --trials-per-run "$trials" --autostart --frame-every-s 1 | grep -v '^\[lab\] started'
done

echo
echo "== 3/3 the report =="
"$bin/forearm-report" "$sessions" --out "$sessions/report" --title "forearm demo (simulated participant)"
