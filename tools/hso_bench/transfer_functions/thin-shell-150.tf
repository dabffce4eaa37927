# A thin shell: opaque-ish only for values 150-154 (ramps 148-150 and 154-156), for pre-integration
0 1 1 1 0
148 1 1 1 0
150 1 0.8 0.5 0.6
154 1 0.8 0.5 0.6
156 1 1 1 0
255 1 1 1 0
