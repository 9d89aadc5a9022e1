#!/usr/bin/env bash
# Why `--dds mixed` is refused under DDS-Security: Fast DDS 2.9 and Cyclone DDS 0.10 secured
# together. Runs `swarmform run --secure` of ZZU RUNS times per layout with the processes'
# vendors alternating (SWARMFORM_TRY_SECURE_MIXED=1 lifts the refusal), and prints how many
# formed; the same for each vendor alone as the control.
# Usage: bench/probe_secure_mixed.sh [RUNS]   (default 4)
set -uo pipefail
cd "$(dirname "$0")/.."
runs=${1:-4}
work=$(mktemp -d /tmp/swarmform_probe_mixed.XXXXXX)
trap 'rm -rf "$work"' EXIT
layouts=(16 8 4)  # robots per agent: 4, 6 and 11 processes (a group agent, the coordinator)
printf '%-13s' "robots/agent"
for rpa in "${layouts[@]}"; do printf '%8s' "$rpa"; done; echo
for mode in mixed cyclonedds fastdds; do
  printf '%-13s' "$mode"
  for rpa in "${layouts[@]}"; do
    ok=0
    for ((r = 0; r < runs; r++)); do
      SWARMFORM_TRY_SECURE_MIXED=1 build/bin/swarmform run scenarios/zzu.yaml --secure --dds "$mode" \
        --robots-per-agent "$rpa" --domain 204 --out "$work/run" > "$work/run.log" 2>&1 && ok=$((ok + 1))
    done
    printf '%8s' "$ok/$runs"
  done
  echo
done
