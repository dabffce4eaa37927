# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets aneurism): aneurism (uint8): 99% of voxels are 0 (p99 = 1); the vessels spread thinly over 8..255 with a
# peak at 248..255 (contrast agent); 0.6% of voxels >= 40.
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 80..84 (ramps 78..80 and
# 84..86), as thin-shell-60.tf. Shell value 80: the vessel surface of the opaque preset, inside the
# vessels' flat stretch of the histogram (0.46% of voxels >= 80); background is 0.
0 1 1 1 0
78 1 1 1 0
80 1 0.8 0.5 0.6
84 1 0.8 0.5 0.6
86 1 1 1 0
255 1 1 1 0
