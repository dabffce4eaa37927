# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets cthead): cthead (uint16, 12-bit raw units): air near 26 (p10 = 22, p50 = 52), valley near 793, soft tissue
# peak near 1048 (1023..1124), bone from about 1200 up to 3272 (7.1% of voxels >= 1125).
# Translucent: Zero up to 600 (far above the air), faint skin over the soft-tissue peak, a gap at 1350, bone
# from 1600.
0 0 0 0 0
600 0 0 0 0
900 0.9 0.6 0.5 0.004
1100 0.9 0.7 0.6 0.008
1350 0.9 0.8 0.7 0
1600 1 1 0.9 0.15
3272 1 1 1 0.8
