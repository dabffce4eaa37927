# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets lobster): lobster (uint8): resin peak near 10 (p50 = 10; 94% of voxels < 32, falling off at 24..31), flesh
# 32..135, shell peak near 138, valley near 114.
# Translucent: Zero up to 40 (clear of the resin), translucent red flesh, brighter shell.
0 0 0 0 0
40 0 0 0 0
60 0.8 0.3 0.2 0.02
130 1 0.6 0.4 0.2
255 1 0.9 0.8 0.6
