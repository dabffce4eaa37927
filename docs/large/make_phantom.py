#!/usr/bin/env python3
"""A procedural head phantom of any size, uint8, written slice by slice (memory: a few slices,
whatever the size): the large case of docs/LARGE.md. Never commit its output.

    /usr/bin/python3 docs/large/make_phantom.py 1024 /work/tmp/phantom_1024x1024x1024_uint8.raw

A scalp (40) over a skull shell (125), brain tissue (56..84, a smooth texture), ventricles (16)
and a scatter of small bright lesions (150..250) with thin vessels (180) winding through the
brain, in air (0): empty space to skip, a translucent bulk, shells and small features, unevenly
spread, as a scan has them (docs/large/phantom.tf shows them).
Deterministic: the same size gives the same bytes."""

import math
import sys

import numpy as np


def ellipsoid(centre, radii):
    return (np.array(centre, float), np.array(radii, float))


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    n = int(sys.argv[1])
    path = sys.argv[2]
    rng = np.random.default_rng(30)
    # In units of the volume (-1 .. 1 on each axis), as Shepp-Logan's head.
    head = ellipsoid((0, 0.02, 0), (0.69, 0.92, 0.81))
    skull_in = ellipsoid((0, 0.02, 0), (0.6624, 0.874, 0.78))
    brain = ellipsoid((0, 0.0, 0), (0.6224, 0.834, 0.74))
    ventricles = [ellipsoid((0.22, 0, 0.05), (0.11, 0.31, 0.22)), ellipsoid((-0.22, 0, 0.05), (0.16, 0.41, 0.28))]
    lesions = [(rng.uniform(-0.45, 0.45, 3) * (1, 1.2, 1), rng.uniform(0.01, 0.05), int(rng.integers(150, 251)))
               for _ in range(60)]
    # Vessels: random walks of points, drawn as tubes of radius ~1.5 voxels at 1024.
    vessels = []
    for _ in range(24):
        p = rng.uniform(-0.4, 0.4, 3)
        d = rng.normal(size=3)
        for _ in range(120):
            d = d / np.linalg.norm(d) + rng.normal(scale=0.35, size=3)
            p = np.clip(p + 0.01 * d / np.linalg.norm(d), -0.55, 0.55)
            vessels.append(p.copy())
    vessels = np.array(vessels)
    vessel_r = 1.5 / 512.0
    coords = (np.arange(n) + 0.5) / n * 2 - 1
    y, x = np.meshgrid(coords, coords, indexing="ij")  # a slice indexed [y, x]

    def inside(e, z):
        (cx, cy, cz), (rx, ry, rz) = e
        return ((x - cx) / rx) ** 2 + ((y - cy) / ry) ** 2 + ((z - cz) / rz) ** 2 < 1

    with open(path, "wb") as out:
        for k in range(n):
            z = coords[k]
            v = np.zeros((n, n), np.float32)
            if abs(z) < head[1][2]:
                v[inside(head, z)] = 40
                v[inside(skull_in, z)] = 125
                b = inside(brain, z)
                texture = 70 + 14 * np.sin(9 * x + 3 * z) * np.cos(7 * y - 2 * z) * np.sin(5 * (x + y + z))
                v[b] = texture[b]
                for e in ventricles:
                    v[inside(e, z)] = 16
                for centre, r, value in lesions:
                    if abs(z - centre[2]) < r:
                        v[(x - centre[0]) ** 2 + (y - centre[1]) ** 2 + (z - centre[2]) ** 2 < r * r] = value
                near = vessels[np.abs(vessels[:, 2] - z) < vessel_r]
                for px, py, pz in near:
                    rr = vessel_r ** 2 - (z - pz) ** 2
                    i0, i1 = max(0, int((py - vessel_r + 1) / 2 * n)), min(n, int((py + vessel_r + 1) / 2 * n) + 2)
                    j0, j1 = max(0, int((px - vessel_r + 1) / 2 * n)), min(n, int((px + vessel_r + 1) / 2 * n) + 2)
                    sub = (x[i0:i1, j0:j1] - px) ** 2 + (y[i0:i1, j0:j1] - py) ** 2 < rr
                    v[i0:i1, j0:j1][sub] = 180
            out.write(np.clip(v, 0, 255).astype(np.uint8).tobytes())
            if k % 128 == 127:
                print(f"make_phantom: {k + 1}/{n} slices", file=sys.stderr)
    print(f"make_phantom: wrote {path} ({n}^3 uint8, {n ** 3} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
