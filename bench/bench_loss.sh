#!/usr/bin/env bash
# The lock step on lossy links: ZZU on three network namespaces (deploy/test_namespaces.sh)
# with 0 %, 5 % and 20 % of every namespace's outgoing UDP dropped (nftables), for each vendor
# setting; runs alternate, and each cell is the median of RUNS runs (steps/s) with its ratio
# to the no-loss median and the exit codes. Needs root, iproute2 and nftables.
# Usage: bench/bench_loss.sh [RUNS]   (default 3)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
work=$(mktemp -d /tmp/swarmform_bench_loss.XXXXXX)
trap 'rm -rf "$work"' EXIT
declare -A rates codes startups
for ((r = 0; r < runs; r++)); do
  for dds in cyclonedds fastdds mixed; do
    for loss in 0 50 200; do
      out=$(LOSS=$loss deploy/test_namespaces.sh build/bin/swarmform "$PWD" "$work/ns" 202 "$dds" 2>&1) \
        && code=0 || code=$?
      rate=$(echo "$out" | grep -oE 'startup [0-9.]+ s, [0-9]+ steps/s' | grep -oE '[0-9]+ steps/s' | grep -oE '[0-9]+' || echo 0)
      rates[$dds,$loss]+="$rate "
      startups[$dds,$loss]+="$(echo "$out" | grep -oE 'startup [0-9.]+ s' | grep -oE '[0-9.]+' || echo 0) "
      codes[$dds,$loss]+="$code "
    done
  done
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END {print (NR ? a[int((NR + 1) / 2)] : 0)}'; }
printf '%-11s %16s %24s %24s\n' vendor "no loss" "5 % loss" "20 % loss"
for dds in cyclonedds fastdds mixed; do
  base=$(echo "${rates[$dds,0]}" | median)
  line=$(printf '%-11s %10s steps/s' "$dds" "$base")
  for loss in 50 200; do
    m=$(echo "${rates[$dds,$loss]}" | median)
    ratio=$(python3 -c "print(f'{$m / $base:.2f}' if $base else '-')")
    line+=$(printf ' %8s (%s x, exit %s)' "$m" "$ratio" "$(echo "${codes[$dds,$loss]}" | xargs | tr ' ' ',')")
  done
  echo "$line"
done
# The lock step connects before its steps (docs/distributed.md), so discovery under loss is in
# the startup, not in the rate: the startups, median per cell, in seconds.
printf '%-11s %16s %24s %24s\n' startup "no loss" "5 % loss" "20 % loss"
for dds in cyclonedds fastdds mixed; do
  printf '%-11s %14s s %22s s %22s s\n' "$dds" "$(echo "${startups[$dds,0]}" | median)" \
    "$(echo "${startups[$dds,50]}" | median)" "$(echo "${startups[$dds,200]}" | median)"
done
