#!/usr/bin/env python3
"""engine/src is in folders by stage; a folder includes only itself and the folders below it.

The order is the pipeline's (engine/CMakeLists.txt and README's layout section say what each
folder holds). Checked over every #include "..." line of every file in engine/src: a file
outside the folders, an include of an engine header by its bare name, of a header that does not
exist, or of a folder above the includer's fails the test, with the file and line named.
"""
import os
import re
import sys

STAGES = ["base", "octree", "classify", "setup", "arena", "build", "traverse", "integrate", "kernel",
          "render", "api"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def main(src):
    rank = {s: i for i, s in enumerate(STAGES)}
    problems = []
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
    for p in problems:
        print("engine_layers:", p)
    print(f"engine_layers: {len(files)} files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
