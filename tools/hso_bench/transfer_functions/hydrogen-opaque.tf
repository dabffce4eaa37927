# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets hydrogen): hydrogen_atom (uint8, simulation): 67% of voxels are 0 (p50 = 0, p90 = 8), values fall off
# smoothly to about 80, a few voxels near 100..145 and 250.
# Opaque (isosurface-like, rendered with Blinn-Phong): A surface at 30: 1.9% of voxels >= 31.
0 0 0 0 0
28 0 0 0 0
34 0.3 0.5 1 1
255 1 0.9 0.8 1
