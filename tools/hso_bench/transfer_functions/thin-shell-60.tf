# A thin shell: opaque-ish only for values 60-64 (ramps 58-60 and 64-66), for pre-integration
0 1 1 1 0
58 1 1 1 0
60 1 0.8 0.5 0.6
64 1 0.8 0.5 0.6
66 1 1 1 0
255 1 1 1 0
