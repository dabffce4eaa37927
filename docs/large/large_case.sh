#!/usr/bin/env bash
# docs/LARGE.md's large case on this machine: a 1024^3 uint8 phantom (1 GiB, generated into
# WORK_DIR, never committed) rendered whole, with --max-memory 256MiB (cut by voxels and by
# work), with 2 and 4 MPI ranks, and from its gzip file (--max-memory, and 4 ranks), each under
# /usr/bin/time -v; prints wall time and peak resident size, and keeps every --json report.
# usage: docs/large/large_case.sh BUILD_TOOLS_DIR WORK_DIR [SIZE (512x512)]
set -euo pipefail
tools=$(cd "$1" && pwd) work=$2 size=${3:-512x512}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
vol=$work/phantom_1024x1024x1024_uint8.raw
[ -f "$vol" ] || /usr/bin/python3 "$here/make_phantom.py" 1024 "$vol"
[ -f "$vol.gz" ] || gzip -k -1 "$vol"
scene=(--tf "$here/phantom.tf" --size "$size")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 TMPDIR=$work
run() {  # run NAME command...: wall time, peak resident (the largest process), the report kept
    local name=$1; shift
    /usr/bin/time -v "$@" > "$work/$name.json" 2> "$work/$name.time"
    echo "$name: $(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/$name.time") wall," \
         "$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$work/$name.time") kB peak; load $(cut -d' ' -f1-3 /proc/loadavg)"
}
run whole "$tools/hso-render" "$vol" "${scene[@]}" --termination 1 --json -o "$work/whole.exr"
run bricks-voxels "$tools/hso-render" "$vol" "${scene[@]}" --max-memory 256MiB --json -o "$work/bricks-voxels.exr"
run bricks-work "$tools/hso-render" "$vol" "${scene[@]}" --max-memory 256MiB --cut work --json -o "$work/bricks-work.exr"
run mpi-2 mpirun -np 2 --oversubscribe "$tools/hso-render-mpi" "$vol" "${scene[@]}" --json -o "$work/mpi-2.exr"
run mpi-4 mpirun -np 4 --oversubscribe "$tools/hso-render-mpi" "$vol" "${scene[@]}" --json -o "$work/mpi-4.exr"
run mpi-4-voxels mpirun -np 4 --oversubscribe "$tools/hso-render-mpi" "$vol" "${scene[@]}" --cut voxels --json -o "$work/mpi-4-voxels.exr"
run gzip-bricks "$tools/hso-render" "$vol.gz" "${scene[@]}" --max-memory 256MiB --json -o "$work/gzip-bricks.exr"
run gzip-mpi-4 mpirun -np 4 --oversubscribe "$tools/hso-render-mpi" "$vol.gz" "${scene[@]}" --json -o "$work/gzip-mpi-4.exr"
/usr/bin/time -v gzip -dc "$vol.gz" 2> "$work/gunzip.time" > /dev/null
echo "gunzip: $(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/gunzip.time") wall"
for name in bricks-voxels bricks-work mpi-2 mpi-4 mpi-4-voxels gzip-bricks gzip-mpi-4; do
  echo "$name against the whole render: $("$tools/hso-diff" "$work/whole.exr" "$work/$name.exr" | head -1)"
done
