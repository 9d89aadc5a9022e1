#!/usr/bin/env bash
# The HTML player in a real browser: headless Chromium loads it from a sim output with
# #selftest, the page checks that the canvas draws and that the slider moves the robots, and
# this script checks the verdict, that the frame count matches the trajectory, and takes a
# screenshot. Usage: browser_player_test.sh SWARMFORM_BIN SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then echo "chromium is not installed (scripts/setup installs it)"; exit 1; fi
rm -rf "$work" && mkdir -p "$work"
"$bin" sim "$src/scenarios/zzu.yaml" --out "$work/run" > "$work/sim.log"
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update
       --disable-sync --no-first-run --disable-quic --user-data-dir="$work/profile")
url="file://$work/run/player.html#selftest"
timeout 120 "$browser" "${flags[@]}" --virtual-time-budget=5000 --dump-dom "$url" > "$work/dom.html" 2> "$work/chromium.log"
verdict=$(grep -o 'SELFTEST {[^<]*}' "$work/dom.html" || true)
echo "$verdict"
[ -n "$verdict" ] || { echo "FAIL: the page wrote no self-test verdict"; tail -5 "$work/chromium.log"; exit 1; }
echo "$verdict" | grep -q '"pass":true' || { echo "FAIL: the self-test did not pass"; exit 1; }
steps=$(grep -o '"steps": *[0-9]*' "$work/run/report.json" | head -1 | grep -o '[0-9]*$')
frames=$(echo "$verdict" | grep -o '"frames":[0-9]*' | grep -o '[0-9]*$')
stride=$(echo "$verdict" | grep -o '"stride":[0-9]*' | grep -o '[0-9]*$')
expected=$(( (steps + 1 + stride - 1) / stride ))
[ "$frames" -eq "$expected" ] || { echo "FAIL: $frames frames in the player, the trajectory has $((steps + 1)) steps (stride $stride)"; exit 1; }
rows=$(( $(wc -l < "$work/run/trajectory.csv") - 1 ))
[ "$rows" -eq $(( (steps + 1) * 32 )) ] || { echo "FAIL: trajectory.csv has $rows rows"; exit 1; }
timeout 120 "$browser" "${flags[@]}" --virtual-time-budget=3000 --window-size=1100,900 \
  --screenshot="$work/player.png" "file://$work/run/player.html" 2>> "$work/chromium.log" || true
[ -s "$work/player.png" ] || { echo "FAIL: no screenshot"; exit 1; }
echo "PASS: $frames frames, screenshot $work/player.png"
