#!/usr/bin/env bash
# make demo: the in-silico version of the thesis' two-DoF user test (§5.5.1, §6.3.1). The
# two-DoF protocol (four-channel sEMG cursor and repositioning tasks, the alignment, IMU control
# cursor and repositioning tasks, the mouse), shortened to one run of a few trials per block, done
# by one simulated participant of each group through the real processes (forearm-lab: recorder,
# tracker, headless viz, task runner, simulated participant), then forearm-report over both
# sessions with its summary table.
# Usage: scripts/demo.sh BUILD_DIR SESSIONS_DIR [TRIALS_PER_BLOCK]; writes SESSIONS_DIR/demo-<time>/
set -euo pipefail
build=${1:-build}
trials=${3:-6}
bin="$build/bin"
start=$(date +%s)
# One folder per demo run, so that its report is of this run only (the sessions folder keeps them).
sessions="${2:-sessions}/demo-$(date +%Y%m%d-%H%M%S)"

step=0
for who in "SIM-AB01 able-bodied 1" "SIM-PU01 prosthesis-user 2"; do
  read -r id group seed <<<"$who"
  step=$((step + 1))
  echo "== $step/3 two-DoF protocol, simulated participant $id ($group) =="
  "$bin/forearm-lab" --session-root "$sessions" --protocol two-dof --simulated-participant \
    --participant "$id" --group "$group" --participant-seed "$seed" \
    --runs 1 --trials-per-run "$trials" --autostart --frame-every-s 2 | grep -v '^\[lab\] started'
  echo
done

echo "== 3/3 the report =="
"$bin/forearm-report" "$sessions" --out "$sessions/report" --title "forearm demo: two-DoF protocol, simulated participants"
echo "demo took $(( $(date +%s) - start )) s"
