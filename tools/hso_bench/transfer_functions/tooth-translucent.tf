# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets tooth): tooth (uint8): background peak near 82 (p10 = 74, p50 = 79; almost no voxel is 0), valley near
# 122, dentin peak near 162, enamel near 232..239.
# Translucent: Zero up to 100 (above the background peak), translucent dentin, bright enamel.
0 0 0 0 0
100 0 0 0 0
140 0.9 0.8 0.6 0.02
180 0.9 0.8 0.7 0.05
220 1 1 1 0.3
255 1 1 1 0.6
