#!/usr/bin/env python3
"""engine/src is in folders by stage; a folder includes only itself and the folders below it.

The order is the pipeline's (engine/CMakeLists.txt and README's layout section say what each
folder holds). Checked over every #include "..." line of every file in engine/src: a file
outside the folders, an include of an engine header by its bare name, of a header that does not
exist, or of a folder above the includer's fails the test, with the file and line named. So does a loop of
includes between modules (a header and its .cpp are one module): inside one stage too, each
module builds on the ones it includes and never on one that includes it.
"""
import os
import re
import sys

STAGES = ["base", "octree", "classify", "setup", "arena", "build", "traverse", "integrate", "kernel",
          "render", "api"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def loops(uses):
    """The include loops between modules, one per loop found by a depth-first walk."""
    state, found, path = {}, [], []

    def walk(m):
        state[m] = "open"
        path.append(m)
        for n in sorted(uses.get(m, ())):
            if state.get(n) == "open":
                found.append(path[path.index(n):] + [n])
            elif n not in state:
                walk(n)
        path.pop()
        state[m] = "done"

    for m in sorted(uses):
        if m not in state:
            walk(m)
    return found


def main(src):
    rank = {s: i for i, s in enumerate(STAGES)}
    problems = []
    uses = {}  # module -> the modules it includes (module: the path without its extension)
    headers = set()
    files = []
    for root, _, names in os.walk(src):
        for n in names:
            rel = os.path.relpath(os.path.join(root, n), src)
            files.append(rel)
            headers.add(rel)
    for rel in sorted(files):
        parts = rel.split(os.sep)
        if len(parts) != 2 or parts[0] not in rank:
            problems.append(f"{rel}: not in one of the stage folders {', '.join(STAGES)}")
            continue
        own = parts[0]
        module = os.path.splitext(rel)[0]
        uses.setdefault(module, set())
        with open(os.path.join(src, rel), encoding="utf-8") as f:
            for line_no, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = m.group(1)
                folder = target.split("/")[0]
                if "/" not in target:
                    if any(h.endswith(os.sep + target) for h in headers):
                        problems.append(f"{rel}:{line_no}: includes \"{target}\" without its folder")
                    continue
                if folder not in rank:
                    continue  # hso/hso.h, hso_platform/...: outside engine/src
                if target.replace("/", os.sep) not in headers:
                    problems.append(f"{rel}:{line_no}: includes \"{target}\", which does not exist")
                elif rank[folder] > rank[own]:
                    problems.append(f"{rel}:{line_no}: {own}/ includes \"{target}\", a later stage")
                else:
                    used = os.path.splitext(target.replace("/", os.sep))[0]
                    if used != module:
                        uses[module].add(used)
    problems += [f"include loop: {' -> '.join(c)}" for c in loops(uses)]
    for p in problems:
        print("engine_layers:", p)
    print(f"engine_layers: {len(files)} files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
