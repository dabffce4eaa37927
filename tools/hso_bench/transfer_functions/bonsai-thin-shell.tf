# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets bonsai): bonsai (uint8): background peak near 2 (p50 = 0), valley near 26, leaves peak near 34..47,
# trunk and pot up to a bump at 200..207 (1.6% of voxels >= 200).
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 40..44 (ramps 38..40 and
# 44..46), as thin-shell-60.tf. Shell value 40: the leaves' rise from the valley (26), where the opaque
# preset puts its surface (9.9% of voxels >= 40); background is near 2.
0 1 1 1 0
38 1 1 1 0
40 1 0.8 0.5 0.6
44 1 0.8 0.5 0.6
46 1 1 1 0
255 1 1 1 0
