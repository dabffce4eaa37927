# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets aneurism): aneurism (uint8): 99% of voxels are 0 (p99 = 1); the vessels spread thinly over 8..255 with a
# peak at 248..255 (contrast agent); 0.6% of voxels >= 40.
# Opaque (isosurface-like, rendered with Blinn-Phong): A vessel surface at 80, inside the vessels' flat stretch of the histogram: 0.46% of voxels >= 80.
0 0 0 0 0
75 0 0 0 0
85 0.9 0.35 0.25 1
255 1 0.85 0.75 1
