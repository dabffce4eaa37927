# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets tooth): tooth (uint8): background peak near 82 (p10 = 74, p50 = 79; almost no voxel is 0), valley near
# 122, dentin peak near 162, enamel near 232..239.
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 100..104 (ramps 98..100 and
# 104..106), as thin-shell-60.tf. Shell value 100: the rise from the background peak (82; p50 = 79) to the
# valley (122): the shell docs/DESIGN.md measures; below the opaque preset's 130 so it
# wraps the whole tooth.
0 1 1 1 0
98 1 1 1 0
100 1 0.8 0.5 0.6
104 1 0.8 0.5 0.6
106 1 1 1 0
255 1 1 1 0
