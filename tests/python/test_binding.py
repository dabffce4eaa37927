"""The ctypes binding against the C path: the same scene rendered through libhso.so from Python
must equal, bit for bit, the render python_reference (a C++ program on libhso.a) wrote. Also:
struct layouts, errors as HsoError with the library's status string, buffers of several kinds.

usage: test_binding.py PYTHON_REFERENCE_EXECUTABLE   (HSO_LIBRARY names libhso.so)
With HSO_TEST_INSTALLED=1 the installed hso package is tested (the one `pip install
./tools/python` made, libhso.so inside it), not tools/python of this checkout."""

import array
import os
import subprocess
import sys
import random
import re
import tempfile
import threading
import unittest

if os.environ.get("HSO_TEST_INSTALLED") != "1":
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "python"))
import hso  # noqa: E402
from hso import _ffi  # noqa: E402

REFERENCE = None
DIMS = (23, 19, 17)
WIDTH, HEIGHT = 40, 30
RENDER = dict(camera=dict(projection="perspective", position=(40.0, -30.0, 35.0), target=(11.0, 11.25, 12.0),
                          up=(0.0, 0.0, 1.0), fov_y_degrees=35.0),
              step=0.375, termination=0.95, background=(0.0, 0.0, 0.25, 1.0), shading="phong",
              accelerator="half-skewed")


def setUpModule():
    global REFERENCE
    out = tempfile.mkdtemp(prefix="hso-python-")
    subprocess.run([sys.argv[1], out], check=True)
    REFERENCE = {}
    for name in ("volume.bin", "tf.bin", "rgba32f.bin", "rgba8.bin", "rgba32f_preintegrated.bin", "rgba32f_mip_clipped.bin",
                 "struct_sizes.txt"):
        with open(os.path.join(out, name), "rb") as f:
            REFERENCE[name] = f.read()
    for name in os.listdir(out):
        os.remove(os.path.join(out, name))
    os.rmdir(out)


def engine(voxels=None, **kwargs):
    e = hso.Engine(REFERENCE["volume.bin"] if voxels is None else voxels, DIMS, "int16",
                   spacing=(1.0, 1.25, 1.5), workers=2, **kwargs)
    e.set_transfer_function(REFERENCE["tf.bin"], window=(-100.0, 900.0))
    return e


def as_bytes(image):
    return image.tobytes() if hasattr(image, "tobytes") and not isinstance(image, bytearray) else bytes(image)


class Binding(unittest.TestCase):
    def test_struct_sizes_match_the_compiler(self):
        for line in REFERENCE["struct_sizes.txt"].decode().split("\n"):
            if line:
                name, size = line.split()
                with self.subTest(struct=name):
                    self.assertEqual(__import__("ctypes").sizeof(_ffi.STRUCTS[name]), int(size))

    def test_rgba32f_equals_the_c_path_bit_for_bit(self):
        with engine() as e:
            image = e.render(WIDTH, HEIGHT, "rgba32f", output="bytearray", **RENDER)
        self.assertIsInstance(image, bytearray)
        self.assertEqual(len(image), WIDTH * HEIGHT * 16)
        self.assertEqual(bytes(image), REFERENCE["rgba32f.bin"])
        self.assertNotEqual(bytes(image), bytes(len(image)))  # something was drawn

    def test_rgba8_and_every_accelerator_equal_the_c_path(self):
        with engine(distance_map=True) as e:
            for accelerator in ("none", "octree", "half-skewed", "distance-map"):
                with self.subTest(accelerator=accelerator):
                    settings = dict(RENDER, accelerator=accelerator)
                    self.assertEqual(as_bytes(e.render(WIDTH, HEIGHT, "rgba8", output="bytearray", **settings)),
                                     REFERENCE["rgba8.bin"])

    def test_preintegrated_renders_equal_the_c_path_with_every_accelerator(self):
        with engine(distance_map=True, preintegration=True) as e:
            for accelerator in ("none", "octree", "half-skewed", "distance-map"):
                with self.subTest(accelerator=accelerator):
                    settings = dict(RENDER, accelerator=accelerator)
                    image = e.render(WIDTH, HEIGHT, "rgba32f", output="bytearray", preintegrate=True, **settings)
                    self.assertEqual(bytes(image), REFERENCE["rgba32f_preintegrated.bin"])
        self.assertNotEqual(REFERENCE["rgba32f_preintegrated.bin"], REFERENCE["rgba32f.bin"])
        with engine() as e, self.assertRaises(hso.HsoError) as raised:
            e.render(WIDTH, HEIGHT, "rgba32f", preintegrate=True)
        self.assertEqual(raised.exception.status, -14)  # HSO_ERROR_NOT_BUILT: made without the table

    def test_mip_with_clipping_equals_the_c_path_with_every_accelerator(self):
        with engine(distance_map=True) as e:
            for accelerator in ("none", "octree", "half-skewed", "distance-map"):
                with self.subTest(accelerator=accelerator):
                    image = e.render(WIDTH, HEIGHT, "rgba32f", output="bytearray", mode="mip",
                                     clip_planes=[(1.0, 0.5, 0.0, -9.0)], crop=(0, 20, 2, 18, 1, 15),
                                     **dict(RENDER, accelerator=accelerator, shading="none"))
                    self.assertEqual(bytes(image), REFERENCE["rgba32f_mip_clipped.bin"])
        self.assertNotEqual(REFERENCE["rgba32f_mip_clipped.bin"], REFERENCE["rgba32f.bin"])
        with engine() as e:
            for bad in (dict(mode="max"), dict(clip_planes=[(1, 2, 3)]), dict(clip_planes=[(1, 0, 0, 0)] * 7),
                        dict(crop=(0, 1, 2)), dict(crop=(0, 1, 2, 3, 4, -5))):
                with self.subTest(bad=bad), self.assertRaises((ValueError, TypeError)):
                    e.render(WIDTH, HEIGHT, **bad)
            with self.assertRaises(hso.HsoError) as raised:  # the engine's own check: past the volume
                e.render(WIDTH, HEIGHT, crop=(0, 99, 0, 1, 0, 1))
            self.assertEqual(raised.exception.status, -2)

    def test_every_simd_level_equals_the_c_path(self):
        for level in hso.engine.SIMD_LEVELS:
            with self.subTest(simd=level):
                try:
                    e = engine(simd=level)
                except hso.HsoError as error:
                    self.assertEqual(error.status, -17)  # HSO_ERROR_SIMD_UNSUPPORTED: this CPU lacks it
                    continue
                with e:
                    self.assertEqual(bytes(e.render(WIDTH, HEIGHT, "rgba32f", output="bytearray", **RENDER)),
                                     REFERENCE["rgba32f.bin"])
                    self.assertEqual(e.info()["simd_lanes"], {"scalar": 1, "avx2": 8, "avx512": 16}.get(level, e.info()["simd_lanes"]))
        with self.assertRaises(ValueError):
            engine(simd="sse9")

    def test_writable_and_array_buffers_are_used(self):
        voxels = array.array("h")
        voxels.frombytes(REFERENCE["volume.bin"])
        with engine(voxels) as e:
            self.assertEqual(bytes(e.render(WIDTH, HEIGHT, "rgba32f", output="bytearray", **RENDER)),
                             REFERENCE["rgba32f.bin"])
            info = e.info()
        self.assertEqual(info["dims"], DIMS)
        self.assertEqual(info["value_min"], -500.0)

    def test_numpy_output_when_numpy_is_present(self):
        try:
            import numpy
        except ImportError:
            self.skipTest("NumPy is not installed")
        voxels = numpy.frombuffer(REFERENCE["volume.bin"], dtype=numpy.int16).copy()
        with engine(voxels) as e:
            image = e.render(WIDTH, HEIGHT, "rgba32f", **RENDER)
        self.assertEqual(image.shape, (HEIGHT, WIDTH, 4))
        self.assertEqual(image.dtype, numpy.float32)
        self.assertEqual(image.tobytes(), REFERENCE["rgba32f.bin"])

    def test_errors_raise_hso_error_with_the_status_string(self):
        with hso.Engine(REFERENCE["volume.bin"], DIMS, "int16") as e:
            with self.assertRaises(hso.HsoError) as caught:
                e.render(8, 8, output="bytearray")  # no transfer function yet
            self.assertEqual(caught.exception.status, -11)
            self.assertEqual(caught.exception.message, hso.status_string(-11))
            self.assertIn(hso.status_string(-11), str(caught.exception))
            e.set_transfer_function([0, 0, 0, 0, 1, 1, 1, 1], window=(0, 1))
            with self.assertRaises(hso.HsoError) as caught:
                e.render(0, 8, output="bytearray")
            self.assertEqual(caught.exception.status, -13)  # HSO_ERROR_INVALID_IMAGE
            with self.assertRaises(hso.HsoError) as caught:
                e.set_transfer_function([0, 0, 0, 0, 1, 1, 1, 1], window=(1, 0))
            self.assertEqual(caught.exception.status, -10)
            with self.assertRaises(hso.HsoError) as caught:
                e.render(8, 8, output="bytearray", accelerator="distance-map")
            self.assertEqual(caught.exception.status, -14)  # HSO_ERROR_NOT_BUILT
        with self.assertRaises(hso.HsoError) as caught:
            hso.Engine(b"", (0, 4, 4), "uint8")
        self.assertEqual(caught.exception.status, -4)  # HSO_ERROR_INVALID_DIMS
        with self.assertRaises(ValueError):
            hso.Engine(b"\0" * 10, (4, 4, 4), "uint8")  # wrong byte count, caught in Python
        with self.assertRaises(ValueError):
            hso.Engine(b"\0" * 64, (4, 4, 4), "float32")

    # Threads (issue 14): calls on one engine are serialised, close() from another thread cancels
    # a render in progress and waits for it, and a long render can be stopped.

    NEEDLE = bytes(100 + i % 100 for i in range(2048))  # 2048 x 1 x 1 uint8
    # End on, orthographic, the finest step, no termination: 2,097,152 samples a ray, ~8.6e9 for
    # 64 x 64 pixels (minutes): a render that only stops if cancelled.
    NEEDLE_RENDER = dict(camera=dict(projection="orthographic", position=(-10.0, 0.0, 0.0), target=(0.0, 0.0, 0.0),
                                     up=(0.0, 1.0, 0.0), view_height=0.9),
                         step=1.0 / 1024, termination=1.0, accelerator="none", output="bytearray")

    def needle(self):
        e = hso.Engine(self.NEEDLE, (2048, 1, 1), "uint8", workers=2)
        e.set_transfer_function([0, 0, 0, 0, 1, 1, 1, 0.01], window=(100, 255))
        return e

    def run_in_thread(self, call):
        result = {}

        def body():
            try:
                result["value"] = call()
            except Exception as error:  # noqa: BLE001 - the test inspects what was raised
                result["error"] = error
        t = threading.Thread(target=body)
        t.start()
        return t, result

    def test_close_during_a_long_render_cancels_it_and_returns(self):
        rng = random.Random(14)
        for i in range(20):
            e = self.needle()
            t, result = self.run_in_thread(lambda: e.render(64, 64, **self.NEEDLE_RENDER))
            threading.Event().wait(rng.random() * 0.02)
            e.close()
            t.join(timeout=120)
            self.assertFalse(t.is_alive(), "the render did not stop")
            error = result.get("error")
            # Cancelled in flight, or closed before it began: never a finished render.
            if isinstance(error, hso.HsoError):
                self.assertEqual(error.status, -20)  # HSO_ERROR_CANCELLED
            else:
                self.assertIsInstance(error, ValueError, f"iteration {i}: {result}")
            with self.assertRaises(ValueError):
                e.render(4, 4, output="bytearray")

    def test_close_racing_a_short_render_leaves_a_whole_image_or_an_error(self):
        with engine() as e:
            expected = as_bytes(e.render(WIDTH, HEIGHT, "rgba8", output="bytearray", **RENDER))
        rng = random.Random(7)
        outcomes = set()
        for _ in range(40):
            e = engine()
            t, result = self.run_in_thread(lambda: e.render(WIDTH, HEIGHT, "rgba8", output="bytearray", **RENDER))
            threading.Event().wait(rng.random() * 0.004)
            e.close()
            t.join(timeout=60)
            self.assertFalse(t.is_alive())
            if "value" in result:
                self.assertEqual(as_bytes(result["value"]), expected)
                outcomes.add("rendered")
            elif isinstance(result["error"], hso.HsoError):
                self.assertEqual(result["error"].status, -20)
                outcomes.add("cancelled")
            else:
                self.assertIsInstance(result["error"], ValueError)
                outcomes.add("closed first")
        self.assertTrue(outcomes)

    def test_renders_from_two_threads_are_serialised(self):
        with engine() as e:
            expected = as_bytes(e.render(WIDTH, HEIGHT, "rgba32f", output="bytearray", **RENDER))
            for _ in range(10):
                runs = [self.run_in_thread(lambda: e.render(WIDTH, HEIGHT, "rgba32f", output="bytearray", **RENDER))
                        for _ in range(3)]
                for t, result in runs:
                    t.join(timeout=60)
                    self.assertNotIn("error", result)  # not HSO_ERROR_BUSY
                    self.assertEqual(as_bytes(result["value"]), expected)

    def test_cancel_and_max_samples_stop_a_render(self):
        with self.needle() as e:
            stats = {}
            e.render(1, 1, stats=stats, **self.NEEDLE_RENDER)
            with self.assertRaises(hso.HsoError) as caught:
                e.render(64, 64, max_samples=4 * stats["samples"], **self.NEEDLE_RENDER)
            self.assertEqual(caught.exception.status, -21)  # HSO_ERROR_WORK_LIMIT
            t, result = self.run_in_thread(lambda: e.render(64, 64, **self.NEEDLE_RENDER))
            # A cancel() before the render has begun is cleared by it: cancel until it stops (a
            # render of minutes cannot finish on its own in the meantime).
            for _ in range(2400):
                e.cancel()
                t.join(timeout=0.05)
                if not t.is_alive():
                    break
            self.assertFalse(t.is_alive(), "cancel() did not stop the render")
            self.assertEqual(result["error"].status, -20)
            # The next render is not cancelled.
            self.assertEqual(len(e.render(1, 1, **self.NEEDLE_RENDER)), 4)
        with self.assertRaises(ValueError):
            engine().render(4, 4, max_samples=-1)

    @unittest.skipUnless(os.environ.get("HSO_TEST_INSTALLED") == "1", "tests the source tree")
    def test_the_installed_package_and_its_library_are_used(self):
        source = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
        package = os.path.dirname(os.path.realpath(hso.__file__))
        self.assertFalse(package.startswith(source + os.sep), f"hso imported from the checkout: {package}")
        self.assertEqual(os.path.realpath(_ffi.load_library()._name), os.path.join(package, "libhso.so"))

    def test_version_matches_the_header(self):
        header = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "engine", "include", "hso", "hso.h")
        with open(header) as f:
            text = f.read()
        expected = tuple(int(re.search(r"#define HSO_VERSION_%s (\d+)" % part, text).group(1))
                         for part in ("MAJOR", "MINOR", "PATCH"))
        self.assertEqual(hso.version(), expected)
        self.assertEqual(expected, (0, 6, 0))  # 0.6.0: hso_volume_desc grew direction, origin and the brick fields, the transfer function labels


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    unittest.main(argv=sys.argv[:1], verbosity=2)
