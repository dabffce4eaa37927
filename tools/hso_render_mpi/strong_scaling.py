#!/usr/bin/env python3
"""Strong scaling of hso-render-mpi on one machine (issue 15): the same frame rendered by
hso-render (one process) and by hso-render-mpi with 1, 2 and 4 ranks, the configurations
interleaved round after round so that load on this shared machine hits them all alike.
Prints, per configuration, the median over rounds of: the frame (render + composite, after a
barrier), the slowest rank's render, the compositing, and the most bytes a rank sent; and the
memory per rank (voxels held, engine block), the load balance (the ranks' mean render time over
the slowest's) and the speed-up over the first configuration.

usage: strong_scaling.py TOOLS_DIR VOLUME [--size WxH] [--rounds N] [--frames N] [-- options...]
"""
import json
import os
import statistics
import subprocess
import sys


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    args = sys.argv[1:]
    extra = []
    if "--" in args:
        extra = args[args.index("--") + 1:]
        args = args[:args.index("--")]
    tools, volume = args[0], args[1]
    size, rounds, frames = "512x512", 5, 3
    i = 2
    while i < len(args):
        if args[i] == "--size": size = args[i + 1]
        elif args[i] == "--rounds": rounds = int(args[i + 1])
        elif args[i] == "--frames": frames = int(args[i + 1])
        else: sys.exit("unknown option " + args[i])
        i += 2
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    os.environ.update(env)
    common = [volume, "--size", size, "--frames", str(frames), "--json"] + extra
    configs = [
        ("hso-render, 1 worker", [f"{tools}/hso-render"] + common + ["--termination", "1", "--threads", "1"]),
        ("hso-render, 2 workers", [f"{tools}/hso-render"] + common + ["--termination", "1", "--threads", "2"]),
    ]
    for ranks in (1, 2, 4):
        configs.append((f"hso-render-mpi, {ranks} rank{'s' if ranks > 1 else ''} x 1 worker",
                        ["mpirun", "-np", str(ranks), "--oversubscribe", f"{tools}/hso-render-mpi"] + common))
    configs.append(("hso-render-mpi, 2 ranks x 2 workers",
                    ["mpirun", "-np", "2", "--oversubscribe", f"{tools}/hso-render-mpi"] + common + ["--threads", "2"]))
    results = {name: [] for name, _ in configs}
    for _ in range(rounds):
        for name, cmd in configs:
            results[name].append(run_json(cmd))
    print(f"{os.path.basename(volume)} {size}, {rounds} rounds x {frames} frames (medians); options: {' '.join(extra) or '-'}")
    print(f"{'configuration':40} {'frame ms':>9} {'render ms':>10} {'composite ms':>13} {'sent B/rank':>12} "
          f"{'voxels B/rank':>14} {'engine B/rank':>14} {'balance':>8}")
    base = None
    for name, runs in results.items():
        if "bricks" in runs[0]:
            frame = statistics.median(r["timings_ms"]["frame_median"] for r in runs)
            render = statistics.median(r["timings_ms"]["render_median_slowest_rank"] for r in runs)
            comp = statistics.median(r["timings_ms"]["composite_median"] for r in runs)
            sent = max(b["bytes_sent"] for r in runs for b in r["bricks"])
            voxels = max(b["voxel_bytes"] for b in runs[0]["bricks"])
            engine = max(b["engine_bytes"] for b in runs[0]["bricks"])
            # Load balance: the ranks' mean render time over the slowest's (1 = even work).
            balance = statistics.median(statistics.mean(b["render_ms"] for b in r["bricks"]) /
                                        max(b["render_ms"] for b in r["bricks"]) for r in runs)
        else:
            frame = render = statistics.median(r["timings_ms"]["render_median"] for r in runs)
            comp, sent = 0.0, 0
            d = runs[0]["dims"]
            voxels = d[0] * d[1] * d[2] * (2 if runs[0]["type"] != "uint8" else 1)
            engine = runs[0]["memory_bytes"]["total"]
            balance = 1.0
        base = base or frame
        print(f"{name:40} {frame:9.1f} {render:10.1f} {comp:13.1f} {sent:12d} {voxels:14d} {engine:14d}"
              f" {balance:8.2f}   x{base / frame:.2f}")


if __name__ == "__main__":
    main()
