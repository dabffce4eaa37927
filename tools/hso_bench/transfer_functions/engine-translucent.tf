# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets engine): engine (uint8): background peak near 2 (p50 = 2; 83% of voxels < 16), valley near 74, the block's
# material peak near 142 (136..151), denser parts above 152 (1.7% of voxels).
# Translucent: Zero up to 60 (well above the noise, below the valley), faint blue from 90, the material peak
# at 0.04, dense parts orange and strong.
0 0 0 0 0
60 0 0 0 0
90 0.45 0.55 0.85 0.01
150 0.8 0.8 0.9 0.04
200 1 0.6 0.2 0.4
255 1 0.9 0.6 0.8
