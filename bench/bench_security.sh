#!/usr/bin/env bash
# The cost of DDS-Security: a scenario run plain and secure (`--secure`, a fresh key set) with
# the same layout, for each vendor (mixed is refused secured: bench/probe_secure_mixed.sh),
# alternating; each cell is the median of RUNS runs (steps/s of the formation, startup apart)
# and the secure/plain ratio. Every secure trajectory is checked against sim's.
# Usage: bench/bench_security.sh [RUNS] [SCENARIO]   (default 3, scenarios/zzu.yaml)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3} scenario=${2:-scenarios/zzu.yaml}
work=$(mktemp -d /tmp/swarmform_bench_security.XXXXXX)
trap 'rm -rf "$work"' EXIT
build/bin/swarmform sim "$scenario" --out "$work/sim" > /dev/null || true  # a step limit is exit 1
# The layout of a secure run (fewer, fuller processes), given to both.
layout=$(python3 -c "
import os, yaml
s = yaml.safe_load(open('$scenario'))
agents = max(2, os.cpu_count())
print(f'--robots-per-agent {-(-s[\"robots\"][\"count\"] // agents)} --groups-per-agent {len(s[\"patterns\"])}')")
declare -A rates
for ((r = 0; r < runs; r++)); do
  for dds in cyclonedds fastdds; do
    for mode in plain secure; do
      flags=$([ "$mode" = secure ] && echo --secure || true)
      # A scenario cut short for a benchmark ends at its step limit: exit 1 with that reason.
      out=$(build/bin/swarmform run "$scenario" --dds "$dds" --domain 203 $layout --out "$work/$mode" $flags 2>&1) ||
        echo "$out" | grep -q "step limit" || { echo "$out" | tail -5; echo "FAIL: $dds $mode"; exit 1; }
      rates[$dds,$mode]+="$(echo "$out" | grep -oE '[0-9]+ steps/s' | grep -oE '[0-9]+') "
      if [ "$mode" = secure ] && ! cmp -s "$work/secure/trajectory.csv" "$work/sim/trajectory.csv"; then
        echo "FAIL: the secure $dds trajectory differs from sim's"; exit 1
      fi
    done
  done
done
median() { tr ' ' '\n' | grep . | sort -n | awk '{a[NR]=$1} END {print (NR ? a[int((NR + 1) / 2)] : 0)}'; }
echo "$scenario ($layout), medians of $runs runs; every secure trajectory identical to sim"
printf '%-11s %14s %14s %8s\n' vendor plain secure ratio
for dds in cyclonedds fastdds; do
  p=$(echo "${rates[$dds,plain]}" | median) s=$(echo "${rates[$dds,secure]}" | median)
  printf '%-11s %8s steps/s %8s steps/s %6s x\n' "$dds" "$p" "$s" "$(python3 -c "print(f'{$s / $p:.2f}')")"
done
