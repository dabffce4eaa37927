# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets teapot): boston_teapot (uint8): background peak near 2 (91% of voxels < 16), valley near 38, the pot's
# wall peak near 46, the lobster inside at 112..127.
# Translucent: Zero up to 30, faint blue pot from 50, the lobster (>= 128) bright.
0 0 0 0 0
30 0 0 0 0
50 0.5 0.6 0.85 0.01
90 0.9 0.8 0.6 0.05
128 1 1 1 0.5
255 1 1 1 0.8
