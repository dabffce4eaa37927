# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets teapot): boston_teapot (uint8): background peak near 2 (91% of voxels < 16), valley near 38, the pot's
# wall peak near 46, the lobster inside at 112..127.
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 45..49 (ramps 43..45 and
# 49..51), as thin-shell-60.tf. Shell value 45: on the pot's wall peak (46) just above the valley (38),
# where the opaque preset puts its surface (5.8% of voxels >= 40); background is near 2.
0 1 1 1 0
43 1 1 1 0
45 1 0.8 0.5 0.6
49 1 0.8 0.5 0.6
51 1 1 1 0
255 1 1 1 0
