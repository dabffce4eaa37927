# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets hydrogen): hydrogen_atom (uint8, simulation): 67% of voxels are 0 (p50 = 0, p90 = 8), values fall off
# smoothly to about 80, a few voxels near 100..145 and 250.
# Thin shell (the knobs section; pre-integration's case): opaque-ish only for 30..34 (ramps 28..30 and
# 34..36), as thin-shell-60.tf. Shell value 30: on the smooth fall-off (values reach about 80), where the
# opaque preset puts its surface (1.9% of voxels >= 31); 67% of voxels are 0.
0 1 1 1 0
28 1 1 1 0
30 1 0.8 0.5 0.6
34 1 0.8 0.5 0.6
36 1 1 1 0
255 1 1 1 0
