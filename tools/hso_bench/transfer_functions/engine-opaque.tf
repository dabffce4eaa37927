# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets engine): engine (uint8): background peak near 2 (p50 = 2; 83% of voxels < 16), valley near 74, the block's
# material peak near 142 (136..151), denser parts above 152 (1.7% of voxels).
# Opaque (isosurface-like, rendered with Blinn-Phong): A surface at 100, between the valley (74) and the material peak (142): 12.8% of voxels >= 96.
0 0 0 0 0
95 0 0 0 0
105 0.85 0.85 0.9 1
255 0.95 0.9 0.8 1
