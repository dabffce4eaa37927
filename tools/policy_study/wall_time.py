#!/usr/bin/env python3
"""Wall time of the fastest exact configurations, as the defaults were chosen on the SIMD kernels.

For every dataset in DATA_DIR (*.raw.gz) x its translucent and opaque preset, at 512x512, two
workers and the given SIMD level, each configuration renders `--frames 5` with hso-render
(`--json`); the configurations run in turn, ROUNDS times, and a scene's figure is the minimum
over rounds of the median render time. Prints one row per scene and the geometric mean over
scenes of each configuration's time relative to the first (octree, exact leaps, up-one).
Instruction counts (run.sh) cannot see cache misses or lanes waiting for each other; this can,
but it is a timing on a shared machine: run it when the machine is quiet, and compare only
figures from the same run.

usage: wall_time.py HSO_RENDER DATA_DIR [avx512|avx2|scalar] [ROUNDS]
"""
import glob
import json
import math
import os
import subprocess
import sys

CONFIGS = {
    "oct/exact/up1": ["--accel", "octree", "--leap", "exact", "--resume", "up-one"],
    "oct/exact/highest": ["--accel", "octree", "--leap", "exact", "--resume", "highest"],
    "oct/exact/climb": ["--accel", "octree", "--leap", "exact", "--resume", "climb"],
    "hs/exact/climb": ["--accel", "half-skewed", "--leap", "exact", "--resume", "climb"],
    "hs/exact/up1": ["--accel", "half-skewed", "--leap", "exact", "--resume", "up-one"],
    "dm": ["--accel", "distance-map"],
}


def render_ms(render, volume, simd, args):
    command = [render, volume, "--simd", simd, "--frames", "5", "--json", "--quiet"] + args
    out = subprocess.run(command, capture_output=True, text=True, check=True).stdout
    return json.loads(out)["timings_ms"]["render_median"]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    render, data = sys.argv[1], sys.argv[2]
    simd = sys.argv[3] if len(sys.argv) > 3 else "auto"
    rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    volumes = sorted(glob.glob(os.path.join(data, "*.raw.gz")))
    if not volumes:
        sys.exit(f"no *.raw.gz in {data}")
    first = next(iter(CONFIGS))
    logs = {c: [] for c in CONFIGS}
    print(f"{'scene':24s}" + "".join(f"{c:>17s}" for c in CONFIGS))
    for volume in volumes:
        for opaque in (False, True):
            best = {c: math.inf for c in CONFIGS}
            for _ in range(rounds):
                for c, args in CONFIGS.items():
                    best[c] = min(best[c], render_ms(render, volume, simd, args + (["--opaque"] if opaque else [])))
            scene = os.path.basename(volume).split("_")[0] + ("/opaque" if opaque else "/translucent")
            print(f"{scene:24s}" + "".join(f"{best[c]:17.2f}" for c in CONFIGS), flush=True)
            for c in CONFIGS:
                logs[c].append(math.log(best[c] / best[first]))
    print(f"geometric mean time relative to {first}:")
    for c in CONFIGS:
        print(f"  {c:16s} {math.exp(sum(logs[c]) / len(logs[c])):.4f}")


if __name__ == "__main__":
    main()
