"""hso.render and the Python ways of handing over an oriented volume (issue 28): a NIfTI file
with an sform (CT stored with scl_inter -1024) rendered by hso-render and, through Python, from
its path, from Engine.from_volume(read_volume(path)), from Engine(array, affine=...) and from an
image object (.affine, .dataobj: nibabel's when it is installed, else a duck-typed stand-in), each
with the same options, must give hso-render's pixels exactly (compared by hso-diff, --max-error
0); a [z, y, x] array keeps its meaning; the picture shows itself as PNG and saves.

usage: test_render.py HSO_RENDER HSO_DIFF [DATA_DIR]
       (HSO_LIBRARY names libhso.so, HSO_IO_LIBRARY libhso_io.so)"""

import gzip
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

if os.environ.get("HSO_TEST_INSTALLED") != "1":  # else the installed package (test_installed.sh)
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "python"))
import hso  # noqa: E402
from hso._geometry import affine_placement  # noqa: E402
from hso.picture import picture as as_picture  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import data_skip  # noqa: E402
from data_skip import skip_for_missing_data  # noqa: E402

try:
    import numpy as np
except ImportError:
    np = None
try:
    import nibabel
except ImportError:
    nibabel = None

RENDER = DIFF = DATA_DIR = None
DIMS = (24, 20, 16)  # x, y, z


def stored(x, y, z):
    """A CT-like head: air -1000 (stored 24), a soft ball, a bony shell, off centre so that any
    flip or transposition shows."""
    r2 = (x - 10) ** 2 + (y - 11) ** 2 + ((z - 7) * 1.3) ** 2
    hu = 700 if 36 < r2 < 64 else (40 if r2 <= 36 else -1000)
    if x > 19 and y < 6:
        hu = 300  # a bright block in one corner
    return hu + 1024


def write_nifti(path, sform, slope=1.0, inter=-1024.0):
    """uint16 NIfTI-1 (n+1) with pixdim from the sform's columns, sform_code 1, qform_code 0."""
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, *DIMS, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 512, 16)
    zooms = [sum(sform[r][a] ** 2 for r in range(3)) ** 0.5 for a in range(3)]
    struct.pack_into("<8f", h, 76, 1, *zooms, 1, 1, 1, 1)
    struct.pack_into("<fff", h, 108, 352, slope, inter)
    struct.pack_into("<hh", h, 252, 0, 1)
    struct.pack_into("<12f", h, 280, *[v for row in sform for v in row])
    h[344:348] = b"n+1\0"
    voxels = struct.pack(f"<{DIMS[0] * DIMS[1] * DIMS[2]}H", *[stored(x, y, z) for z in range(DIMS[2])
                                                               for y in range(DIMS[1]) for x in range(DIMS[0])])
    with gzip.open(path, "wb") as f:
        f.write(bytes(h) + voxels)


# RAS: x along -x (the patient's left), y along -y tilted 20 degrees about x, z 1.5 mm, away from 0.
SFORM = ((-0.9, 0.0, 0.0, 40.0), (0.0, -0.8 * 0.9396926, -1.5 * 0.3420201, 12.5), (0.0, -0.8 * 0.3420201, 1.5 * 0.9396926, -30.0))


def png_rgba(png):
    """The RGBA8 pixels of a PNG hso.picture wrote (8-bit RGBA, filter 0 on every row)."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    at, idat, width, height = 8, b"", 0, 0
    while at < len(png):
        length, kind = struct.unpack(">I4s", png[at:at + 8])
        body = png[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert (depth, colour) == (8, 6)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw = zlib.decompress(idat)
    rows = [raw[y * (4 * width + 1):(y + 1) * (4 * width + 1)] for y in range(height)]
    assert all(r[0] == 0 for r in rows)
    return width, height, b"".join(r[1:] for r in rows)


class DuckImage:
    """What hso needs of a nibabel image and nothing more: affine and dataobj (an array indexed
    [i, j, k] with slope and inter, as nibabel's ArrayProxy)."""

    class Proxy:
        def __init__(self, raw, slope, inter):
            self.raw, self.slope, self.inter = raw, slope, inter

        def get_unscaled(self):
            return self.raw

    def __init__(self, raw, affine, slope=1.0, inter=0.0):
        self.affine, self.dataobj = affine, self.Proxy(raw, slope, inter)


class Render(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="hso-python-render-")
        self.addCleanup(shutil.rmtree, self.dir)

    def path(self, name):
        return os.path.join(self.dir, name)

    def hso_render(self, source, out, *options):
        subprocess.run([RENDER, source, "--size", "64x48", "--quiet", "-o", out] + list(options), check=True)
        return out

    def assert_same_pixels(self, a, b):
        result = subprocess.run([DIFF, a, b, "--max-error", "0"], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)

    def test_a_nifti_with_an_sform_every_way_equals_hso_render(self):
        if np is None:
            self.skipTest("NumPy is needed for arrays and image objects")
        path = self.path("head.nii.gz")
        write_nifti(path, SFORM)
        options = dict(view="anterior", preset="ct-bone", shade=True, azimuth=25, size=(64, 48))
        want = self.hso_render(path, self.path("cli.png"), "--view", "anterior", "--tf", "ct-bone", "--shade",
                               "--azimuth", "25")
        hso.render(path, **options).save(self.path("path.png"))
        self.assert_same_pixels(want, self.path("path.png"))
        volume = hso.read_volume(path)
        self.assertEqual(volume.voxel_type, "int16")  # scl_inter -1024 applied: HU
        with hso.Engine.from_volume(volume) as engine:
            self.assertEqual(engine.dims, DIMS)
        hso.render(volume, **options).save(self.path("volume.png"))
        self.assert_same_pixels(want, self.path("volume.png"))
        # The HU array in nibabel's order [i, j, k] with the 4 x 4 affine.
        hu = np.array([[[stored(x, y, z) - 1024 for z in range(DIMS[2])] for y in range(DIMS[1])]
                       for x in range(DIMS[0])], dtype=np.int16)
        affine = [list(row) for row in SFORM] + [[0, 0, 0, 1]]
        affine = [[float(np.float32(v)) for v in row] for row in affine]  # the sform is float32 in the file
        stand_in = DuckImage(hu + 1024, affine, slope=1.0, inter=-1024.0)
        hso.render(stand_in, **options).save(self.path("duck.png"))
        self.assert_same_pixels(want, self.path("duck.png"))
        with hso.Engine(hu, affine=affine) as engine:
            self.assertEqual(engine.dims, DIMS)
            info = engine.info()
            spacing, direction, origin = affine_placement(affine)
            shape = hso.Volume(None, DIMS, spacing, "int16", [], "", "", "", direction, origin, oriented=True)
            rgba, window = hso.transfer_function("ct-bone", (info["value_min"], info["value_max"]))
            engine.set_transfer_function(rgba, window)
            camera = hso.orbit_camera(shape, azimuth=25, elevation=0, view="anterior")
            pixels = engine.render(64, 48, camera=camera, step=0.5, termination=0.99, background=(0, 0, 0, 1),
                                   shading="phong", leap="exact", jitter=True)
        as_picture(pixels, 64, 48).save(self.path("affine.png"))
        self.assert_same_pixels(want, self.path("affine.png"))
        if nibabel is not None:
            image = nibabel.load(path)
            hso.render(image, **options).save(self.path("nibabel.png"))
            self.assert_same_pixels(want, self.path("nibabel.png"))
            in_memory = nibabel.Nifti1Image(hu, image.affine)
            hso.render(in_memory, **options).save(self.path("nibabel-memory.png"))
            self.assert_same_pixels(want, self.path("nibabel-memory.png"))
        # The [i, j, k] array without its affine is taken as [z, y, x]: another picture.
        hso.render(np.ascontiguousarray(hu), **options).save(self.path("transposed.png"))
        result = subprocess.run([DIFF, want, self.path("transposed.png"), "--max-error", "0"], capture_output=True)
        self.assertEqual(result.returncode, 1)

    def test_a_zyx_array_keeps_its_meaning_and_defaults_are_hso_renders(self):
        if np is None:
            self.skipTest("NumPy is needed for arrays")
        zyx = np.array([[[stored(x, y, z) for x in range(DIMS[0])] for y in range(DIMS[1])]
                        for z in range(DIMS[2])], dtype=np.uint16)
        raw = self.path("blob_%dx%dx%d_uint16.raw" % DIMS)
        zyx.tofile(raw)
        for options, flags in (({}, []), ({"mode": "mip"}, ["--mode", "mip"]),
                               ({"colormap": "viridis", "window": 1000, "level": 500}, ["--colormap", "viridis",
                                                                                         "--window", "1000", "--level",
                                                                                         "500"])):
            with self.subTest(options=options):
                want = self.hso_render(raw, self.path("raw.png"), "--spacing", "1", "1", "2", *flags)
                picture = hso.render(zyx, spacing=(1, 1, 2), size=(64, 48), **options)
                picture.save(self.path("array.png"))
                self.assert_same_pixels(want, self.path("array.png"))
                hso.render(raw, spacing=(1, 1, 2), size=(64, 48), **options).save(self.path("raw-py.png"))
                self.assert_same_pixels(want, self.path("raw-py.png"))
                self.assertTrue(picture.any())

    def test_the_picture_is_an_array_that_shows_and_saves_as_png(self):
        ball = bytes(200 if (x - 8) ** 2 + (y - 8) ** 2 + (z - 8) ** 2 < 30 else 0
                     for z in range(16) for y in range(16) for x in range(16))
        raw = self.path("ball_16x16x16_uint8.raw")
        with open(raw, "wb") as f:
            f.write(ball)
        picture = hso.render(raw, size=(40, 30))
        png = picture._repr_png_()
        width, height, rgba = png_rgba(png)
        self.assertEqual((width, height), (40, 30))
        self.assertEqual(rgba, bytes(picture) if np is None else picture.tobytes())
        if np is not None:
            self.assertIsInstance(picture, np.ndarray)
            self.assertEqual((picture.shape, picture.dtype), ((30, 40, 4), np.uint8))
            self.assertIsNone(picture[:, :, :3]._repr_png_())  # no longer RGBA: shown as an array
            self.assertEqual(type(picture + 1), np.ndarray)
        picture.save(self.path("ball.png"))
        self.assert_same_pixels(self.hso_render(raw, self.path("ball-cli.png"), "--size", "40x30"), self.path("ball.png"))
        with self.assertRaises(ValueError):
            picture.save(self.path("ball.jpg"))
        self.assertEqual(sorted(os.listdir(self.dir)), ["ball-cli.png", "ball.png", "ball_16x16x16_uint8.raw"])
        with self.assertRaises(ValueError):
            hso.render(raw, mode="mip", shade=True)
        with self.assertRaises(hso.IoError) as caught:
            hso.render(raw, colormap="jet")
        self.assertIn("--colormap: 'jet' is not one of", caught.exception.message)
        with self.assertRaises(TypeError):
            hso.render(raw, no_such_option=1)

    def test_the_dataset_of_the_readme(self):
        path = os.path.join(DATA_DIR or "", "bonsai_256x256x256_uint8.raw.gz")
        if not DATA_DIR or not os.path.isfile(path):
            skip_for_missing_data(self, "no bonsai in the data directory")
        want = self.hso_render(path, self.path("bonsai-cli.png"))
        hso.render(path, size=(64, 48)).save(self.path("bonsai.png"))
        self.assert_same_pixels(want, self.path("bonsai.png"))


if __name__ == "__main__":
    RENDER, DIFF = sys.argv[1], sys.argv[2]
    DATA_DIR = sys.argv[3] if len(sys.argv) > 3 else None
    data_skip.main()
