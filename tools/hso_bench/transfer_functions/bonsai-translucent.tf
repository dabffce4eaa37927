# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets bonsai): bonsai (uint8): background peak near 2 (p50 = 0), valley near 26, leaves peak near 34..47,
# trunk and pot up to a bump at 200..207 (1.6% of voxels >= 200).
# Translucent: Zero up to 35 (above the valley), translucent green leaves, brown trunk, bright pot.
0 0 0 0 0
35 0 0 0 0
50 0.3 0.8 0.2 0.03
90 0.35 0.7 0.2 0.06
130 0.6 0.4 0.2 0.3
255 0.95 0.85 0.7 0.7
