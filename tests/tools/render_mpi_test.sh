#!/usr/bin/env bash
# hso-render-mpi under mpirun against hso-render on the whole volume (issue 15): the composited
# bricks equal the single render within the bound of docs/DESIGN.md "Bricks", the bricks' lattice
# points add up to the whole volume's, and bad input stops every rank with a message and no
# image (no rank left waiting).
# usage: render_mpi_test.sh TOOLS_DIR DATA_DIR MPIEXEC
set -uo pipefail
tools=$(cd "$1" && pwd)
data=$2
mpiexec=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/hso-mpi-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
# A compressed volume is decoded once into a temporary file: here, so the test sees it go.
mkdir -p "$work/tmp"
export TMPDIR="$work/tmp"
# Open MPI refuses root unless told (CI runs as root), and more ranks than cores unless told.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi() { local n=$1; shift; timeout 300 "$mpiexec" -np "$n" --oversubscribe "$tools/hso-render-mpi" "$@"; }
# The largest difference allowed between the composited bricks and the whole render, on RGBA32F
# (docs/DESIGN.md "Bricks": the reassociated compositing sums, and the sample positions each
# brick computes from its own first lattice point): twice the largest measured on the eight
# shared datasets at 256x256 with 2, 4 and 8 bricks, shaded and not (2.38121e-04, boston_teapot
# shaded, 4 bricks; 2.5928e-05 without shading).
bound=5e-4
failures=0
passes=0
check() {  # check "what" command...
    local what=$1; shift
    if "$@"; then passes=$((passes + 1)); else echo "FAIL: $what" >&2; failures=$((failures + 1)); fi
}
json_field() { python3 -c "import json, sys; d = json.load(open(sys.argv[1])); print(eval('d' + sys.argv[2]))" "$@"; }

volume="$data/tooth_103x94x161_uint8.raw.gz"
if [ ! -f "$volume" ]; then echo "render_mpi: $volume is missing; skipped"; exit 77; fi

# Scene: tooth, whole vs 4 bricks; then shaded and orthographic over 3 bricks (an odd split),
# and an anatomical view of a flipped, uncompressed NRRD copy over 4.
mpi_only=()  # options for hso-render-mpi alone
compare() {  # compare NAME RANKS VOLUME OPTIONS... (and "${mpi_only[@]}" for hso-render-mpi)
    local name=$1 ranks=$2 vol=$3; shift 3
    "$tools/hso-render" "$vol" --size 160x160 --termination 1 --threads 1 "$@" -o "$name-whole.exr" --json > "$name-whole.json" ||
        { echo "FAIL: hso-render $name" >&2; failures=$((failures + 1)); return; }
    mpi "$ranks" "$vol" --size 160x160 "$@" "${mpi_only[@]}" -o "$name-mpi.exr" --json > "$name-mpi.json" ||
        { echo "FAIL: hso-render-mpi $name" >&2; failures=$((failures + 1)); return; }
    check "$name: within $bound of the whole render" "$tools/hso-diff" "$name-whole.exr" "$name-mpi.exr" --max-error "$bound" >/dev/null
    "$tools/hso-diff" "$name-whole.exr" "$name-mpi.exr" | sed "s/^/render_mpi: $name, $ranks bricks: /"
    check "$name: $ranks bricks" test "$(json_field "$name-mpi.json" "['ranks']")" -eq "$ranks"
    # With no ray terminated in the whole render, the bricks' lattice points are its lattice
    # points, shared out: the sums are equal (a terminated ray stops counting in one render only).
    # Samples add up only without an accelerator: each brick's octree skips its own way.
    if [ "$(json_field "$name-whole.json" "['stats']['terminated']")" -eq 0 ]; then
        check "$name: lattice points add up" test "$(json_field "$name-whole.json" "['stats']['lattice_points']")" -eq \
            "$(json_field "$name-mpi.json" "['stats']['lattice_points']")"
        if [[ " $* " == *" --accel none "* ]]; then
            check "$name: samples add up" test "$(json_field "$name-whole.json" "['stats']['samples']")" -eq \
                "$(json_field "$name-mpi.json" "['stats']['samples']")"
        fi
    fi
}
compare plain 4 "$volume"
# The default cut is by work: every brick's samples reported, their sum the total, the balance
# their smallest over their largest, and better than the voxel cut's.
mpi_only=(--cut voxels)
compare plain-voxels 4 "$volume"
mpi_only=()
check "work cut: the bricks' samples and the balance" python3 -c "
import json, sys
w, v = json.load(open('plain-mpi.json')), json.load(open('plain-voxels-mpi.json'))
s = [b['samples'] for b in w['bricks']]
ok = sum(s) == w['stats']['samples'] and abs(w['work_balance'] - min(s) / max(s)) < 1e-6
ok = ok and w['settings']['cut'] == 'work' and v['settings']['cut'] == 'voxels'
print('render_mpi: 4 bricks, work balance by voxels %.3f, by work %.3f' % (v['work_balance'], w['work_balance']))
sys.exit(not (ok and w['work_balance'] > v['work_balance']))"
check "gzip: decoded once, the copy gone" python3 -c "
import json, os, sys
d = json.load(open('plain-mpi.json'))
sys.exit(not (d['compressed_input']['decoded_copy'] and d['compressed_input']['copy_bytes'] == 103 * 94 * 161
              and not os.listdir('$work/tmp')))"
compare shaded-ortho 3 "$volume" --shade --ortho --azimuth 70 --elevation -30
compare no-accel 8 "$volume" --accel none --no-jitter --azimuth 90 --elevation 0
mpi_only=(--composite bswap)
compare binary-swap 4 "$volume" --azimuth 200
mpi_only=()
gzip -dc "$volume" > tooth.raw
{ printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 103 94 161\nspace: left-posterior-superior\n'
  printf 'space directions: (-1,0,0) (0,1,0) (0,0,1)\nspace origin: (102,0,0)\nencoding: raw\n\n'
  cat tooth.raw; } > tooth.nrrd
compare nrrd-view 4 tooth.nrrd --view left
# Each rank read its brick and ghosts only: from the stored NRRD exactly the bytes it holds, and
# together less than twice the file's voxels (the ghost layers overlap).
check "nrrd: each rank read exactly its brick" python3 -c "
import json, sys
d = json.load(open('nrrd-view-mpi.json'))
sys.exit(not all(b['file_bytes_read'] == b['voxel_bytes'] and b['voxel_bytes'] < 103 * 94 * 161 for b in d['bricks']))"

# One brick is the whole volume: the same picture bit for bit.
"$tools/hso-render" "$volume" --size 96x96 --termination 1 -o one-whole.exr --quiet
mpi 1 "$volume" --size 96x96 -o one-mpi.exr --quiet
check "one brick: bit for bit" "$tools/hso-diff" one-whole.exr one-mpi.exr --max-error 0 >/dev/null

# Bad input: every rank stops, the usage message is printed once, no image is written.
mpi 4 "$volume" --mode mip -o never.png >out.txt 2>err.txt
rc=$?
check "--mode mip: exit 2" test "$rc" -eq 2
check "--mode mip: said once" test "$(grep -c 'not available' err.txt)" -eq 1
mpi 4 missing_16x16x16_uint8.raw.gz -o never.png >out.txt 2>err.txt
rc=$?
check "missing file: exit 1" test "$rc" -eq 1
check "missing file: each rank says why" test "$(grep -c 'rank [0-3]: .*missing_16x16x16_uint8.raw.gz' err.txt)" -eq 4
mpi 2 "$volume" -o missing-dir/never.png >out.txt 2>err.txt
rc=$?
check "output in a missing directory: exit 1" test "$rc" -eq 1
check "output in a missing directory: said" grep -q "cannot" err.txt
mpi 2 "$volume" --composite nonsense >out.txt 2>err.txt
rc=$?
check "unknown --composite: exit 2" test "$rc" -eq 2
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 1 1\nencoding: raw\n\n\1\2\3' > thin.nrrd
mpi 4 thin.nrrd -o never.png >out.txt 2>err.txt
rc=$?
check "too many ranks: exit 1" test "$rc" -eq 1
check "too many ranks: said" grep -q "too many processes" err.txt
check "no image from a failed run" test ! -e never.png

# Ranks that disagree stop (issue 27), before any collective that would wait for them: each
# launched with its own command line (MPMD), or reading a different file under the same name.
mpmd() { timeout 120 "$mpiexec" --oversubscribe "$@"; }
mpmd -np 1 "$tools/hso-render-mpi" "$volume" --size 32x32 --frames 2 -o never.png : \
     -np 1 "$tools/hso-render-mpi" "$volume" --size 32x32 --frames 3 -o never.png >out.txt 2>err.txt
rc=$?
check "ranks given different --frames: exit 1, no hang" test "$rc" -eq 1
check "ranks given different --frames: the option is named" \
    grep -q "rank 1: the command line differs from rank 0's at --frames: '3' here, '2' on rank 0" err.txt
mkdir -p here there
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: raw\n\n' > here/v.nrrd
head -c 512 /dev/zero >> here/v.nrrd
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 4\nencoding: raw\n\n' > there/v.nrrd
head -c 256 /dev/zero >> there/v.nrrd
mpmd -np 1 -wdir "$work/here" "$tools/hso-render-mpi" v.nrrd --size 32x32 -o "$work/never.png" : \
     -np 1 -wdir "$work/there" "$tools/hso-render-mpi" v.nrrd --size 32x32 -o "$work/never.png" >out.txt 2>err.txt
rc=$?
check "ranks reading different files: exit 1" test "$rc" -eq 1
check "ranks reading different files: the file and field are named" \
    grep -q "rank 1: v.nrrd: not the volume rank 0 reads: dims 8x8x4 here, 8x8x8 on rank 0" err.txt
head -c 512 /dev/urandom > there/v_8x8x8_uint8.raw
head -c 512 /dev/zero > here/v_8x8x8_uint8.raw
mpmd -np 1 -wdir "$work/here" "$tools/hso-render-mpi" v_8x8x8_uint8.raw --size 32x32 -o "$work/never.png" : \
     -np 1 -wdir "$work/there" "$tools/hso-render-mpi" v_8x8x8_uint8.raw --size 32x32 -o "$work/never.png" >out.txt 2>err.txt
rc=$?
check "ranks reading different raw files of one size: exit 1" test "$rc" -eq 1
check "ranks reading different raw files of one size: told by the hash" grep -q "hash of the first 64 KiB" err.txt
check "no image from a disagreeing run" test ! -e never.png

echo "render_mpi: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
