"""Summarises hso-policy-study output: lines 'instructions dataset|tf|projection|config|...'."""
import collections
import math
import sys

scenes = collections.defaultdict(dict)
for line in open(sys.argv[1]):
    ir, label = line.split(' ', 1)
    dataset, tf, projection, config = label.strip().split('|')[:4]
    scenes[(dataset, tf, projection)][config] = int(ir)

configs = sorted({c for s in scenes.values() for c in s})
def geo_mean(xs):
    return math.exp(sum(math.log(x) for x in xs) / len(xs))

print(f"{len(scenes)} scenes; instructions relative to no acceleration (geometric mean)")
for ratio, config in sorted((geo_mean([s[c] / s['none'] for s in scenes.values()]), c) for c in configs):
    print(f"  {config:16s} {ratio:.4f}  ({1 / ratio:.2f}x fewer)")
