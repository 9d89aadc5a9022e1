#!/usr/bin/env bash
# The HTML player in a real browser: headless Chromium loads it from a sim output with
# #selftest, the page checks that the canvas draws and that the slider moves the robots, and
# this script checks the verdict, that the frames match the trajectory's kept steps, that the
# drawing is fast enough to play, and takes a screenshot.
# Usage: browser_player_test.sh SWARMFORM_BIN SOURCE_DIR WORK_DIR [SCENARIO MAX_STEPS MIN_FPS]
# (default: scenarios/zzu.yaml, its own step limit, 30 frames per second).
set -euo pipefail
bin=$1 src=$2 work=$3
scenario=${4:-$src/scenarios/zzu.yaml} max_steps=${5:-} min_fps=${6:-30}
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then echo "chromium is not installed (scripts/setup installs it)"; exit 1; fi
rm -rf "$work" && mkdir -p "$work"
if [ -n "$max_steps" ]; then  # the same scenario, stopped early
  sed -E "s/max_steps: [0-9]+/max_steps: $max_steps/" "$scenario" > "$work/scenario.yaml"
  scenario=$work/scenario.yaml
fi
"$bin" sim "$scenario" --out "$work/run" > "$work/sim.log" || true  # an early stop is exit 1
[ -s "$work/run/player.html" ] || { echo "FAIL: sim wrote no player"; cat "$work/sim.log"; exit 1; }
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update
       --disable-sync --no-first-run --disable-quic --user-data-dir="$work/profile"
       --host-resolver-rules="MAP * ~NOTFOUND")  # no name lookups: Chromium asks Google's hosts
# The page needs no network: Chromium runs in a network namespace of its own where it can (root),
# so nothing it tries leaves this machine.
isolate=()
if [ "$(id -u)" -eq 0 ] && unshare --net true 2>/dev/null; then isolate=(unshare --net); fi
url="file://$work/run/player.html#selftest"
timeout 300 "${isolate[@]}" "$browser" "${flags[@]}" --virtual-time-budget=5000 --dump-dom "$url" > "$work/dom.html" 2> "$work/chromium.log"
verdict=$(grep -o 'SELFTEST {[^<]*}' "$work/dom.html" || true)
echo "$verdict"
[ -n "$verdict" ] || { echo "FAIL: the page wrote no self-test verdict"; tail -5 "$work/chromium.log"; exit 1; }
echo "$verdict" | grep -q '"pass":true' || { echo "FAIL: the self-test did not pass"; exit 1; }
python3 - "$work" "${verdict#SELFTEST }" "$min_fps" <<'PY'
import csv, json, sys
work, verdict, min_fps = sys.argv[1], json.loads(sys.argv[2]), float(sys.argv[3])
report = json.load(open(f"{work}/run/report.json"))
robots, steps, every = len(report["robots"]), report["steps"], report["trajectory_every"]
kept = []  # the steps in trajectory.csv, in order, each with every robot
with open(f"{work}/run/trajectory.csv") as f:
    rows = csv.DictReader(f)
    count = {}
    for r in rows:
        k = int(r["step"])
        if not kept or kept[-1] != k: kept.append(k)
        count[k] = count.get(k, 0) + 1
fail = []
want = list(range(0, steps + 1, every)) + ([] if steps % every == 0 else [steps])
if kept != want: fail.append(f"trajectory.csv keeps steps {kept[:5]}... not every {every}th and the last")
if any(c != robots for c in count.values()): fail.append("a kept step lacks robots")
if verdict["frames"] != len(kept): fail.append(f"{verdict['frames']} frames in the player, {len(kept)} in the CSV")
if verdict["last_step"] != steps: fail.append(f"the player ends at step {verdict['last_step']}, the run at {steps}")
if verdict["robots"] != robots: fail.append("robot count")
if verdict["fps"] < min_fps: fail.append(f"{verdict['ms_per_frame']} ms per frame: {verdict['fps']} fps < {min_fps}")
print(f"{robots} robots, {steps} steps, every {every}: {len(kept)} frames, {verdict['ms_per_frame']} ms per frame ({verdict['fps']} fps)")
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
timeout 300 "${isolate[@]}" "$browser" "${flags[@]}" --virtual-time-budget=3000 --window-size=1100,900 \
  --screenshot="$work/player.png" "file://$work/run/player.html" 2>> "$work/chromium.log" || true
[ -s "$work/player.png" ] || { echo "FAIL: no screenshot"; exit 1; }
echo "PASS: screenshot $work/player.png"
