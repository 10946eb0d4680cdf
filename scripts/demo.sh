#!/usr/bin/env bash
# make demo: the in-silico version of the thesis' two-DoF user test (§5.5.1, §6.3.1). The
# two-DoF protocol (four-channel sEMG cursor and repositioning tasks, the alignment, IMU control
# cursor and repositioning tasks, the mouse), shortened to one run of a few trials per block (and
# one guided-training target before each sEMG and IMU block, placed by forearm-lab's simulated
# conductor: enough to run the training's whole path, not enough to lengthen the demo much), done
# by one simulated participant of each group through the real processes (forearm-lab: recorder,
# tracker, headless viz, task runner, simulated participant), then forearm-report over both
# sessions with its summary table, and the "Simulated figures next to the thesis'" table (docs/study.md)
# regenerated from this run (report/thesis_table.md: the pipeline columns from these sessions, the
# in-process columns from forearm-participant --group-study, the model without the nodes).
# Usage: scripts/demo.sh BUILD_DIR SESSIONS_DIR [TRIALS_PER_BLOCK]; writes SESSIONS_DIR/demo-<time>/
set -euo pipefail
build=${1:-build}
trials=${3:-6}
bin="$build/bin"
start=$(date +%s)
# One folder per demo run, so that its report is of this run only (the sessions folder keeps them).
sessions="${2:-sessions}/demo-$(date +%Y%m%d-%H%M%S)"

# A multicast port of this run's own (7600-7699, below the tests' ports), so that other forearm
# processes on the machine (a rig on the default port, tests, another demo) neither hear nor
# disturb it.
url="udpm://239.255.76.67:$((7600 + $$ % 100))?ttl=0"

step=0
for who in "SIM-AB01 able-bodied 1" "SIM-PU01 prosthesis-user 2"; do
  read -r id group seed <<<"$who"
  step=$((step + 1))
  echo "== $step/3 two-DoF protocol, simulated participant $id ($group) =="
  # A last guard: a session that has not ended after 10 minutes (none should) is stopped (SIGINT:
  # forearm-lab stops its nodes in order), its folder removed, and the participant's protocol run
  # once more.
  for attempt in 1 2; do
    set +e
    timeout --signal=INT --kill-after=60 600 "$bin/forearm-lab" --lcm-url "$url" --session-root "$sessions" \
      --protocol two-dof --simulated-participant --participant "$id" --group "$group" \
      --participant-seed "$seed" --runs 1 --trials-per-run "$trials" --training-targets 1 --autostart --frame-every-s 2 |
      grep -v '^\[lab\] started'
    rc=${PIPESTATUS[0]}
    set -e
    [ "$rc" -eq 0 ] && break
    echo "demo: the session of $id ended with code $rc (124: stalled for 10 minutes)"
    rm -rf "${sessions:?}/$id"
    [ "$attempt" -eq 2 ] && exit 1
    echo "demo: running $id's protocol once more"
  done
  echo
done

echo "== 3/3 the report =="
"$bin/forearm-participant" --group-study "$sessions/in-process-study.csv"
"$bin/forearm-report" "$sessions" --out "$sessions/report" --in-process "$sessions/in-process-study.csv" \
  --title "forearm demo: two-DoF protocol, simulated participants"
took=$(( $(date +%s) - start ))
printf '\nPipeline: scripts/demo.sh, %s trials per block, on %s cores; it took %s s.\n' \
  "$trials" "$(nproc)" "$took" >>"$sessions/report/thesis_table.md"
echo
cat "$sessions/report/thesis_table.md"
echo "demo took $took s"
