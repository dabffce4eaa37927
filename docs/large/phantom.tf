# The large case's transfer function (docs/LARGE.md) for docs/large/make_phantom.py's head:
# a faint scalp and skull, the brain barely there, bright lesions and red vessels.
0    0   0   0   0
36   0   0   0   0
40   0.9 0.7 0.6 0.01
46   0.9 0.7 0.6 0
54   0.7 0.5 0.5 0
60   0.7 0.5 0.5 0.0004
84   0.8 0.6 0.6 0.0008
100  0.9 0.9 0.9 0
118  0.9 0.9 0.9 0
125  1   1   1   0.02
132  0.9 0.9 0.9 0
145  1   0.8 0.2 0
150  1   0.8 0.2 0.3
170  1   0.5 0.2 0.3
175  0.9 0.1 0.1 0.6
190  0.9 0.1 0.1 0.6
200  1   0.9 0.3 0.4
255  1   1   0.6 0.8
