#!/usr/bin/env bash
# The multi-host test: network namespaces stand for hosts, joined by veth pairs to a bridge
# on a private /24 that exists only inside them. The coordinator and the group agents run on
# one, the robot agents on the others, over DDS between the namespaces. The trajectory must
# equal `swarmform sim`'s. Everything it made is removed at the end.
# Usage: test_namespaces.sh SWARMFORM SOURCE_DIR WORK_DIR DOMAIN [DDS] [SCENARIO ROBOT_HOSTS]
#   LOSS=N (environment): every namespace drops N per mille of the UDP datagrams it sends
#   (nftables; this kernel has no netem). PARTITION=S: once the steps run, robot host 1 is cut
#   off (all its UDP dropped both ways) for S seconds, then healed; with LOST=1 the run must
#   then end with exit 1 naming a lost process, and nothing may be left running. SECURE=1:
#   DDS-Security with a key set made for the plan (`swarmform keys --plan`), and no scenario
#   text in a capture of the traffic between the hosts. WATCH=1: a watcher on host a
#   (`swarmform watch --plan PLAN --host a`) must see the run to its end, every process of
#   every host in its table.
#   TWINS=on|off: the plan's `twins` (default auto: on, as these hosts are not loopback).
#   DEAL=spatial|turns: how a scenario's groups go to its robot hosts (default spatial).
#   default: ZZU on 3 namespaces; with a scenario, its groups are dealt out to ROBOT_HOSTS
#   robot hosts, whole: in runs of groups that lie together (`swarmform plan --robot-hosts`),
#   or with DEAL=turns one group to each host in turn (robots of every host everywhere), and
#   each host runs one process per role: one group agent hosts every group, one robot agent per host
#   hosts its robots. It prints the run's and sim's steps/s (bench/bench_namespaces.sh).
set -euo pipefail
cli=$1 src=$2 work=$3 domain=$4 dds=${5:-mixed}
scenario=${6:-} robot_hosts=${7:-2}
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then echo "SKIP: needs root and iproute2"; exit 77; fi
tag=sf$$                       # unique names: parallel runs do not collide
net=10.213.$(( $$ % 200 + 20 ))  # a private /24 that only the namespaces know
ns=("${tag}a")
for ((h = 1; h <= robot_hosts; h++)); do ns+=("${tag}h$h"); done
cleanup() {
  for n in "${ns[@]}"; do ip netns pids "$n" 2>/dev/null | xargs -r kill -9 2>/dev/null || true; done
  for n in "${ns[@]}"; do ip netns del "$n" 2>/dev/null || true; done
}
trap cleanup EXIT
rm -rf "$work"; mkdir -p "$work"
if [ "${LOST:-0}" = 1 ] && [ -n "$scenario" ]; then
  # The run must outlast the partition and the silence that follows it, whatever the scenario's
  # own step limit (450 steps were over in about a second on a fast machine). Its files stay
  # where they are (absolute paths).
  sed -E -e "s|max_steps: [0-9]+|max_steps: 100000|" \
    -e "s|file: \.\./|file: $(cd "$(dirname "$scenario")" && pwd)/../|g" "$scenario" > "$work/scenario.yaml"
  scenario=$work/scenario.yaml
fi

for n in "${ns[@]}"; do ip netns add "$n"; ip -n "$n" link set lo up; done
# Namespace a holds the bridge; b and c hang off it by veth pairs. The bridge stands for a
# switch, which does not run the firewall on the frames it forwards: br_netfilter off. Once its
# module is loaded (Docker loads it) every new namespace starts with it on; the setting is per
# namespace since Linux 5.3 (on older kernels this fails quietly and the hooks stay on).
ip netns exec "${ns[0]}" sysctl -qw net.bridge.bridge-nf-call-iptables=0 \
  net.bridge.bridge-nf-call-ip6tables=0 net.bridge.bridge-nf-call-arptables=0 2>/dev/null || true
ip -n "${ns[0]}" link add br0 type bridge
ip -n "${ns[0]}" link set br0 up
ip -n "${ns[0]}" addr add "$net.1/24" dev br0
i=2
for n in "${ns[@]:1}"; do
  ip link add "${tag}p$i" type veth peer name "${tag}q$i"
  ip link set "${tag}p$i" netns "${ns[0]}"
  ip link set "${tag}q$i" netns "$n"
  ip -n "${ns[0]}" link set "${tag}p$i" master br0 up
  ip -n "$n" link set "${tag}q$i" name eth0
  ip -n "$n" addr add "$net.$i/24" dev eth0
  ip -n "$n" link set eth0 up
  i=$((i + 1))
done

zzu=0
if [ -z "$scenario" ]; then
  zzu=1
  scenario=$src/scenarios/zzu.yaml
  # Secured, every pair of participants handshakes: fewer, fuller processes (as `run --secure`).
  gpa=1 rpa_b=8 rpa_c=4
  [ "${SECURE:-0}" = 1 ] && gpa=3 rpa_b=16 rpa_c=16
  cat > "$work/plan.yaml" <<PLAN
# Written by deploy/test_namespaces.sh: three hosts, each a network namespace.
scenario: $scenario
dds: $dds
domain: $domain
hosts:
  - {name: a, address: $net.1, netns: ${ns[0]}, coordinator: true, groups: 0-2, groups_per_agent: $gpa}
  - {name: b, address: $net.2, netns: ${ns[1]}, robots: 0-15, robots_per_agent: $rpa_b}
  - {name: c, address: $net.3, netns: ${ns[2]}, robots: 16-31, robots_per_agent: $rpa_c}
PLAN
else
  deal=${DEAL:-spatial}
  case $deal in
    spatial) deal_option=(--robot-hosts "$robot_hosts") ;;
    turns) deal_option=() ;;
    *) echo "DEAL=$deal: spatial or turns"; exit 2 ;;
  esac
  "$cli" plan "$scenario" --out "$work/planned" "${deal_option[@]}" > /dev/null
  python3 - "$work/planned/plan.json" "$scenario" "$dds" "$domain" "$net" "${ns[*]}" "$deal" \
    > "$work/plan.yaml" <<'PY'
import json, sys
plan, scenario, dds, domain, net, names, deal = sys.argv[1:8]
ns = names.split()
planned = json.load(open(plan))
groups = planned["groups"]
hosts = planned.get("robot_hosts")
if deal == "turns":
    hosts = [[] for _ in ns[1:]]
    for i, g in enumerate(groups):
        hosts[i % len(hosts)] += g["robots"]
print(f"# Written by deploy/test_namespaces.sh: {len(ns)} hosts, each a network namespace.")
print(f"scenario: {scenario}\ndds: {dds}\ndomain: {domain}\nhosts:")
print(f"  - {{name: a, address: {net}.1, netns: {ns[0]}, coordinator: true, "
      f"groups: 0-{len(groups) - 1}, groups_per_agent: {len(groups)}}}")
for h, robots in enumerate(hosts):
    print(f"  - {{name: h{h + 1}, address: {net}.{h + 2}, netns: {ns[h + 1]}, "
          f"robots: {sorted(robots)}, robots_per_agent: {len(robots)}}}")
PY
fi
loss=${LOSS:-0} partition=${PARTITION:-} lost=${LOST:-0} secure=${SECURE:-0} twins=${TWINS:-auto}
[ "$twins" = auto ] || echo "twins: $twins" >> "$work/plan.yaml"
if [ "$secure" = 1 ]; then  # DDS-Security: a key set for the plan, and the wire watched
  "$cli" keys "$work/keys" --plan "$work/plan.yaml" > /dev/null
  echo "security: $work/keys" >> "$work/plan.yaml"
  command -v tcpdump >/dev/null || { echo "SKIP: needs tcpdump"; exit 77; }
  ip netns exec "${ns[0]}" tcpdump -i br0 -n -U -w "$work/br0.pcap" udp > "$work/tcpdump.log" 2>&1 &
  capture=$!
  sleep 1.5
fi
if [ "$loss" -gt 0 ] || [ -n "$partition" ]; then
  command -v nft >/dev/null || { echo "SKIP: needs nftables (nft)"; exit 77; }
fi
if [ "$loss" -gt 0 ]; then
  for n in "${ns[@]}"; do
    ip netns exec "$n" nft add table inet sfloss
    ip netns exec "$n" nft "add chain inet sfloss out { type filter hook output priority 0; }"
    ip netns exec "$n" nft add rule inet sfloss out meta l4proto udp numgen random mod 1000 "<" "$loss" drop
  done
fi
code=0
if [ -n "$partition" ]; then
  "$cli" launch "$work/plan.yaml" --out "$work/run" > "$work/launch.log" 2>&1 &
  launch=$!
  for _ in $(seq 600); do grep -q "robots at their goals" "$work/launch.log" 2>/dev/null && break; sleep 0.05; done
  cut=${ns[1]}
  ip netns exec "$cut" nft add table inet sfcut
  ip netns exec "$cut" nft "add chain inet sfcut in { type filter hook input priority 0; }"
  ip netns exec "$cut" nft "add chain inet sfcut out { type filter hook output priority 0; }"
  ip netns exec "$cut" nft add rule inet sfcut in iifname eth0 meta l4proto udp drop
  ip netns exec "$cut" nft add rule inet sfcut out oifname eth0 meta l4proto udp drop
  echo "cut robot host 1 off for $partition s"
  sleep "$partition"
  ip netns exec "$cut" nft delete table inet sfcut 2>/dev/null || true
  echo "healed"
  wait "$launch" || code=$?
  if [ "$lost" = 1 ]; then
    sleep 0.5
    left=0
    for n in "${ns[@]}"; do left=$((left + $(ip netns pids "$n" | wc -l))); done
    if [ "$code" -eq 1 ] && grep -q "lost: silent" "$work/launch.log" && [ "$left" -eq 0 ]; then
      echo "PASS: the partition was noticed ($(grep -o "[a-z]* agent [0-9]* lost" "$work/launch.log" | head -1)), exit 1, nothing left running"
      exit 0
    fi
    cat "$work/launch.log"; echo "FAIL: exit $code, $left processes left; expected exit 1 naming a lost process"; exit 1
  fi
else
  if [ "${WATCH:-0}" = 1 ]; then  # the live view's watcher on host a, from the plan
    ip netns exec "${ns[0]}" "$cli" watch --plan "$work/plan.yaml" --host a --port 8480 --wait 120 \
      --linger 0 --report "$work/watch.json" > "$work/watch.log" 2>&1 &
    watcher=$!
    sleep 1  # a user starts the live view first: it sees the run from its start
  fi
  "$cli" launch "$work/plan.yaml" --out "$work/run" > "$work/launch.log" 2>&1 || code=$?
  if [ "${WATCH:-0}" = 1 ]; then
    watched=0; wait "$watcher" || watched=$?
    [ "$watched" -eq 0 ] || { cat "$work/watch.log"; echo "FAIL: the watcher exited with $watched"; exit 1; }
    python3 - "$work/watch.json" "$work/run/report.json" "$work/launch.log" "$work/plan.yaml" <<'PY' || exit 1
import json, re, sys
watch, report = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
started = int(re.search(r"starting (\d+) processes", open(sys.argv[3]).read()).group(1))
hosts = set(re.findall(r"name: (\w+),", open(sys.argv[4]).read()))
s, seen_hosts = watch["status"], {p["host"] for p in watch["procs"]}
fail = [f for f, bad in [
    (f"the watcher's run ended at {s['end_step']}, the run at {report['steps']}", s["end_step"] != report["steps"]),
    (f"the watcher says {s['state']}", s["state"] != "ended"),
    (f"{s['processes']} processes in the watcher's table, {started} started", s["processes"] != started),
    (f"hosts {sorted(seen_hosts)} in the table, {sorted(hosts)} in the plan", seen_hosts != hosts)] if bad]
print("watch: " + ("; ".join(fail) if fail else f"the watcher on host a saw all {started} processes on {len(hosts)} hosts and the end at step {s['end_step']}"))
sys.exit(1 if fail else 0)
PY
  fi
fi
# A scenario cut short for a benchmark ends at its step limit: exit 1 with that reason.
if [ "$code" -ne 0 ] && ! { [ "$code" -eq 1 ] && grep -q "step limit" "$work/launch.log"; }; then
  cat "$work/launch.log"; echo "FAIL: the launch failed (exit $code)"; exit 1
fi
if [ "$secure" = 1 ]; then
  kill -INT "$capture"; wait "$capture" || true
  bytes=$(stat -c %s "$work/br0.pcap")
  plain=$( (grep -a -o -E "workspace|max_speed" "$work/br0.pcap" || true) | wc -l)
  echo "secure: $bytes bytes captured between the hosts, $plain plaintext matches of the scenario"
  [ "$bytes" -gt 100000 ] || { echo "FAIL: the capture saw nothing, so it proves nothing"; exit 1; }
  [ "$plain" -eq 0 ] || { echo "FAIL: scenario text on the wire of a secure run"; exit 1; }
fi
"$cli" sim "$scenario" --out "$work/sim" > /dev/null || true  # a step-limited run is exit 1
grep -h "steps/s\|wire:" "$work/launch.log" || true
python3 -c "import json; print(f'sim: {json.load(open(\"$work/sim/report.json\"))[\"steps_per_s\"]:.0f} steps/s')"
if cmp -s "$work/run/trajectory.csv" "$work/sim/trajectory.csv"; then
  echo "PASS: ${#ns[@]} namespaces, $(grep -c . "$work/run/trajectory.csv") trajectory lines identical to swarmform sim"
else
  echo "FAIL: the trajectory differs from swarmform sim's"; exit 1
fi
# Off loopback and unsecured, every ZZU step sample goes out twice: on its topic and, best
# effort, on its twin (docs/dds-notes.md 9c); secured or `twins: off`, once. Each robot's
# state reaches the coordinator once a copy (its group agent's copy: 40 bytes, the goal by its
# index) and every robot agent once a copy (the single-cell verdict: 52 bytes, the goal's
# point), so the bytes they read a step are about 1 or 2 times robots x 40 or 52 per process:
# the twins' readers are checked, not only their writers.
if [ "$zzu" = 1 ]; then
  python3 - "$work/run/report.json" "$secure" "$twins" <<'PY' || exit 1
import json, sys
report = json.load(open(sys.argv[1]))
roles, n = report["wire"]["roles"], len(report["robots"])
twins = sys.argv[2] != "1" and sys.argv[3] != "off"
w = roles["coordinator"]["samples_written_per_step"]
c = roles["coordinator"]["bytes_read_per_step"] / (40 * n)
r = roles["robot agent"]["bytes_read_per_step"] / (52 * n * roles["robot agent"]["processes"])
print(f"twins: the coordinator wrote {w:.2f} samples a step and read {c:.2f} x the robots' "
      f"states, each robot agent {r:.2f} x ({'with' if twins else 'without'} twins)")
ok = (w >= 1.8 and c >= 1.8 and r >= 1.8) if twins else (w < 1.5 and c < 1.5 and r < 1.5)
sys.exit(0 if ok else 1)
PY
fi
