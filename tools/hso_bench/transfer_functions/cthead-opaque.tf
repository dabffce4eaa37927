# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets cthead): cthead (uint16, 12-bit raw units): air near 26 (p10 = 22, p50 = 52), valley near 793, soft tissue
# peak near 1048 (1023..1124), bone from about 1200 up to 3272 (7.1% of voxels >= 1125).
# Opaque (isosurface-like, rendered with Blinn-Phong): A bone surface at 1500, above the soft tissue: 4.8% of voxels >= 1432.
0 0 0 0 0
1450 0 0 0 0
1550 0.95 0.92 0.85 1
3272 1 1 1 1
