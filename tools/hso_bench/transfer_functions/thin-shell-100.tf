# A thin shell: opaque-ish only for values 100-104 (ramps 98-100 and 104-106), for pre-integration
0 1 1 1 0
98 1 1 1 0
100 1 0.8 0.5 0.6
104 1 0.8 0.5 0.6
106 1 1 1 0
255 1 1 1 0
