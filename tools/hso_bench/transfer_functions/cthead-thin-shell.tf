# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets cthead): cthead (uint16, 12-bit raw units): air near 26 (p10 = 22, p50 = 52), valley near 793, soft tissue
# peak near 1048 (1023..1124), bone from about 1200 up to 3272 (7.1% of voxels >= 1125).
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 1500..1550 (ramps 1475..1500 and
# 1550..1575), as thin-shell-60.tf. Shell value 1500: bone above the soft-tissue peak (1023..1124), where
# the opaque preset puts its surface (4.8% of voxels >= 1432); air is near 26. Raw 12-bit units, so the band
# and ramps are 12.5x the uint8 ones (50 wide, ramps of 25).
0 1 1 1 0
1475 1 1 1 0
1500 1 0.8 0.5 0.6
1550 1 0.8 0.5 0.6
1575 1 1 1 0
3272 1 1 1 0
