#!/usr/bin/python3
# Plain against pre-integrated classification at hso-render's defaults (docs/BENCHMARKS.md, "Why
# pre-integration loses"): per dataset of DATA_DIR, its preset and --opaque --shade, plain steps
# 1, 0.5, 0.25 and pre-integrated steps 4, 2, 1, 0.5, each scored by hso-diff against plain step
# 1/16, with median render times over ROUNDS alternating rounds of 5 frames.
# Usage: preintegration_front.py HSO_RENDER DATA_DIR OUT_DIR ROUNDS
import json, subprocess, sys, os, statistics
R, D, OUT, rounds = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
DIFF = os.path.join(os.path.dirname(R), 'hso-diff')
files = sorted(f for f in os.listdir(D) if f.endswith('.raw.gz'))
configs = [('plain', 1), ('plain', 0.5), ('plain', 0.25), ('pre', 4), ('pre', 2), ('pre', 1), ('pre', 0.5)]
kinds = [('preset', []), ('opaque', ['--opaque', '--shade'])]
def render(f, extra, step, pre, out, frames):
    a = [R, os.path.join(D, f), '--step', str(step), '--frames', str(frames), '--json', '-o', out] + extra
    if pre: a.append('--preintegrate')
    j = json.loads(subprocess.run(a, capture_output=True, text=True, check=True).stdout)
    return j['timings_ms']['render_median']
def rmse(a, b):
    return json.loads(subprocess.run([DIFF, a, b, '--json'], capture_output=True, text=True, check=True).stdout)['rmse']
rows = []
for f in files:
    name = f.split('_')[0]
    for kind, extra in kinds:
        ref = f'{OUT}/{name}-{kind}-ref.exr'
        render(f, extra, 0.0625, False, ref, 1)
        ms = {c: [] for c in configs}
        err = {}
        for r in range(rounds):
            for c in configs:
                img = f'{OUT}/{name}-{kind}-{c[0]}{c[1]}.exr'
                ms[c].append(render(f, extra, c[1], c[0] == 'pre', img, 5))
                if r == 0: err[c] = rmse(ref, img)
        for c in configs:
            rows.append((name, kind, c[0], c[1], err[c], statistics.median(ms[c])))
            print(f'{name} {kind} {c[0]} {c[1]} rmse {err[c]:.6f} ms {statistics.median(ms[c]):.2f}', flush=True)
json.dump(rows, open(f'{OUT}/front.json', 'w'))
