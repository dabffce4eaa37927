"""Where a volume sits in hso's world (patient LPS, hso.h ORIENTATION) when it comes with a
voxel-to-world affine in nibabel's convention: 4 x 4, RAS+ millimetres, applied to the voxel
indices [i, j, k, 1]. The arithmetic is the tools' (tools/common/core/orientation.cpp and the NIfTI
reader), step for step in double precision, so an image handed over from Python is placed
exactly where hso-render places the file it came from."""

import math


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _orthonormalise(a, units):
    """a minus its components along the unit vectors, scaled to unit length; None if nothing
    (or nothing finite) is left."""
    for u in units:
        d = _dot(a, u)
        a = [a[r] - d * u[r] for r in range(3)]
    n = math.sqrt(_dot(a, a))
    if not (n > 1e-6) or not math.isfinite(n):
        return None
    return [a[r] / n for r in range(3)]


def affine_placement(affine, zooms=None):
    """(spacing, direction, origin) for hso.Engine: spacing the lengths of the affine's first
    three columns (zooms, NIfTI's pixdim, where one agrees with them to 1e-4, as the reader
    keeps pixdim then); direction 3 rows of 3, the columns turned from RAS to LPS and made
    orthonormal as the tools make a file's axes (axis i kept, then the plane of i and j: a
    sheared grid is drawn unsheared); origin the world position of voxel 0, in LPS.
    ValueError for an affine that is not 4 x 4, not finite, or has a zero or parallel axis."""
    rows = [[float(x) for x in row] for row in affine]
    if len(rows) != 4 or any(len(row) != 4 for row in rows):
        raise ValueError("affine must be 4 x 4 (nibabel's voxel-to-world matrix)")
    if not all(math.isfinite(x) for row in rows for x in row):
        raise ValueError("affine holds a value that is not finite")
    # RAS to LPS: x and y change sign.
    flip = (-1.0, -1.0, 1.0)
    axes = [[flip[r] * rows[r][a] for r in range(3)] for a in range(3)]
    origin = tuple(flip[r] * rows[r][3] + 0.0 for r in range(3))
    spacing = []
    for a in range(3):
        size = math.sqrt(_dot(axes[a], axes[a]))
        zoom = abs(float(zooms[a])) if zooms is not None and a < len(zooms) else None
        spacing.append(zoom if zoom is not None and abs(size - zoom) <= 1e-4 * size else size)
    units = []
    for a in range(3):
        unit = _orthonormalise(axes[a], units)
        if unit is None:
            raise ValueError("affine has a zero or parallel axis: the volume cannot be placed")
        units.append(unit)
    direction = tuple(tuple(units[a][r] + 0.0 for a in range(3)) for r in range(3))
    return tuple(spacing), direction, origin
