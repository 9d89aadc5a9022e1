#!/usr/bin/env bash
# The multi-host test: three network namespaces stand for three hosts, joined by veth pairs
# to a bridge on a private /24 that exists only inside them. The coordinator and the group
# agents run on one, the robot agents on the other two, over DDS between the namespaces.
# The trajectory must equal `swarmform sim`'s. Everything it made is removed at the end.
# Usage: test_namespaces.sh SWARMFORM SOURCE_DIR WORK_DIR DOMAIN [DDS]
set -euo pipefail
cli=$1 src=$2 work=$3 domain=$4 dds=${5:-mixed}
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then echo "SKIP: needs root and iproute2"; exit 77; fi
tag=sf$$                       # unique names: parallel runs do not collide
net=10.213.$(( $$ % 200 + 20 ))  # a private /24 that only the namespaces know
ns=("${tag}a" "${tag}b" "${tag}c")
cleanup() {
  for n in "${ns[@]}"; do ip netns pids "$n" 2>/dev/null | xargs -r kill -9 2>/dev/null || true; done
  for n in "${ns[@]}"; do ip netns del "$n" 2>/dev/null || true; done
}
trap cleanup EXIT
rm -rf "$work"; mkdir -p "$work"

for n in "${ns[@]}"; do ip netns add "$n"; ip -n "$n" link set lo up; done
# Namespace a holds the bridge; b and c hang off it by veth pairs.
ip -n "${ns[0]}" link add br0 type bridge
ip -n "${ns[0]}" link set br0 up
ip -n "${ns[0]}" addr add "$net.1/24" dev br0
i=2
for n in "${ns[1]}" "${ns[2]}"; do
  ip link add "${tag}p$i" type veth peer name "${tag}q$i"
  ip link set "${tag}p$i" netns "${ns[0]}"
  ip link set "${tag}q$i" netns "$n"
  ip -n "${ns[0]}" link set "${tag}p$i" master br0 up
  ip -n "$n" link set "${tag}q$i" name eth0
  ip -n "$n" addr add "$net.$i/24" dev eth0
  ip -n "$n" link set eth0 up
  i=$((i + 1))
done

cat > "$work/plan.yaml" <<PLAN
# Written by deploy/test_namespaces.sh: three hosts, each a network namespace.
scenario: $src/scenarios/zzu.yaml
dds: $dds
domain: $domain
hosts:
  - {name: a, address: $net.1, netns: ${ns[0]}, coordinator: true, groups: 0-2}
  - {name: b, address: $net.2, netns: ${ns[1]}, robots: 0-15, robots_per_agent: 8}
  - {name: c, address: $net.3, netns: ${ns[2]}, robots: 16-31, robots_per_agent: 4}
PLAN
"$cli" launch "$work/plan.yaml" --out "$work/run" > "$work/launch.log" 2>&1 || { cat "$work/launch.log"; echo FAIL: the launch failed; exit 1; }
"$cli" sim "$src/scenarios/zzu.yaml" --out "$work/sim" > /dev/null
if cmp -s "$work/run/trajectory.csv" "$work/sim/trajectory.csv"; then
  echo "PASS: 3 namespaces, $(grep -c . "$work/run/trajectory.csv") trajectory lines identical to swarmform sim"
else
  echo "FAIL: the trajectory differs from swarmform sim's"; exit 1
fi
