#!/bin/bash
# Several hso-render builds (or wrappers) on one scene, side by side: ROUNDS rounds, each running
# every BIN once in turn with ARGS --json, under SCHED_FIFO (chrt -f 50: other work on the
# machine waits while a render runs; needs root). Prints, per BIN, the median over the rounds of
# its timings_ms.render_median (the hso_render calls alone).
#
# usage: ab_interleaved.sh ROUNDS "VOLUME ARGS..." BIN [BIN...]
R=$1; ARGS=$2; shift 2
declare -A res
for ((i=0;i<R;i++)); do for b in "$@"; do
  t=$(chrt -f 50 $b $ARGS --json -o /tmp/ab_$$.exr 2>/dev/null | grep -o '"render_median": [0-9.]*' | awk '{print $2}'); res[$b]="${res[$b]} $t"; done; done
for b in "$@"; do echo "$(echo ${res[$b]} | tr ' ' '\n' | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')  $b"; done
