#!/usr/bin/env bash
# Renders the README's preset pictures from ../shared/data into this directory (256x256 PNG).
# usage: docs/images/make_images.sh BUILD_DIR   (run from the checkout; needs python3)
# The ct-* presets are in Hounsfield units; cthead is raw scanner units (about HU + 1024), so
# those pictures use a NIfTI copy of cthead with scl_inter = -1024, made in a scratch
# directory (never in the repository), which hso reads as int16 "HU".
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
data=$(cd "$here/../../../shared/data" && pwd)
render="$build/tools/hso-render"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

python3 - "$data/cthead_256x256x113_uint16.raw.gz" "$scratch/cthead.nii.gz" <<'PY'
import gzip, struct, sys
voxels = gzip.open(sys.argv[1]).read()
h = bytearray(352)
struct.pack_into("<i", h, 0, 348)
struct.pack_into("<8h", h, 40, 3, 256, 256, 113, 1, 1, 1, 1)
struct.pack_into("<hh", h, 70, 512, 16)                  # uint16
struct.pack_into("<8f", h, 76, 1, 1, 1, 2, 1, 1, 1, 1)   # pixdim: 1 x 1 x 2
struct.pack_into("<fff", h, 108, 352, 1, -1024)          # vox_offset, scl_slope, scl_inter
h[344:348] = b"n+1\0"
with gzip.open(sys.argv[2], "wb", compresslevel=1) as f:
    f.write(bytes(h) + voxels)
PY

common=(--size 256x256 --quiet)
"$render" "$data/cthead_256x256x113_uint16.raw.gz" --tf cthead-skin --shade --azimuth 270 "${common[@]}" -o "$here/cthead-skin.png"
"$render" "$data/cthead_256x256x113_uint16.raw.gz" --tf cthead-bone --shade --azimuth 240 "${common[@]}" -o "$here/cthead-bone.png"
"$render" "$scratch/cthead.nii.gz" --tf ct-bone --shade --azimuth 200 "${common[@]}" -o "$here/ct-bone-hu.png"
"$render" "$scratch/cthead.nii.gz" --tf ct-vessels --azimuth 240 "${common[@]}" -o "$here/ct-vessels-hu.png"
for name in engine_256x256x128 bonsai_256x256x256 aneurism_256x256x256 boston_teapot_256x256x178 lobster_301x324x56 hydrogen_atom_128x128x128 tooth_103x94x161; do
  "$render" "$data/${name}_uint8.raw.gz" --tf ramp --azimuth 30 "${common[@]}" -o "$here/ramp-${name%%_[0-9]*}.png"
done

# Pre-integration against wood-grain rings (docs/BENCHMARKS.md, "Pre-integration"): a thin
# shell of the tooth at step 2, plain without and with jitter, pre-integrated, and a step-1/16
# plain reference.
shell=(--tf "$here/../../tools/hso_bench/transfer_functions/tooth-thin-shell.tf" --azimuth 30 "${common[@]}")
tooth="$data/tooth_103x94x161_uint8.raw.gz"
"$render" "$tooth" "${shell[@]}" --step 2 --no-jitter -o "$here/shell-step2-plain.png"
"$render" "$tooth" "${shell[@]}" --step 2 -o "$here/shell-step2-jitter.png"
"$render" "$tooth" "${shell[@]}" --step 2 --no-jitter --preintegrate -o "$here/shell-step2-preintegrated.png"
"$render" "$tooth" "${shell[@]}" --step 0.0625 --no-jitter -o "$here/shell-reference.png"
