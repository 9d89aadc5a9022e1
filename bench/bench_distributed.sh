#!/usr/bin/env bash
# Speed of the distributed system on this host: steps per second in lock step and the time
# from start until the steps begin (discovery, grouping, planning), per vendor and layout.
# Usage: bench/bench_distributed.sh [REPEATS]   (run on an idle machine; figures in docs/results.md)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-3}
cli=build/bin/swarmform
[ -x "$cli" ] || { echo "build first: scripts/setup"; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
domain=200
printf "%-44s %-11s %10s %10s %10s\n" "layout" "dds" "steps/s" "startup s" "processes"
run() {  # label scenario dds args...
  local label=$1 scen=$2 dds=$3; shift 3
  local best_rate=0 best_start=99 procs=0
  for _ in $(seq "$repeats"); do
    domain=$((domain + 1))
    "$cli" run "scenarios/$scen" --dds "$dds" --domain "$domain" --out "$out/r" "$@" > "$out/log" 2>&1 || true
    read -r rate start < <(python3 - "$out/r/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(r.get("steps_per_s", 0), r.get("startup_s", 0))
PY
)
    procs=$(grep -o 'starting [0-9]*' "$out/log" | grep -o '[0-9]*')
    best_rate=$(python3 -c "print(max($best_rate, $rate))")
    best_start=$(python3 -c "print(min($best_start, $start))")
  done
  printf "%-44s %-11s %10.0f %10.2f %10s\n" "$label" "$dds" "$best_rate" "$best_start" "$procs"
}
for dds in fastdds cyclonedds mixed; do
  run "ZZU, one process per robot" zzu.yaml "$dds"
  run "ZZU, 4 robot agents x 8 robots" zzu.yaml "$dds" --robots-per-agent 8
done
# 1500 steps of 600 robots: UNCC-600 forms in 220, so its slow test variant (V_p = 0.02, the
# same work per step), as a scenario copy.
sed -e "s|file: ../data/|file: $PWD/scenarios/data/|" -e 's/max_steps: [0-9]*/max_steps: 1500/' \
  scenarios/tests/uncc600_slow.yaml \
  > "$out/uncc1500.yaml"
cp "$out/uncc1500.yaml" scenarios/.bench_uncc1500.yaml
trap 'rm -rf "$out" scenarios/.bench_uncc1500.yaml' EXIT
for dds in fastdds cyclonedds mixed; do
  run "UNCC-600 (1500 steps), 4 groups, 4 agents" .bench_uncc1500.yaml "$dds" --robots-per-agent 150 \
    --groups-per-agent 1
done
