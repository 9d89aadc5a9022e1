#!/usr/bin/env bash
# The live view in a real browser during a run: in a network namespace of its own (nothing it
# does can leave this machine), `swarmform run --watch` runs a scenario while headless Chromium,
# driven by chromedriver (tests/live_view_driver.py), watches the page: the step counter rises,
# the robots are drawn, the process table is complete, two screenshots differ, and after the
# run the page says it ended and why.
# Usage: browser_live_test.sh SWARMFORM_BIN SOURCE_DIR WORK_DIR DOMAIN [SCENARIO ROBOTS PROCS
#        MIN_FPS [RUN OPTIONS...]]   (default: scenarios/zzu.yaml, realtime, 32 robots, 36 processes;
#        PROCS "auto": as many as the run says it starts)
# MAX_STEPS=N: the scenario stopped after N steps; then the run ends at its step limit (exit 1)
# and the page must say so.
set -euo pipefail
bin=$1 src=$2 work=$3 domain=$4
scenario=${5:-$src/scenarios/zzu.yaml} robots=${6:-32} procs=${7:-36} min_fps=${8:-0}
shift $(( $# < 8 ? $# : 8 ))
run_options=("$@")
[ ${#run_options[@]} -gt 0 ] || run_options=(--clock realtime)
for tool in chromium chromedriver ip; do
  command -v $tool > /dev/null || { echo "$tool is not installed (scripts/setup installs it)"; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root for its network namespace"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
expect_exit=0
if [ -n "${MAX_STEPS:-}" ]; then
  sed -E "s/max_steps: [0-9]+/max_steps: $MAX_STEPS/" "$scenario" > "$work/scenario.yaml"
  scenario=$work/scenario.yaml expect_exit=1
fi
ns=swarmform_live_$$
ip netns add $ns
cleanup() { ip netns pids $ns 2>/dev/null | xargs -r kill -9 2>/dev/null || true; ip netns del $ns 2>/dev/null || true; }
trap cleanup EXIT
ip netns exec $ns ip link set lo up
inside() { ip netns exec $ns "$@"; }

inside chromedriver --port=9515 > "$work/chromedriver.log" 2>&1 &
for _ in $(seq 50); do inside python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:9515/status')" 2>/dev/null && break; sleep 0.1; done
inside python3 "$src/tests/live_view_driver.py" "$work/url" "$work" --robots "$robots" \
  --min-fps "$min_fps" --seconds 240 ${MEASURE:+--measure} > "$work/driver.log" 2>&1 &
driver_pid=$!
for _ in $(seq 600); do [ -e "$work/browser.ready" ] && break; sleep 0.1; done
[ -e "$work/browser.ready" ] || { echo "FAIL: the browser did not start"; cat "$work/driver.log"; exit 1; }
inside "$bin" run "$scenario" --watch --watch-port 8480 --watch-linger 8 --domain "$domain" \
  --out "$work/run" "${run_options[@]}" > "$work/run.log" 2>&1 &
run_pid=$!
for _ in $(seq 100); do grep -q "^live view: " "$work/run.log" && break; sleep 0.1; done
url=$(grep -m1 -o "http://127.0.0.1:[0-9]*/" "$work/run.log" || true)
[ -n "$url" ] || { echo "FAIL: run printed no live view address"; cat "$work/run.log"; exit 1; }
head -1 "$work/run.log" | grep -q "^live view: " || { echo "FAIL: the address is not the first line"; exit 1; }
for _ in $(seq 100); do grep -q "starting [0-9]* processes" "$work/run.log" && break; sleep 0.1; done
[ "$procs" != auto ] || procs=$(grep -m1 -o "starting [0-9]* processes" "$work/run.log" | grep -o "[0-9]*")
echo "$url $procs" > "$work/url.part" && mv "$work/url.part" "$work/url"
set +e
wait $driver_pid
verdict=$?
cat "$work/driver.log"
inside python3 -c "import sys, urllib.request; print(urllib.request.urlopen(sys.argv[1]).read().decode())" \
  "${url}api/status" > "$work/status.json" 2>/dev/null
wait $run_pid  # the watcher shows the end for 8 s, then the run returns
run_code=$?
set -e
cat "$work/status.json" 2>/dev/null && echo
[ $verdict -eq 0 ] || { echo "FAIL: the page (see $work)"; tail -5 "$work/run.log"; exit 1; }
[ $run_code -eq $expect_exit ] || { echo "FAIL: the run exited with $run_code"; cat "$work/run.log"; exit 1; }
echo "PASS: screenshots $work/live_1.png $work/live_2.png $work/live_end.png"
