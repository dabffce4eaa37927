# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets aneurism): aneurism (uint8): 99% of voxels are 0 (p99 = 1); the vessels spread thinly over 8..255 with a
# peak at 248..255 (contrast agent); 0.6% of voxels >= 40.
# Translucent: Zero up to 40 (clear of the low-value fringe), translucent red vessels, bright contrast.
0 0 0 0 0
40 0 0 0 0
80 0.8 0.2 0.1 0.05
160 1 0.5 0.3 0.3
255 1 0.9 0.8 0.9
