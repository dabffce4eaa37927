# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets lobster): lobster (uint8): resin peak near 10 (p50 = 10; 94% of voxels < 32, falling off at 24..31), flesh
# 32..135, shell peak near 138, valley near 114.
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 50..54 (ramps 48..50 and
# 54..56), as thin-shell-60.tf. Shell value 50: above the resin's tail (resin near 10, 94% of voxels < 32),
# where the opaque preset puts its surface (4.4% of voxels >= 48).
0 1 1 1 0
48 1 1 1 0
50 1 0.8 0.5 0.6
54 1 0.8 0.5 0.6
56 1 1 1 0
255 1 1 1 0
