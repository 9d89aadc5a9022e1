#!/usr/bin/env bash
# Planning at record scale: `swarmform plan` on the five cases of scenarios/plan/ and
# scenarios/swarm10000.yaml, printing the wall time, the time per phase, the plan's cost and
# the peak memory. A case that does not finish within TIMEOUT seconds (default 120) is
# reported as such.
# Usage: [TIMEOUT=S] [BIN=DIR] bench/bench_plan_scale.sh [SCENARIO ...]   (BIN: build/bin)
set -euo pipefail
cd "$(dirname "$0")/.."
cases=("$@")
((${#cases[@]})) || cases=(scenarios/plan/roomy5000.yaml scenarios/swarm10000.yaml
  scenarios/plan/crowded10000.yaml scenarios/plan/letters16000.yaml
  scenarios/plan/obstacles2000.yaml)
work=$(mktemp -d /tmp/swarmform_bench_plan.XXXXXX)
trap 'rm -rf "$work"' EXIT
printf '%-20s %8s %12s %12s %16s %10s  %s\n' scenario "wall s" "grouping ms" "patterns ms" cost "peak MB" \
  result
for f in "${cases[@]}"; do
  python3 - "$f" "$work" "${TIMEOUT:-120}" <<'PY'
import os, re, resource, subprocess, sys, time
f, work, limit = sys.argv[1], sys.argv[2], float(sys.argv[3])
name = os.path.basename(f).removesuffix(".yaml")
t0 = time.monotonic()
try:
    p = subprocess.run([os.environ.get("BIN", "build/bin") + "/swarmform", "plan", f, "--out", f"{work}/{name}"],
                       capture_output=True, text=True, timeout=limit)
    wall, out, code = time.monotonic() - t0, p.stdout + p.stderr, p.returncode
except subprocess.TimeoutExpired:
    wall, out, code = time.monotonic() - t0, "", None
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # largest child so far
m = re.search(r"total cost ([\d.]+); grouping ([\d.]+) ms, patterns ([\d.]+) ms", out)
if code is None:
    result = f"did not finish in {limit:.0f} s"
elif code != 0:
    result = "exit %d: %s" % (code, out.strip().splitlines()[-1][:90])
else:
    result = "ok"
g, pt, cost = (m.group(2), m.group(3), m.group(1)) if m else ("-", "-", "-")
print(f"{name:<20} {wall:>8.2f} {g:>12} {pt:>12} {cost:>16} {peak:>10.0f}  {result}")
PY
done
