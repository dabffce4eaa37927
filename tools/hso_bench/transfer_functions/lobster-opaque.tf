# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets lobster): lobster (uint8): resin peak near 10 (p50 = 10; 94% of voxels < 32, falling off at 24..31), flesh
# 32..135, shell peak near 138, valley near 114.
# Opaque (isosurface-like, rendered with Blinn-Phong): A surface at 50, above the resin's tail: 4.4% of voxels >= 48.
0 0 0 0 0
45 0 0 0 0
55 0.95 0.45 0.3 1
255 1 0.85 0.75 1
