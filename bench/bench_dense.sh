#!/usr/bin/env bash
# Dense shapes (docs/results.md "Dense shapes"): for UNCC-600 and the dense square and disc,
# `swarmform sim` (and with RUN=1 also `swarmform run`, lock step, which must match sim bit for
# bit), printing formed, contacts, the makespan over the straight-line bound (the longest
# start-to-goal distance of the plan over V_p) and the total distance over the straight-line
# sum. With OLD=path/to/an/older/swarmform the same for that build, side by side.
# Usage: bench/bench_dense.sh   (RUN=1, OLD=... optional)
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d /tmp/swarmform_bench_dense.XXXXXX)
trap 'rm -rf "$work"' EXIT
builds=("build/bin/swarmform")
[ -n "${OLD:-}" ] && builds+=("$OLD")
figures() {  # report.json -> one line of figures
  python3 - "$1" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
starts = r["starts"]
longest = total = 0.0
for g in r["groups"]:
    for robot, goal in zip(g["robots"], g["goals"]):
        d = math.dist(starts[robot], goal)
        longest, total = max(longest, d), total + d
bound = longest / r["max_speed"]
at = "formed" if r["formed"] else "NOT formed"
print(f"{at:>10} {r['steps']:>6} steps {r['sim_time_s']:7.2f} s = {r['sim_time_s'] / bound:5.2f} x "
      f"bound {bound:5.2f} s   distance {r['total_distance'] / total:5.3f} x {total:7.1f}   "
      f"contacts {r['contacts']}")
PY
}
printf '%-13s %-28s %s\n' scenario build figures
for sc in uncc600 dense_square dense_disc; do
  for i in "${!builds[@]}"; do
    b=${builds[$i]}
    $b sim scenarios/$sc.yaml --out "$work/$sc.$i" > /dev/null 2>&1 || true
    printf '%-13s %-28s %s\n' "$sc" "$([ "$i" = 0 ] && echo sim || echo "sim ($b)")" \
      "$(figures "$work/$sc.$i/report.json")"
  done
  if [ -n "${RUN:-}" ]; then
    build/bin/swarmform run scenarios/$sc.yaml --domain 205 --out "$work/run_$sc" > /dev/null 2>&1 || true
    cmp -s "$work/run_$sc/trajectory.csv" "$work/$sc.0/trajectory.csv" && same="same as sim" || same="DIFFERS from sim"
    printf '%-13s %-28s %s (%s)\n' "$sc" "run" "$(figures "$work/run_$sc/report.json")" "$same"
  fi
done
