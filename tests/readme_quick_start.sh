#!/usr/bin/env bash
# Compiles the README's C quick start exactly as written (the block between the c-quick-start
# markers) with the C compiler under -std=c99 -pedantic -Werror, links it with the line the
# README gives (libhso.a -lpthread -lm), runs it, and checks what it printed.
# usage: readme_quick_start.sh CC README.md INCLUDE_DIR LIBHSO.a SCRATCH_DIR
set -euo pipefail
cc=$1 readme=$2 include=$3 lib=$4 scratch=$5
mkdir -p "$scratch"
src="$scratch/quick_start.c"
sed -n '/<!-- c-quick-start -->/,/<!-- \/c-quick-start -->/p' "$readme" | sed -n '/^```c$/,/^```$/p' | sed '1d;$d' > "$src"
if [ ! -s "$src" ]; then echo "FAIL: no C quick start between the c-quick-start markers in $readme" >&2; exit 1; fi
"$cc" -std=c99 -pedantic -Wall -Wextra -Werror "$src" -I"$include" "$lib" -lpthread -lm -o "$scratch/quick_start"
out=$("$scratch/quick_start")
echo "$out"
# A 256x256 image of a ball: samples were taken and the centre pixel is not transparent.
if ! echo "$out" | grep -Eq '^rendered 256x256: [1-9][0-9]* samples, centre alpha [1-9][0-9]*$'; then
    echo "FAIL: unexpected output from the quick start" >&2
    exit 1
fi
