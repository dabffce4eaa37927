"""hso.bricks (hso_io_render_bricks through libhso_io.so): a volume file rendered brick by brick
from Python equals the whole volume rendered through hso.Engine with the same scene, within the
bound hso-render-mpi is held to, and one brick bit for bit; the report and the refusals.

usage: test_bricks.py   (HSO_LIBRARY / HSO_IO_LIBRARY name the build's libraries)"""

import gzip
import os
import shutil
import sys
import tempfile
import unittest

if os.environ.get("HSO_TEST_INSTALLED") != "1":  # else the installed package (test_installed.sh)
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "python"))
import hso  # noqa: E402
import hso.bricks  # noqa: E402

# tests/tools/render_mpi_test.sh and docs/MPI.md "Exactness": the composited bricks' bound.
BOUND = 5e-4
DIMS = (40, 34, 29)


def voxels():
    """A uint8 ball with a brighter core, off centre, x fastest."""
    out = bytearray()
    for z in range(DIMS[2]):
        for y in range(DIMS[1]):
            for x in range(DIMS[0]):
                r2 = (x - 17) ** 2 + (y - 16) ** 2 + (z - 14) ** 2
                out.append(0 if r2 > 150 else (250 if r2 < 20 else 120))
    return bytes(out)


class Bricks(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="hso-python-bricks-")
        self.addCleanup(shutil.rmtree, self.dir)
        self.raw = os.path.join(self.dir, "ball_40x34x29_uint8.raw")
        with open(self.raw, "wb") as f:
            f.write(voxels())

    def whole(self, camera, width, height, pixel_format):
        """The same scene through hso.Engine on the whole volume (read by hso.read_volume)."""
        volume = hso.read_volume(self.raw)
        with hso.Engine(volume.voxels, volume.dims, volume.voxel_type, volume.spacing) as engine:
            info = engine.info()
            engine.set_transfer_function(*hso.transfer_function("ramp", (info["value_min"], info["value_max"])))
            return engine.render(width, height, pixel_format, camera=camera, step=0.5, termination=1.0,
                                 background=(0.0, 0.0, 0.0, 1.0), shading="none", jitter=True)

    def test_equals_the_whole_render(self):
        info = hso.bricks.read_volume_info(self.raw)
        self.assertIsNone(info.voxels)
        self.assertEqual(info.dims, DIMS)
        camera = hso.orbit_camera(info, azimuth=30)
        want = self.whole(camera, 48, 40, "rgba32f")
        calls = []
        for bricks, cut in ((1, "voxels"), (3, "voxels"), (4, "work")):
            with self.subTest(bricks=bricks, cut=cut):
                image, report = hso.bricks.render_bricks(self.raw, bricks=bricks, cut=cut, size=(48, 40), camera=camera,
                                                         pixel_format="rgba32f",
                                                         progress=lambda done, total: calls.append((done, total)))
                self.assertEqual(report["brick_count"], bricks)
                self.assertEqual(calls[-1], (bricks, bricks))
                self.assertAlmostEqual(report["work_balance"],
                                       report["least_brick_samples"] / report["most_brick_samples"])
                difference = float(abs(image - want).max()) if hasattr(image, "shape") else None
                if difference is None:
                    continue  # no NumPy: the bytes path is checked below
                if bricks == 1:
                    self.assertEqual(difference, 0.0)  # one brick is the whole volume, bit for bit
                else:
                    self.assertLessEqual(difference, BOUND)
                self.assertGreater(float(image[..., 0].max()), 0.0)  # the ball is drawn

    def test_hso_render_with_max_memory(self):
        """hso.render(path, max_memory=..., bricks=...) goes brick by brick: one brick and three
        are the whole render at termination 1 within a level of RGBA8 (the brick path rounds its
        float composite to bytes, the engine its own pixels; in RGBA32F one brick is exact,
        test_equals_the_whole_render)."""
        want = hso.render(self.raw, size=(48, 40), preset="ramp", azimuth=30, termination=1.0)
        one = hso.render(self.raw, size=(48, 40), preset="ramp", azimuth=30, max_memory="4GiB")
        self.assertEqual(one.report["brick_count"], 1)
        self.assertEqual(len(bytes(one)), len(bytes(want)))
        self.assertLessEqual(max(abs(a - b) for a, b in zip(bytes(one), bytes(want))), 1)
        three = hso.render(self.raw, size=(48, 40), preset="ramp", azimuth=30, bricks=3, cut="work")
        self.assertEqual(three.report["brick_count"], 3)
        self.assertLessEqual(max(abs(a - b) for a, b in zip(bytes(three), bytes(want))), 1)
        self.assertGreater(max(bytes(three)[0::4]), 0)  # the ball is drawn
        for bad in ({"mode": "mip"}, {"colormap": "hot"}, {"crop": (0, 9, 0, 9, 0, 9)}):
            with self.subTest(refused=bad), self.assertRaises(ValueError):
                hso.render(self.raw, size=(8, 8), bricks=2, **bad)
        with self.assertRaises(TypeError):
            hso.render(hso.read_volume(self.raw), size=(8, 8), max_memory="1GiB")

    def test_gzip_and_a_memory_limit(self):
        packed = os.path.join(self.dir, "ball_40x34x29_uint8.raw.gz")
        with open(packed, "wb") as f:
            f.write(gzip.compress(voxels()))
        image, report = hso.bricks.render_bricks(packed, max_memory="4GiB", size=(32, 32), temp_dir=self.dir)
        self.assertEqual(report["brick_count"], 1)  # it fits
        self.assertEqual(report["decoded_copy_bytes"], DIMS[0] * DIMS[1] * DIMS[2])
        self.assertEqual(sorted(os.listdir(self.dir)), ["ball_40x34x29_uint8.raw", "ball_40x34x29_uint8.raw.gz"])
        self.assertEqual(len(image) if isinstance(image, bytearray) else image.size, 32 * 32 * 4)

    def test_sizes_and_refusals(self):
        self.assertEqual(hso.bricks.parse_size("512MiB"), 512 << 20)
        self.assertEqual(hso.bricks.parse_size("1.5G"), 3 << 29)
        self.assertEqual(hso.bricks.parse_size(4096), 4096)
        for bad in ("12XB", "", "-1", 0, "MiB"):
            with self.subTest(size=bad), self.assertRaises(ValueError):
                hso.bricks.parse_size(bad)
        with self.assertRaises(hso.IoError) as caught:
            hso.bricks.render_bricks(self.raw, size=(8, 8))  # neither a limit nor a count
        self.assertIn("max_memory", caught.exception.message)
        with self.assertRaises(hso.IoError) as caught:
            hso.bricks.render_bricks(self.raw, max_memory="1MiB", size=(8, 8))
        self.assertIn("leaves nothing for the voxels", caught.exception.message)
        with self.assertRaises(hso.IoError) as caught:
            hso.bricks.render_bricks(os.path.join(self.dir, "missing_4x4x4_uint8.raw"), bricks=2, size=(8, 8))
        self.assertIn("missing_4x4x4_uint8.raw", caught.exception.message)
        with self.assertRaises(ValueError):
            hso.bricks.render_bricks(self.raw, bricks=2, cut="diagonal")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=1)
