#!/usr/bin/env python3
"""Two hso-render command lines side by side: A, B, A, B, ... ROUNDS times each (default 3).

Each command gets --json appended; the figure of a run is its render_min (the fastest of its
--frames renders, the hso_render call alone), a command's figure the minimum over its runs.
Prints both and B/A (above 1: A is faster) and the samples each counted, which must agree when
A and B are builds that differ only in speed. For comparing two builds of the engine, or two
settings, on a quiet machine; the ratio means something only within one call.

usage: ab_render.py "A_HSO_RENDER VOLUME ARGS..." "B_HSO_RENDER VOLUME ARGS..." [ROUNDS]
"""
import json
import shlex
import subprocess
import sys


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    commands = [shlex.split(sys.argv[1]), shlex.split(sys.argv[2])]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    best, samples = [float("inf"), float("inf")], [None, None]
    for _ in range(rounds):
        for i, command in enumerate(commands):
            out = subprocess.run(command + ["--json"], capture_output=True, text=True, check=True).stdout
            j = json.loads(out)
            best[i] = min(best[i], j["timings_ms"]["render_min"])
            samples[i] = j["stats"]["samples"]
    print(f"A {best[0]:8.2f} ms  B {best[1]:8.2f} ms  B/A {best[1] / best[0]:5.3f}  samples {samples[0]} {samples[1]}")


if __name__ == "__main__":
    main()
