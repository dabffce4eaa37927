#!/usr/bin/env python3
"""The speed-constrained test: instruction counts of one render, bounded by tests/engine/cost/budgets.txt.

Runs hso-cost-probe (tests/engine/cost/cost_probe.cpp: callgrind client requests around one
hso_render, after a warm-up render) under

    valgrind --tool=callgrind --collect-atstart=no

for a 64x64 render of a small shared dataset, for the dense traversal (none) and the default
accelerator (octree), at the scalar and AVX2 levels. valgrind cannot run AVX-512, so that level
is not measured here. The instructions of the render (the sum of the dumps' "totals:" lines)
become one figure per case: per composited sample for none (the sampling core's cost), per
ray for octree (traversal and sampling together). Counts of the same binary on the same input
are deterministic, so the test checks no timing and never flakes; it fails when a figure
exceeds its allowed value in budgets.txt and prints measured against allowed for every case.

usage:
  instruction_budget.py --probe PATH --data-dir DIR --budgets FILE    check (ctest instruction_budget)
  instruction_budget.py --probe PATH --data-dir DIR --measure [--margin 0.05]
                                                     print a fresh budgets.txt on stdout

Exit status: 0 within budget, 1 over budget (or a failed run), 77 skipped (no valgrind, or the
dataset is missing).
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

DATASET = "hydrogen_atom_128x128x128_uint8.raw.gz"  # 64x64 under callgrind: about a second a case
SIZE = 64
LEVELS = ("scalar", "avx2")                          # not avx512: valgrind does not emulate it
CASES = (  # name, accelerator, probe mode, counter the instructions are divided by, what the figure is
    ("none", "none", "", "samples", "instructions per composited sample"),
    ("octree", "octree", "", "rays", "instructions per ray"),
    # The opaque preset, shaded: the shaded path of the integrator across rays at AVX2.
    ("octree_opaque", "octree", "opaque", "rays", "instructions per ray, opaque preset shaded"),
    # Pre-integration: along the ray (none), and the segments batch across rays at AVX2 (the
    # along-ray walk at scalar), translucent and opaque shaded.
    ("none_pre", "none", "preintegrate", "samples", "instructions per composited sample, pre-integrated"),
    ("octree_pre", "octree", "preintegrate", "rays", "instructions per ray, pre-integrated"),
    ("octree_opaque_pre", "octree", "opaque-preintegrate", "rays", "instructions per ray, opaque preset shaded, pre-integrated"),
)
SKIP = 77


def skip(reason):
    print(f"skipped: {reason}")
    sys.exit(SKIP)


def measure_case(probe, volume, level, accel, mode):
    """(instructions of the render, the probe's counters) under callgrind."""
    with tempfile.TemporaryDirectory(prefix="hso-callgrind-") as scratch:
        out = os.path.join(scratch, "callgrind.out")
        command = ["valgrind", "--tool=callgrind", "--collect-atstart=no", f"--callgrind-out-file={out}",
                   probe, volume, level, accel, str(SIZE)] + ([mode] if mode else [])
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            print(f"FAIL: {' '.join(command)} exited with {run.returncode}\n{run.stdout}{run.stderr}")
            sys.exit(1)
        # One dump at CALLGRIND_DUMP_STATS_AT (the render) and the one at exit (nothing is
        # collected after the render): their totals together are the render's instructions.
        instructions = 0
        for path in glob.glob(out + "*"):
            with open(path) as dump:
                for line in dump:
                    if line.startswith("totals:"):
                        instructions += int(line.split()[1])
    counters = dict(zip(*[iter(run.stdout.split())] * 2))  # "rays 4096 rays_hit 3340 ..."
    try:
        counters = {name: int(value) for name, value in counters.items()}
    except ValueError:
        print(f"FAIL: unexpected output from {probe}: {run.stdout!r}")
        sys.exit(1)
    if instructions == 0:
        print(f"FAIL: callgrind counted no instructions for {level} {accel} (client requests not reached?)")
        sys.exit(1)
    return instructions, counters


def measure_all(probe, data_dir):
    volume = os.path.join(data_dir, DATASET)
    if shutil.which("valgrind") is None:
        skip("valgrind is not installed (apt-get install valgrind)")
    if not os.path.exists(volume):
        skip(f"dataset missing: {volume}")
    print(f"{DATASET}, {SIZE}x{SIZE}, translucent preset (octree_opaque: opaque, shaded); valgrind cannot run "
          f"AVX-512: levels {', '.join(LEVELS)}",
          file=sys.stderr)
    results = []  # (name, figure, what, instructions, counters)
    for case, accel, mode, divisor, what in CASES:
        for level in LEVELS:
            instructions, counters = measure_case(probe, volume, level, accel, mode)
            if counters.get(divisor, 0) == 0:
                print(f"FAIL: {case}.{level}: no {divisor} to divide by ({counters})")
                sys.exit(1)
            results.append((f"{case}.{level}", instructions / counters[divisor], what, instructions, counters))
    return results


def read_budgets(path):
    """{name: (measured, allowed)} from budgets.txt ('#' comments, then NAME MEASURED ALLOWED)."""
    budgets = {}
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            fields = line.split()
            if len(fields) != 3:
                print(f"FAIL: {path}:{number}: expected NAME MEASURED ALLOWED, got {line!r}")
                sys.exit(1)
            budgets[fields[0]] = (float(fields[1]), float(fields[2]))
    return budgets


def print_budgets(results, margin, probe):
    print("# Instruction budgets of the instruction_budget test (tests/engine/cost/instruction_budget.py).")
    print(f"# {DATASET}, {SIZE}x{SIZE}, one worker, under valgrind --tool=callgrind --collect-atstart=no;")
    print("# none: instructions per composited sample; octree: instructions per ray (all rays).")
    print(f"# One line per case: NAME MEASURED ALLOWED, where ALLOWED = MEASURED x (1 + margin), margin {margin:.0%}.")
    print("# The test fails when a case's figure exceeds ALLOWED. Regenerate (Release build, after intended")
    print("# changes) with:")
    print("#   python3 tests/engine/cost/instruction_budget.py --probe build/tests/engine/hso-cost-probe \\")
    print("#       --data-dir ../shared/data --measure > tests/engine/cost/budgets.txt")
    print(f"# measured at {source_revision()}, {valgrind_version()}")
    for name, figure, what, instructions, counters in results:
        print(f"{name:<20} {figure:12.3f} {figure * (1 + margin):12.3f}   "
              f"# {what}: {instructions} instructions, {counters.get('rays', 0)} rays, "
              f"{counters.get('samples', 0)} samples")


def source_revision():
    """The checkout's commit ("commit 65c3d28, with local changes"), for the file's header."""
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        commit = subprocess.run(["git", "-C", here, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", here, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
    except OSError:
        return "an unknown commit"
    if not commit:
        return "an unknown commit"
    return f"commit {commit}" + (" (with local changes)" if dirty else "")


def valgrind_version():
    try:
        return subprocess.run(["valgrind", "--version"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "valgrind (unknown version)"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--probe", required=True, help="the hso-cost-probe executable")
    parser.add_argument("--data-dir", required=True, help="the shared datasets (../shared/data)")
    parser.add_argument("--budgets", help="budgets.txt to check against")
    parser.add_argument("--measure", action="store_true", help="print a fresh budgets.txt instead of checking")
    parser.add_argument("--margin", type=float, default=0.05, help="with --measure: allowed growth (0.05 = 5%%)")
    args = parser.parse_args()
    if not args.measure and not args.budgets:
        parser.error("give --budgets FILE, or --measure")
    budgets = None if args.measure else read_budgets(args.budgets)  # a bad file fails before the runs

    results = measure_all(args.probe, args.data_dir)
    if args.measure:
        print_budgets(results, args.margin, args.probe)
        return 0

    failures = 0
    print(f"{'case':<20} {'measured':>12} {'allowed':>12} {'budgeted':>12}")
    for name, figure, what, instructions, counters in results:
        if name not in budgets:
            print(f"{name:<20} {figure:12.3f} {'-':>12} {'-':>12}  FAIL: no budget in {args.budgets}")
            failures += 1
            continue
        measured, allowed = budgets[name]
        verdict = "ok" if figure <= allowed else "FAIL: over budget"
        failures += figure > allowed
        print(f"{name:<20} {figure:12.3f} {allowed:12.3f} {measured:12.3f}  {figure / measured - 1:+7.2%}  {verdict}"
              f"  ({what}; {instructions} instructions)")
    for name in sorted(set(budgets) - {r[0] for r in results}):
        print(f"{name:<20} FAIL: in {args.budgets} but not measured")
        failures += 1
    print("instruction budget: " + ("FAILED" if failures else "ok"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
