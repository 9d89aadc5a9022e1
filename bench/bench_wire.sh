#!/usr/bin/env bash
# The distributed run at scale: steps/s of `swarmform run` (lock step, one host) beside the
# in-process `swarmform sim` of the same scenario, and the payload bytes delivered per robot
# per step. Scenarios of N robots in letters of 100 at random starts, in a workspace that
# grows with N, each stepped a fixed number of steps (planning and startup not counted).
# Usage: bench/bench_wire.sh [STEPS] [N ...]   (default: 200 steps; 500 2000 10000 robots)
# RUN_ARGS="--robots-per-agent 1000 --groups-per-agent 20" passes a layout to `swarmform run`.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-200}
shift || true
sizes=("$@")
((${#sizes[@]})) || sizes=(500 2000 10000)
bin=build/bin/swarmform
work=$(mktemp -d /tmp/swarmform_bench_wire.XXXXXX)
trap 'rm -rf "$work"' EXIT
letters=(A B C D E F G H I J K L M N O P Q R S T U V W X Y Z)
printf '%8s %8s %12s %12s %8s %16s %8s\n' robots letters "sim steps/s" "run steps/s" ratio \
  "B/robot/step" identical
for n in "${sizes[@]}"; do
  k=$(((n + 99) / 100))
  # About 25,000 square units per letter of 100 robots of radius 1 (roomy), in a 3:2 workspace.
  w=$(python3 -c "import math; print(int(math.ceil(math.sqrt($k * 25000 * 1.5))))")
  h=$((w * 2 / 3))
  f="$work/wire$n.yaml"
  {
    echo "name: wire$n"
    echo "workspace: {min: [0, 0], max: [$w, $h]}"
    echo "robots: {count: $n, radius: 1.0, max_speed: 2.0, max_accel: 4.0, start: {random: {seed: 1}}}"
    echo "patterns:"
    for ((g = 0; g < k; g++)); do
      size=$((g < k - 1 ? 100 : n - 100 * (k - 1)))
      echo "  - {glyph: ${letters[$((g % 26))]}, robots: $size}"
    done
    echo "controller: {dt: 0.05, goal_tolerance: 0.05, max_steps: $steps}"
    echo "solver: {max_nodes: 2000000}"
  } >"$f"
  "$bin" sim "$f" --out "$work/sim$n" >/dev/null 2>&1 || true
  # shellcheck disable=SC2086  # RUN_ARGS is a list of options
  "$bin" run "$f" --domain 200 --out "$work/run$n" ${RUN_ARGS:-} >"$work/run$n.log" 2>&1 || true
  python3 - "$work" "$n" "$k" <<'PY'
import json, sys, filecmp
work, n, k = sys.argv[1], sys.argv[2], sys.argv[3]
try:
    sim = json.load(open(f"{work}/sim{n}/report.json"))
    run = json.load(open(f"{work}/run{n}/report.json"))
except Exception as e:
    print(f"{n:>8} {k:>8}  failed: {e} (see the run's log)"); sys.exit(0)
same = filecmp.cmp(f"{work}/sim{n}/trajectory.csv", f"{work}/run{n}/trajectory.csv", shallow=False)
s, r = sim["steps_per_s"], run["steps_per_s"]
b = run.get("wire", {}).get("bytes_read_per_robot_per_step", float("nan"))
print(f"{n:>8} {k:>8} {s:>12.0f} {r:>12.0f} {r / s:>8.2f} {b:>16.0f} {str(same):>8}")
PY
done
