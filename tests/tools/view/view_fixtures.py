"""Volumes the viewer tests make for themselves: the tooth with a patient frame (a detached
NRRD header over the dataset's own file, nothing copied), and a small label map with its 3D
Slicer colour table."""
import os

# A patient frame unlike the index axes: x runs to the patient's right, y to the front, z up
# (RAS-like storage, as many NIfTI files are), so every anatomical name differs from the index
# direction it would have without the frame.
TOOTH_DIMS = (103, 94, 161)
TOOTH_DIRECTIONS = "(-1,0,0) (0,-1,0) (0,0,1)"

LABEL_DIMS = (40, 36, 32)  # x, y, z
LABEL_TABLE = """# index name R G B A (3D Slicer colour table)
0 background 0 0 0 0
1 sphere 230 80 60 255
2 box 60 160 230 255
3 slab 240 220 90 255
7 unused 255 255 255 255
"""
LABEL_COLOURS = {1: (230, 80, 60), 2: (60, 160, 230), 3: (240, 220, 90)}


def oriented_tooth(directory, data):
    """tooth.nhdr in `directory`, reading the dataset's gzip file in place."""
    path = os.path.join(directory, "tooth.nhdr")
    with open(path, "w") as f:
        f.write("NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\n" % TOOTH_DIMS +
                "space: left-posterior-superior\nspace directions: %s\nspace origin: (0,0,0)\n" % TOOTH_DIRECTIONS +
                "encoding: gzip\ndata file: %s\n" % os.path.join(os.path.abspath(data), "tooth_103x94x161_uint8.raw.gz"))
    return path


def label_map(directory):
    """(volume path, table path): a sphere (1), a box (2) and a slab (3) in a 40x36x32 uint8
    label map; label 7 is listed but never used."""
    nx, ny, nz = LABEL_DIMS
    voxels = bytearray(nx * ny * nz)
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                label = 0
                if (x - 14) ** 2 + (y - 18) ** 2 + (z - 16) ** 2 <= 8 ** 2:
                    label = 1
                elif 26 <= x <= 34 and 8 <= y <= 28 and 8 <= z <= 24:
                    label = 2
                elif z <= 3:
                    label = 3
                voxels[x + nx * (y + ny * z)] = label
    volume = os.path.join(directory, "labels_%dx%dx%d_uint8.raw" % LABEL_DIMS)
    with open(volume, "wb") as f:
        f.write(bytes(voxels))
    table = os.path.join(directory, "labels.ctbl")
    with open(table, "w") as f:
        f.write(LABEL_TABLE)
    return volume, table


def raw_voxel(data, x, y, z):
    """The tooth's voxel (x, y, z), read from the dataset."""
    import gzip
    nx, ny, _ = TOOTH_DIMS
    with gzip.open(os.path.join(data, "tooth_103x94x161_uint8.raw.gz")) as f:
        return f.read()[x + nx * (y + ny * z)]
