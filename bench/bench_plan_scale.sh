#!/usr/bin/env bash
# Planning at record scale: `swarmform plan` on the five cases of scenarios/plan/ and
# scenarios/swarm10000.yaml, printing the wall time, the time per phase, the plan's cost, its
# gap to the lower bound (0: proven optimal), the cost of the greedy sequential placement where
# the heuristic layout search ran (it starts from the better of that and other layouts, so it
# is never worse), and the peak memory. A case that does not finish within TIMEOUT seconds (default 120) is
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
printf '%-16s %7s %11s %11s %15s %8s %15s %8s  %s\n' scenario "wall s" "grouping ms" \
  "patterns ms" cost "gap %" "greedy cost" "peak MB" result
for f in "${cases[@]}"; do
  python3 - "$f" "$work" "${TIMEOUT:-120}" <<'PY'
import json, os, re, resource, subprocess, sys, time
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
gap = greedy = "-"
if code == 0:
    plan = json.load(open(f"{work}/{name}/plan.json"))
    gap = f"{100 * plan['gap']:.2f}" if 'gap' in plan else '-'
    greedy = f"{plan['greedy_cost']:.3f}" if plan.get("greedy_cost") else "-"
print(f"{name:<16} {wall:>7.2f} {g:>11} {pt:>11} {cost:>15} {gap:>8} {greedy:>15} {peak:>8.0f}  {result}")
PY
done
