#!/usr/bin/env bash
# Renders the README's preset pictures from ../shared/data into this directory (256x256 PNG).
# usage: docs/images/make_images.sh BUILD_DIR   (run from the checkout; needs python3)
# The ct-* presets are in Hounsfield units; cthead is raw scanner units (about HU + 1024), so
# those pictures use a NIfTI copy of cthead with scl_inter = -1024, made in a scratch
# directory (never in the repository), which hso reads as int16 "HU". The clipping pictures
# read cthead as a DICOM series written the same way (RescaleIntercept -1024; Debian's
# /usr/bin/python3 with python3-pydicom, and hso-render built with GDCM).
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

# Clipping and projections (README, "Clipping, MIP and MinIP"). cthead as a DICOM CT series:
# the scanner's headrest is a plate behind the head (y = 235 .. 243) and a wire beside it
# (x = 214 .. 226), and a crop box to x <= 205, y <= 232 takes both away; a clip plane through
# the middle (x >= 127.5 removed) opens the skull; MIPs of the head and of the aneurism.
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
    d.ImagePositionPatient = [0.0, 0.0, 2.0 * z]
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
# (The series' rows run down the patient's back, so the views look from azimuth + 180 with the
# elevation past 90, which turns the head upright.)
side=(--tf ct-skin --shade --azimuth 180 --elevation 170 "${common[@]}")
"$render" "$scratch/dicom" "${side[@]}" -o "$here/clip-dicom-headrest.png"
"$render" "$scratch/dicom" "${side[@]}" --crop 0 205 0 232 0 112 -o "$here/clip-dicom-cropped.png"
"$render" "$scratch/dicom" --tf ct-bone --shade --azimuth 200 --elevation 165 --crop 0 205 0 232 0 112 \
    --clip -1 0 0 127.5 "${common[@]}" -o "$here/clip-dicom-plane.png"
"$render" "$data/aneurism_256x256x256_uint8.raw.gz" --mode mip --tf mip --azimuth 30 "${common[@]}" -o "$here/mip-aneurism.png"
"$render" "$scratch/dicom" --mode mip --tf ct-mip --azimuth 180 --elevation 180 --crop 0 205 0 232 0 112 \
    "${common[@]}" -o "$here/mip-dicom.png"

# Label maps (README, "Label maps"): no label dataset is in ../shared/data, so
# cthead_labels.py derives one from cthead into the scratch directory (thresholds into tissue
# classes; NumPy for /usr/bin/python3), coloured by the Slicer table beside this script; and the
# same voxels through a scalar transfer function with the table's colours, to show what
# interpolating labels does.
/usr/bin/python3 "$here/cthead_labels.py" "$data/cthead_256x256x113_uint16.raw.gz" "$scratch/cthead-labels.nii.gz" >/dev/null
labels=(--labels "$here/cthead-labels.ctbl" --shade --azimuth 200 --elevation 165 --crop 0 205 0 232 0 112 "${common[@]}")
"$render" "$scratch/cthead-labels.nii.gz" "${labels[@]}" -o "$here/labels-cthead.png"
"$render" "$scratch/cthead-labels.nii.gz" "${labels[@]}" --clip -1 0 0 127.5 -o "$here/labels-cthead-cut.png"
printf '0 0 0 0 0\n1 0.902 0.706 0.588 0.0235\n2 0.784 0.353 0.353 0.0118\n3 0.941 0.902 0.784 1\n4 0.471 0.667 1 1\n' > "$scratch/labels-as-scalars.tf"
"$render" "$scratch/cthead-labels.nii.gz" --tf "$scratch/labels-as-scalars.tf" --shade --azimuth 200 --elevation 165 \
    --crop 0 205 0 232 0 112 --clip -1 0 0 127.5 "${common[@]}" -o "$here/labels-cthead-interpolated.png"
