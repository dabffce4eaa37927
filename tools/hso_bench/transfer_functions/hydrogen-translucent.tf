# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets hydrogen): hydrogen_atom (uint8, simulation): 67% of voxels are 0 (p50 = 0, p90 = 8), values fall off
# smoothly to about 80, a few voxels near 100..145 and 250.
# Translucent: Zero up to 8 (p90), a blue cloud from 20, orange lobes from 50.
0 0 0 0 0
8 0 0 0 0
20 0.2 0.4 1 0.02
50 0.9 0.5 0.2 0.1
255 1 1 1 0.5
