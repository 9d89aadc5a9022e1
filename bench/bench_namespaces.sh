#!/usr/bin/env bash
# The distributed run across hosts at size: four network namespaces (the coordinator and one
# group agent hosting every group in one, a robot agent in each of the other three) run
# scenarios/swarm2000.yaml or swarm10000.yaml for STEPS steps, and the script prints the run's
# steps/s beside `swarmform sim`'s and whether the trajectories are identical. Needs root.
# Usage: [TWINS=auto|on|off] [DEAL=spatial|turns] bench/bench_namespaces.sh [STEPS] [N ...]
#   (default: 300 steps; 2000 10000 robots; twins as the launch plan says, docs/dds-notes.md 9c;
#   the groups dealt to the robot hosts in runs that lie together, or in turn)
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-300}
shift || true
sizes=("$@")
((${#sizes[@]})) || sizes=(2000 10000)
work=$(mktemp -d /tmp/swarmform_bench_ns.XXXXXX)
trap 'rm -rf "$work"' EXIT
domain=190
for n in "${sizes[@]}"; do
  [ -f "scenarios/swarm$n.yaml" ] || { echo "no scenarios/swarm$n.yaml"; exit 2; }
  sed -E "s/max_steps: [0-9]+/max_steps: $steps/; s/^name: .*/name: ns$n/" "scenarios/swarm$n.yaml" \
    > "$work/swarm$n.yaml"
  domain=$((domain + 1))
  echo "== $n robots, $steps steps, 4 namespaces (Cyclone DDS, twins ${TWINS:-auto}, deal ${DEAL:-spatial})"
  deploy/test_namespaces.sh build/bin/swarmform "$PWD" "$work/ns$n" "$domain" cyclonedds \
    "$work/swarm$n.yaml" 3 | grep -E "steps/s|wire:|PASS|FAIL"
done
