#!/usr/bin/env bash
# Runs hso-policy-study under callgrind for each volume given and prints, per configuration,
# the geometric mean over scenes of (instructions / instructions without acceleration).
# usage: tools/policy_study/run.sh BUILD_DIR VOLUME... [--size N] [--levels L] [--only CONFIG]
#        [--simd scalar|avx2]   (valgrind cannot run AVX-512)
set -euo pipefail
build=$1; shift
size=128
levels=0
only=""
simd=scalar
volumes=()
while [ $# -gt 0 ]; do
  case $1 in
    --size) size=$2; shift 2 ;;
    --levels) levels=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --simd) simd=$2; shift 2 ;;
    *) volumes+=("$1"); shift ;;
  esac
done
out=$(mktemp -d)
for v in "${volumes[@]}"; do
  dir=$(mktemp -d)
  valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$dir/cg.out" \
    "$build/tools/hso-policy-study" "$v" "$size" "$levels" "$only" "$simd" >/dev/null 2>"$dir/log" || { cat "$dir/log" >&2; exit 1; }
  for f in "$dir"/cg.out.*; do
    label=$(grep -m1 '^desc: Trigger: Client Request: ' "$f" | sed 's/^desc: Trigger: Client Request: //')
    ir=$(grep -m1 '^totals:' "$f" | awk '{print $2}')
    [ -n "$label" ] && echo "$ir $label"
  done >> "$out/all.txt"
  rm -rf "$dir"
done
python3 "$(dirname "$0")/summarize.py" "$out/all.txt"
rm -rf "$out"
