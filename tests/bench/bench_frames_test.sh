#!/usr/bin/env bash
# hso-bench's report opens with the user's table (issue 28): one quick run of the frames section
# on the smallest dataset; the markdown must start with "Frame times", one row per transfer
# function with hso's ms per 512x512 frame (and VTK's with the ratio when VTK is installed, else a
# note saying why not), then the targets. Structure only: the figures are not judged (tests do not
# time things). Exits 77 (skipped) without the dataset.
# usage: bench_frames_test.sh HSO_BENCH DATA_DIR
set -uo pipefail
bench=$1 data=$2
[ -f "$data/hydrogen_atom_128x128x128_uint8.raw.gz" ] || { echo "no hydrogen_atom in $data: skipped"; exit 77; }
out=$("$bench" --data "$data" --sections frames --datasets hydrogen --frames 1 --warmup 0 2>/dev/null) ||
  { echo "FAIL: hso-bench exited $?"; exit 1; }
fail() { echo "FAIL: $*"; echo "$out"; exit 1; }
# (Here-strings, not pipes: grep -q stops reading at its match, and with pipefail the echo
# feeding it would fail on the broken pipe.)
first=$(grep -m1 '^### ' <<<"$out")
[ "$first" = "### Frame times" ] || fail "the first section is '$first', not '### Frame times'"
second=$(grep '^### ' <<<"$out" | sed -n 2p)
[ "$second" = "### Targets" ] || fail "the second section is '$second', not '### Targets'"
grep -q '^| dataset | tf | hso ms | VTK fixed-point ms | VTK / hso |$' <<<"$out" || fail "no frames table header"
for tf in translucent opaque; do
  grep -Eq "^\| hydrogen \| $tf \| [0-9]+\.[0-9] \| " <<<"$out" || fail "no hso time for hydrogen $tf"
done
if /usr/bin/python3 -c 'import vtk' 2>/dev/null && command -v xvfb-run >/dev/null; then
  grep -Eq '^\| hydrogen \| translucent \| [0-9.]+ \| [0-9.]+ \| [0-9.]+x \|$' <<<"$out" || fail "no VTK time and ratio"
else
  grep -q '^VTK: not run (' <<<"$out" || fail "no note saying why VTK did not run"
fi
echo "bench_frames: passed"
