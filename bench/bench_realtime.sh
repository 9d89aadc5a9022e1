#!/usr/bin/env bash
# Realtime emulation against the lock step: the same scenario run to completion by `swarmform
# sim` and by `swarmform run --clock realtime` (one host), with the realtime run's steps, total
# distance (and its ratio to the lock step's), contacts, least distance, data age of the robot
# agents (p95 and max, in steps) and how far it fell behind the wall clock (p95 steps).
# Usage: bench/bench_realtime.sh [SCENARIO ...]   (default: scenarios/zzu.yaml
#        scenarios/swarm2000.yaml); RUN_ARGS="--robots-per-agent 100" passes a layout.
set -euo pipefail
cd "$(dirname "$0")/.."
scenarios=("$@")
((${#scenarios[@]})) || scenarios=(scenarios/zzu.yaml scenarios/swarm2000.yaml)
bin=build/bin/swarmform
work=$(mktemp -d /tmp/swarmform_bench_realtime.XXXXXX)
trap 'rm -rf "$work"' EXIT
printf '%-12s %10s %10s %12s %8s %9s %10s %12s %10s\n' scenario "sim steps" "rt steps" \
  "rt distance" "x sim" contacts "least" "age p95/max" "behind p95"
for f in "${scenarios[@]}"; do
  name=$(basename "$f" .yaml)
  "$bin" sim "$f" --out "$work/sim_$name" >/dev/null 2>&1 || true
  # shellcheck disable=SC2086  # RUN_ARGS is a list of options
  "$bin" run "$f" --clock realtime --domain 201 --out "$work/rt_$name" ${RUN_ARGS:-} \
    >"$work/rt_$name.log" 2>&1 || true
  python3 - "$work" "$name" <<'PY'
import json, sys
work, name = sys.argv[1], sys.argv[2]
try:
    sim = json.load(open(f"{work}/sim_{name}/report.json"))
    rt = json.load(open(f"{work}/rt_{name}/report.json"))
except Exception as e:
    print(f"{name:<12} failed: {e}"); sys.exit(0)
age = rt.get("data_age", {}).get("robot agent", {}).get("steps", {})
behind = rt.get("behind", {}).get("robot agent", {}).get("p95", "-")
formed = "" if rt["formed"] else " (not formed)"
print(f"{name:<12} {sim['steps']:>10} {rt['steps']:>10} {rt['total_distance']:>12.1f} "
      f"{rt['total_distance'] / sim['total_distance']:>8.3f} {rt['contacts']:>9} "
      f"{rt['min_robot_distance']:>10.4f} {str(age.get('p95', '-')) + '/' + str(age.get('max', '-')):>12} "
      f"{behind:>10}{formed}")
PY
done
