#!/usr/bin/python3
"""Pre-integration against plain classification on one dataset and transfer function: the
RMSE of each (classification, step) against a plain step-1/16 reference, and hso-render's
median render time, the two classifications' runs alternating round by round so that load
on the machine hits both alike.

usage: preintegration_front.py HSO_RENDER HSO_DIFF VOLUME TF [--rounds N] [--size WxH]
prints a Markdown table: classification | step | RMSE | median render ms (of the rounds'
medians) | render ms relative to pre-integration at step 2.
"""
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

PLAIN_STEPS = [2.0, 1.0, 0.5, 0.35, 0.25]
PRE_STEPS = [2.0, 1.0]


def main():
    args = sys.argv[1:]
    rounds, size = 5, "512x512"
    if "--rounds" in args:
        i = args.index("--rounds")
        rounds = int(args[i + 1])
        del args[i:i + 2]
    if "--size" in args:
        i = args.index("--size")
        size = args[i + 1]
        del args[i:i + 2]
    if len(args) != 4:
        sys.exit(__doc__)
    render, diff, volume, tf = args
    work = tempfile.mkdtemp(prefix="hso-preint-")

    def run(step, pre, out=None, frames=1):
        cmd = [render, volume, "--tf", tf, "--step", str(step), "--no-jitter", "--size", size,
               "--frames", str(frames), "--json", "--quiet"]
        if pre:
            cmd.append("--preintegrate")
        if out:
            cmd += ["-o", out]
        return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)

    def rmse(a, b):
        text = subprocess.run([diff, a, b], capture_output=True, text=True).stdout
        return float(re.search(r"RMSE ([0-9.e+-]+)", text).group(1))

    reference = os.path.join(work, "reference.png")
    run(0.0625, False, reference)
    configs = [("plain", s) for s in PLAIN_STEPS] + [("pre-integrated", s) for s in PRE_STEPS]
    errors, times = {}, {c: [] for c in configs}
    for c in configs:
        out = os.path.join(work, "%s_%g.png" % c)
        run(c[1], c[0] != "plain", out)
        errors[c] = rmse(reference, out)
    for _ in range(rounds):
        for c in configs:
            times[c].append(run(c[1], c[0] != "plain", frames=5)["timings_ms"]["render_median"])
    base = statistics.median(times[("pre-integrated", 2.0)])
    print("| classification | step | RMSE | render ms | vs pre-integrated step 2 |")
    print("|---|---|---|---|---|")
    for c in configs:
        t = statistics.median(times[c])
        print("| %s | %g | %.6f | %.1f | %.2fx |" % (c[0], c[1], errors[c], t, t / base))


if __name__ == "__main__":
    main()
