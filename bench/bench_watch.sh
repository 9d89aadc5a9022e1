#!/usr/bin/env bash
# What the live view costs and does (docs/watch.md, docs/results.md "Live view"):
#  1. a lock-step ZZU run's rate (36 processes, Cyclone DDS) without a watcher and with one,
#     alternating, medians of RUNS runs, and their ratio; every watched trajectory is sim's;
#  2. the page in headless Chromium at 10,000 robots (scenarios/swarm10000.yaml cut to STEPS
#     steps, lock step): its frame rate by its own timer, its draw time, and the latency from a
#     state's publication to its drawing (p50/p95/max);
#  3. the same latency on a realtime ZZU run: 8 processes (4 robot agents of 8 robots), and 36
#     (a robot agent per robot, as the CI test Browser.LiveViewDuringARealtimeRun has it).
# Needs root (the browser runs in a network namespace of its own, tests/browser_live_test.sh).
# Usage: bench/bench_watch.sh [RUNS] [STEPS]   (default 5, 400)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5} steps=${2:-400}
work=$(mktemp -d /tmp/swarmform_bench_watch.XXXXXX)
trap 'rm -rf "$work"' EXIT
bin=build/bin/swarmform
$bin sim scenarios/zzu.yaml --out "$work/sim" > /dev/null
plain="" watched=""
for ((r = 0; r < runs; r++)); do
  for mode in plain watched; do
    flags=$([ "$mode" = watched ] && echo "--watch --watch-linger 0" || true)
    out=$($bin run scenarios/zzu.yaml --domain 204 --out "$work/$mode" $flags 2>&1) ||
      { echo "$out" | tail -5; echo "FAIL: $mode"; exit 1; }
    rate=$(echo "$out" | grep -oE '[0-9]+ steps/s' | grep -oE '[0-9]+')
    if [ "$mode" = plain ]; then plain+="$rate "; else watched+="$rate "; fi
    cmp -s "$work/$mode/trajectory.csv" "$work/sim/trajectory.csv" ||
      { echo "FAIL: the $mode trajectory differs from sim's"; exit 1; }
  done
done
median() { tr ' ' '\n' | grep . | sort -n | awk '{a[NR]=$1} END {print (NR ? a[int((NR + 1) / 2)] : 0)}'; }
p=$(echo "$plain" | median) w=$(echo "$watched" | median)
echo "ZZU lock step, 36 processes, cyclonedds, $runs runs each (steps/s): without a watcher $plain-> $p; with one $watched-> $w"
echo "  ratio $(python3 -c "print(f'{$w / $p:.3f}')") x (target >= 0.95); every trajectory identical to sim"

page() {  # NAME SCENARIO ROBOTS PROCS RUN-OPTIONS...: the page's own figures in one line
  local name=$1 scenario=$2 robots=$3 procs=$4
  shift 4
  # MEASURE: no screenshots during the run (each stalls the page for a moment).
  MEASURE=1 tests/browser_live_test.sh "$bin" "$PWD" "$work/$name" 205 "$scenario" "$robots" "$procs" 0 "$@" \
    > "$work/$name.log" 2>&1 || { tail -5 "$work/$name.log"; echo "FAIL: $name"; exit 1; }
  local rate; rate=$(grep -oE "[0-9]+ steps/s" "$work/$name/run.log" | head -1)
  grep -m1 "^LIVE " "$work/$name.log" | cut -c6- | python3 -c "
import json, sys
v = json.load(sys.stdin); l = v['latency']; t = v.get('transit') or {}
w = json.load(open('$work/$name/status.json'))
h, g = w['heard_ms'], w['lag_ms']
print(f\"  $name ($rate): {v['robotsDrawn']} robots, {v['fps']} fps by the page's timer, {v['drawMs']:.2f} ms a draw, \"
      f\"{v['frames']} frames; latency p50 {l['p50']:.0f} / p95 {l['p95']:.0f} / max {l['max']:.0f} ms ({l['count']} frames)\")
print(f\"    of which p50 / p95: DDS to the watcher {h['p50']} / {h['p95']} ms, to the frame {g['p50']} / {g['p95']} ms, \"
      f\"frame to the page {t.get('p50', 0):.0f} / {t.get('p95', 0):.0f} ms\")"
}
echo "the page in headless Chromium (latency counted from a second after its first robots drawn):"
MAX_STEPS=$steps page swarm10000 scenarios/swarm10000.yaml 10000 auto --clock lockstep
page zzu_realtime scenarios/zzu.yaml 32 auto --clock realtime --robots-per-agent 8
page zzu_realtime_36 scenarios/zzu.yaml 32 36 --clock realtime
