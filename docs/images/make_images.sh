#!/usr/bin/env bash
# Renders the README's pictures from ../shared/data into this directory (256x256 PNG).
# usage: docs/images/make_images.sh BUILD_DIR   (run from the checkout; needs Debian's
# /usr/bin/python3 with python3-numpy and python3-pydicom, and hso-render built with GDCM)
# The ct-* presets are in Hounsfield units; cthead is raw scanner units (about HU + 1024), so
# those pictures use a NIfTI copy of cthead with scl_inter = -1024, made in a scratch directory
# (never in the repository), which hso reads as int16 "HU". The clipping and view pictures read
# cthead as a DICOM CT series written the same way (RescaleIntercept -1024). Both copies say
# where cthead's axes point in the patient (x towards the left, y to the back, z from the top of
# the head down): the NIfTI by its sform, the DICOM by ImageOrientationPatient and positions.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
data=$(cd "$here/../../../shared/data" && pwd)
render="$build/tools/hso-render"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

/usr/bin/python3 - "$data/cthead_256x256x113_uint16.raw.gz" "$scratch/cthead.nii.gz" <<'PY'
import gzip, struct, sys
voxels = gzip.open(sys.argv[1]).read()
h = bytearray(352)
struct.pack_into("<i", h, 0, 348)
struct.pack_into("<8h", h, 40, 3, 256, 256, 113, 1, 1, 1, 1)
struct.pack_into("<hh", h, 70, 512, 16)                  # uint16
struct.pack_into("<8f", h, 76, 1, 1, 1, 2, 1, 1, 1, 1)   # pixdim: 1 x 1 x 2
struct.pack_into("<fff", h, 108, 352, 1, -1024)          # vox_offset, scl_slope, scl_inter
struct.pack_into("<hh", h, 252, 0, 1)                    # qform_code 0, sform_code 1
struct.pack_into("<12f", h, 280, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -2, 0)  # RAS: x left, y back, z down
h[344:348] = b"n+1\0"
with gzip.open(sys.argv[2], "wb", compresslevel=1) as f:
    f.write(bytes(h) + voxels)
PY

common=(--size 256x256 --quiet)
datasets="engine_256x256x128_uint8 bonsai_256x256x256_uint8 aneurism_256x256x256_uint8 boston_teapot_256x256x178_uint8
  cthead_256x256x113_uint16 lobster_301x324x56_uint8 tooth_103x94x161_uint8 hydrogen_atom_128x128x128_uint8"
# hso-render's defaults: nothing but the file (each dataset's own preset and upright orbit).
for name in $datasets; do
  "$render" "$data/$name.raw.gz" "${common[@]}" -o "$here/default-${name%%_[0-9]*}.png"
done
"$render" "$data/cthead_256x256x113_uint16.raw.gz" --tf cthead-skin --shade --azimuth 30 "${common[@]}" -o "$here/cthead-skin.png"
"$render" "$data/cthead_256x256x113_uint16.raw.gz" --tf cthead-bone --shade --azimuth -30 "${common[@]}" -o "$here/cthead-bone.png"
"$render" "$scratch/cthead.nii.gz" --tf ct-bone --shade --view anterior --azimuth 30 "${common[@]}" -o "$here/ct-bone-hu.png"
"$render" "$scratch/cthead.nii.gz" --tf ct-vessels --view anterior --azimuth -30 "${common[@]}" -o "$here/ct-vessels-hu.png"
for name in $datasets; do
  [ "${name##*_}" = uint8 ] || continue
  "$render" "$data/$name.raw.gz" --tf ramp --azimuth 30 "${common[@]}" -o "$here/ramp-${name%%_[0-9]*}.png"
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

# cthead as a DICOM CT series, as a scanner writes an axial head scan: rows along the patient's
# left (+x), columns to the back (+y), the slices stepping 2 mm from the top of the head down
# (ImagePositionPatient z = -2 * slice), so the standard --view names show it upright.
mkdir "$scratch/dicom"
/usr/bin/python3 - "$data/cthead_256x256x113_uint16.raw.gz" "$scratch/dicom" <<'PY'
import gzip, sys
import numpy as np
import pydicom
from pydicom.dataset import Dataset, FileMetaDataset
from pydicom.uid import ExplicitVRLittleEndian, generate_uid
v = np.frombuffer(gzip.open(sys.argv[1]).read(), dtype="<u2").reshape(113, 256, 256)
series, study = generate_uid(), generate_uid()
for z in range(v.shape[0]):
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = "1.2.840.10008.5.1.4.1.1.2"  # CT Image Storage
    meta.MediaStorageSOPInstanceUID = generate_uid()
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    d = Dataset()
    d.file_meta = meta
    d.SOPClassUID, d.SOPInstanceUID = meta.MediaStorageSOPClassUID, meta.MediaStorageSOPInstanceUID
    d.Modality, d.StudyInstanceUID, d.SeriesInstanceUID = "CT", study, series
    d.InstanceNumber = z + 1
    d.ImagePositionPatient = [0.0, 0.0, -2.0 * z]
    d.ImageOrientationPatient = [1, 0, 0, 0, 1, 0]
    d.PixelSpacing = [1.0, 1.0]
    d.SliceThickness = 2.0
    d.Rows, d.Columns = 256, 256
    d.SamplesPerPixel, d.PhotometricInterpretation = 1, "MONOCHROME2"
    d.BitsAllocated, d.BitsStored, d.HighBit, d.PixelRepresentation = 16, 16, 15, 0
    d.RescaleIntercept, d.RescaleSlope = -1024, 1
    d.PixelData = v[z].tobytes()
    d.is_little_endian, d.is_implicit_VR = True, False
    d.save_as(f"{sys.argv[2]}/IM{z:04d}.dcm", write_like_original=False)
PY
for view in anterior posterior left right superior inferior; do
  "$render" "$scratch/dicom" --tf ct-skin --shade --view "$view" "${common[@]}" -o "$here/view-dicom-$view.png"
done

# Clipping and projections (README, "Clipping, MIP and MinIP"): the scanner's headrest is a
# plate behind the head (y = 235 .. 243) and a wire beside it (x = 214 .. 226), and a crop box to
# x <= 205, y <= 232 takes both away; a clip plane through the middle (x >= 127.5, the patient's
# left half, removed) opens the skull; MIPs of the head and of the aneurism.
crop=(--crop 0 205 0 232 0 112)
"$render" "$scratch/dicom" --tf ct-skin --shade --view left --azimuth 40 "${common[@]}" -o "$here/clip-dicom-headrest.png"
"$render" "$scratch/dicom" --tf ct-skin --shade --view left --azimuth 40 "${crop[@]}" "${common[@]}" -o "$here/clip-dicom-cropped.png"
"$render" "$scratch/dicom" --tf ct-bone --shade --view left --azimuth -30 --elevation 15 "${crop[@]}" --clip -1 0 0 127.5 \
    "${common[@]}" -o "$here/clip-dicom-plane.png"
"$render" "$data/aneurism_256x256x256_uint8.raw.gz" --mode mip --tf mip --azimuth 30 "${common[@]}" -o "$here/mip-aneurism.png"
"$render" "$scratch/dicom" --mode mip --tf ct-mip --view left "${crop[@]}" "${common[@]}" -o "$here/mip-dicom.png"

# Label maps (README, "Label maps"): no label dataset is in ../shared/data, so
# cthead_labels.py derives one from cthead into the scratch directory (thresholds into tissue
# classes; NumPy for /usr/bin/python3), coloured by the Slicer table beside this script; and the
# same voxels through a scalar transfer function with the table's colours, to show what
# interpolating labels does.
/usr/bin/python3 "$here/cthead_labels.py" "$data/cthead_256x256x113_uint16.raw.gz" "$scratch/cthead-labels.nii.gz" >/dev/null
labels=(--labels "$here/cthead-labels.ctbl" --shade --view left --azimuth -30 --elevation 15 "${crop[@]}" "${common[@]}")
"$render" "$scratch/cthead-labels.nii.gz" "${labels[@]}" -o "$here/labels-cthead.png"
"$render" "$scratch/cthead-labels.nii.gz" "${labels[@]}" --clip -1 0 0 127.5 -o "$here/labels-cthead-cut.png"
printf '0 0 0 0 0\n1 0.902 0.706 0.588 0.0235\n2 0.784 0.353 0.353 0.0118\n3 0.941 0.902 0.784 1\n4 0.471 0.667 1 1\n' > "$scratch/labels-as-scalars.tf"
"$render" "$scratch/cthead-labels.nii.gz" --tf "$scratch/labels-as-scalars.tf" --shade --view left --azimuth -30 --elevation 15 \
    "${crop[@]}" --clip -1 0 0 127.5 "${common[@]}" -o "$here/labels-cthead-interpolated.png"
