# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets bonsai): bonsai (uint8): background peak near 2 (p50 = 0), valley near 26, leaves peak near 34..47,
# trunk and pot up to a bump at 200..207 (1.6% of voxels >= 200).
# Opaque (isosurface-like, rendered with Blinn-Phong): A surface at 40, just above the leaves' rise from the valley (26): 9.9% of voxels >= 40.
0 0 0 0 0
38 0 0 0 0
45 0.4 0.75 0.3 1
120 0.6 0.45 0.25 1
255 0.9 0.85 0.75 1
