"""A label map derived from the cthead CT (../shared/data), for the README's label-map picture.

usage: /usr/bin/python3 cthead_labels.py CTHEAD_RAW_GZ OUT.nii.gz   (needs NumPy)

cthead is raw 12-bit scanner units (air 20-60, soft tissue about 1000-1100, bone above ~1350).
After a 3 x 3 x 3 box mean, each voxel gets one tissue class by thresholds, and the soft tissue is split by its depth below
the body's surface:
  0  background   value <= 600 (air, the scanner's table below the threshold)
  1  skin         soft tissue (600 .. 1350) within 4 voxels in-plane (2 slices) of the air
  2  soft tissue  deeper soft tissue (brain, muscle)
  3  bone         1350 .. 2100
  4  dense bone   above 2100 (teeth, petrous bone)
Depth is found by eroding the body mask (6-neighbourhood) four times in-plane and twice across
slices (they are 2 units apart). Written as uint8 NIfTI-1 with spacing 1 x 1 x 2; nothing here
is a clinical segmentation.
"""
import gzip
import struct
import sys

import numpy as np

raw = np.frombuffer(gzip.open(sys.argv[1]).read(), dtype="<u2").reshape(113, 256, 256)  # [z, y, x]
# A 3 x 3 x 3 box mean first (edges wrap; the head does not reach them), so the thresholds
# follow the tissue rather than the scanner's noise.
v = np.zeros(raw.shape, dtype=np.float32)
for dz in (-1, 0, 1):
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            v += np.roll(raw, (dz, dy, dx), axis=(0, 1, 2))
v /= 27.0
body = v > 600


def erode(mask, axes):
    out = mask.copy()
    for axis in axes:
        for shift in (1, -1):
            out &= np.roll(mask, shift, axis=axis)
    return out


inner = body
for step in range(4):
    inner = erode(inner, (1, 2) if step % 2 else (0, 1, 2))
labels = np.zeros(v.shape, dtype=np.uint8)
soft = body & (v < 1350)
labels[soft & ~inner] = 1
labels[soft & inner] = 2
labels[(v >= 1350) & (v < 2100)] = 3
labels[v >= 2100] = 4

h = bytearray(352)
struct.pack_into("<i", h, 0, 348)
struct.pack_into("<8h", h, 40, 3, 256, 256, 113, 1, 1, 1, 1)
struct.pack_into("<hh", h, 70, 2, 8)                     # uint8
struct.pack_into("<8f", h, 76, 1, 1, 1, 2, 1, 1, 1, 1)   # pixdim: 1 x 1 x 2
struct.pack_into("<fff", h, 108, 352, 0, 0)              # vox_offset; no scaling
# Where cthead's axes point (RAS, as NIfTI's sform has it): x towards the patient's left, y to
# the back, z from the top of the head down, 2 mm apart; so --view anterior shows the face.
struct.pack_into("<hh", h, 252, 0, 1)                    # qform_code 0, sform_code 1 (scanner)
struct.pack_into("<12f", h, 280, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -2, 0)
h[344:348] = b"n+1\0"
with gzip.open(sys.argv[2], "wb", compresslevel=1) as f:
    f.write(bytes(h) + labels.tobytes())
counts = np.bincount(labels.ravel(), minlength=5)
print("labels " + ", ".join(f"{i}: {c}" for i, c in enumerate(counts)))
