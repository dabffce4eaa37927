# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets engine): engine (uint8): background peak near 2 (p50 = 2; 83% of voxels < 16), valley near 74, the block's
# material peak near 142 (136..151), denser parts above 152 (1.7% of voxels).
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 100..104 (ramps 98..100 and
# 104..106), as thin-shell-60.tf. Shell value 100: between the valley (74) and the block's material peak
# (142), where the opaque preset puts its surface (12.8% of voxels >= 96); background is near 2.
0 1 1 1 0
98 1 1 1 0
100 1 0.8 0.5 0.6
104 1 0.8 0.5 0.6
106 1 1 1 0
255 1 1 1 0
