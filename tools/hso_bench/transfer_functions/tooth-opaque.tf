# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets tooth): tooth (uint8): background peak near 82 (p10 = 74, p50 = 79; almost no voxel is 0), valley near
# 122, dentin peak near 162, enamel near 232..239.
# Opaque (isosurface-like, rendered with Blinn-Phong): A surface at 130, just above the valley (122): 24.5% of voxels >= 128.
0 0 0 0 0
125 0 0 0 0
135 0.95 0.9 0.8 1
255 1 1 1 1
