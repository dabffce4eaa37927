#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build (HSO_FUZZ=ON) for a bounded time, starting from
# the seed corpus in tests/fuzz/corpus/<target>/ (never written: new inputs go to a temporary
# corpus). Fails on any finding (crash, sanitizer report, leak, timeout, out-of-memory) and
# prints the input that caused it.
# usage: run_fuzzers.sh BUILD_DIR [SECONDS_PER_TARGET=60] [TARGET...]  (the targets run side by side)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1
seconds=${2:-60}
shift $(( $# >= 2 ? 2 : $# ))
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(volume_file transfer_function render)
work=$(mktemp -d "${TMPDIR:-/tmp}/hso-fuzz-run-XXXXXX")
trap 'rm -rf "$work"' EXIT
# One target for its time; its log, exit status and findings stay in $work.
run_target() {
    local t=$1 exe="$build/tests/fuzz/fuzz_$1" dict=()
    [ -f "$here/$t.dict" ] && dict=(-dict="$here/$t.dict")
    # -timeout: one input taking 20 s is a hang; -rss_limit_mb / malloc limit: a 2 GiB
    # allocation is a finding (headers that lie about sizes).
    "$exe" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$work/artifacts-$t/" "${dict[@]}" "$work/corpus-$t" "$here/corpus/$t" \
        < /dev/null > "$work/$t.log" 2>&1
    echo $? > "$work/$t.rc"
}
for t in "${targets[@]}"; do
    exe="$build/tests/fuzz/fuzz_$t"
    if [ ! -x "$exe" ]; then echo "fuzz: $exe is missing (build the hso_fuzz target)" >&2; exit 1; fi
    mkdir -p "$work/corpus-$t" "$work/artifacts-$t"
done
# Side by side (HSO_FUZZ_SERIAL=1: one after another).
for t in "${targets[@]}"; do
    if [ "${HSO_FUZZ_SERIAL:-0}" = 1 ]; then run_target "$t"; else run_target "$t" & fi
done
wait
status=0
for t in "${targets[@]}"; do
    rc=$(cat "$work/$t.rc")
    runs=$(grep -E '^stat::number_of_executed_units' "$work/$t.log" | awk '{print $2}')
    final=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$work/$t.log" | tail -1)
    artifacts=$(ls "$work/artifacts-$t" 2>/dev/null | wc -l)
    echo "fuzz: $t: exit $rc, ${runs:-?} executions in ${seconds} s, findings $artifacts; $final"
    if [ $rc -ne 0 ] || [ "$artifacts" -ne 0 ]; then
        status=1
        echo "fuzz: $t FAILED; the end of its log:" >&2
        tail -60 "$work/$t.log" >&2
        for a in "$work/artifacts-$t"/*; do
            [ -f "$a" ] || continue
            echo "fuzz: input $(basename "$a") ($(stat -c %s "$a") bytes), base64:" >&2
            base64 "$a" | head -40 >&2
        done
    fi
done
exit $status
