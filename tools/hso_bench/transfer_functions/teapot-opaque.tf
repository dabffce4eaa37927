# hso-bench transfer function: "scalar r g b a" per line (tools/common/core/transfer_function_file.h).
# Histogram (hso-bench --histogram --datasets teapot): boston_teapot (uint8): background peak near 2 (91% of voxels < 16), valley near 38, the pot's
# wall peak near 46, the lobster inside at 112..127.
# Opaque (isosurface-like, rendered with Blinn-Phong): A surface at 45, on the wall peak just above the valley (38): 5.8% of voxels >= 40.
0 0 0 0 0
42 0 0 0 0
50 0.75 0.8 0.9 1
255 1 1 1 1
