#!/usr/bin/env bash
# Captures what is sent on every interface except lo while a mixed-vendor formation runs, and expects no
# DDS packet (RTPS, multicast, UDP 7400+) on any of them, but plenty on lo: the loopback-only
# configuration holds and the capture itself works.
# Usage: no_leak_test.sh SWARMFORM SOURCE_DIR WORK_DIR DOMAIN
set -euo pipefail
cli=$1 src=$2 work=$3 domain=$4
if [ "$(id -u)" -ne 0 ] || ! command -v tcpdump >/dev/null; then
  echo "SKIP: needs root and tcpdump"; exit 77
fi
rm -rf "$work"; mkdir -p "$work"
pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
ifaces=()
for i in $(ls /sys/class/net); do
  [ "$i" = lo ] && continue
  [ "$(cat /sys/class/net/$i/operstate)" = down ] && { echo "$i is down: it cannot send"; continue; }
  ifaces+=("$i")
done
for i in "${ifaces[@]}"; do   # what this host sends out
  tcpdump -i "$i" -Q out -n -U -w "$work/$i.pcap" >"$work/$i.tcpdump.log" 2>&1 & pids+=($!)
done
tcpdump -i lo -n -U -w "$work/lo.pcap" >"$work/lo.tcpdump.log" 2>&1 & pids+=($!)
sleep 1.5   # tcpdump is listening
"$cli" run "$src/scenarios/zzu.yaml" --dds mixed --robots-per-agent 4 --domain "$domain" --out "$work/run" >"$work/run.log" 2>&1 \
  || { cat "$work/run.log"; echo "FAIL: the run failed"; exit 1; }
sleep 2.5   # lingering announcements of processes that just ended would show up here
cleanup; pids=()
fail=0
# DDS traffic: the RTPS magic, DDS's default multicast group, or UDP to the DDS port range.
# Not "any multicast" nor DNS: the host itself sends IPv6 neighbour discovery and lookups.
dds='(udp and udp[8:4] = 0x52545053) or (udp and dst net 239.255.0.0/16) or (udp and dst portrange 7400-65535 and not port 53 and not port 5353)'
for i in "${ifaces[@]}"; do
  n=$(tcpdump -r "$work/$i.pcap" -n "$dds" 2>/dev/null | wc -l)
  echo "$i: $n DDS packets"
  if [ "$n" -ne 0 ]; then tcpdump -r "$work/$i.pcap" -n "$dds" 2>/dev/null | head -5; fail=1; fi
done
lo=$(tcpdump -r "$work/lo.pcap" -n 'udp and udp[8:4] = 0x52545053' 2>/dev/null | wc -l)
echo "lo: $lo RTPS packets (the capture works)"
[ "$lo" -gt 100 ] || { echo "FAIL: no RTPS seen on lo, so the capture proves nothing"; fail=1; }
[ $fail -eq 0 ] && echo "PASS: nothing left loopback"
exit $fail
