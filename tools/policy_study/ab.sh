#!/usr/bin/env bash
# ab.sh ROUNDS "VOLUME ARGS" BIN1 BIN2 ...: several hso-render builds on one scene, side by side.
# Each round runs every BIN once in turn under SCHED_FIFO (chrt -f 50: other work on the machine
# waits while a render runs; needs root) with ARGS plus --azimuth 30 --no-jitter --frames 7, and
# reads its render_median (ms, the median of the 7 frames' hso_render calls). Prints each BIN's
# median over the rounds, then the rounds' figures. docs/DESIGN.md quotes it as `ab.sh N`.
set -euo pipefail
rounds=$1; args=$2; shift 2
declare -A res
for ((r = 0; r < rounds; ++r)); do
  for b in "$@"; do
    v=$(chrt -f 50 $b $args --azimuth 30 --no-jitter --frames 7 --json --quiet 2>/dev/null |
      /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["timings_ms"]["render_median"])')
    res[$b]="${res[$b]:-} $v"
  done
done
for b in "$@"; do
  echo "$b: $(echo ${res[$b]} | tr ' ' '\n' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')  [${res[$b]} ]"
done
