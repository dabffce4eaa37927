"""hso.io (libhso_io.so through ctypes): read_volume on generated NRRD and raw files and, when
present, a shared dataset; presets; transfer functions; the orbit camera; and a render through
hso.Engine that must equal, byte for byte, the render io_reference (a C program on libhso_io.a
and libhso.a, which the io_library test ties to hso-render's PNG) makes of the same scene.

usage: test_io.py IO_REFERENCE_EXECUTABLE [DATA_DIR]
       (HSO_LIBRARY names libhso.so, HSO_IO_LIBRARY libhso_io.so)"""

import ctypes
import gzip
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

if os.environ.get("HSO_TEST_INSTALLED") != "1":  # else the installed package (test_installed.sh)
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "python"))
import hso  # noqa: E402
from hso import _ffi_io  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import data_skip  # noqa: E402
import dicom_fixture  # noqa: E402
from data_skip import skip_for_missing_data  # noqa: E402

REFERENCE = None
DATA_DIR = None
DIMS = (20, 16, 12)  # the ball's


def ball_voxels():
    """A 20x16x12 uint8 ball, value 200 and up inside, 0 outside, x fastest."""
    out = bytearray()
    for z in range(DIMS[2]):
        for y in range(DIMS[1]):
            for x in range(DIMS[0]):
                r2 = (x - 10) ** 2 + (y - 8) ** 2 + (z - 6) ** 2
                out.append(200 + 30 - r2 if r2 < 30 else 0)
    return bytes(out)


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)
    return path


def nrrd(fields, payload):
    return ("NRRD0004\n" + fields + "\n").encode() + payload


def run_reference(out_dir, volume, preset, azimuth, elevation, distance, fov, ortho, width, height):
    # The C program reads DICOM through the build tree's helper: HSO_REFERENCE_DICOM_READER when
    # the Python side must find the package's own (test_installed.sh), else HSO_DICOM_READER.
    env = dict(os.environ)
    if os.environ.get("HSO_REFERENCE_DICOM_READER"):
        env["HSO_DICOM_READER"] = os.environ["HSO_REFERENCE_DICOM_READER"]
    subprocess.run([REFERENCE, out_dir, volume, preset, str(azimuth), str(elevation), str(distance), str(fov),
                    "1" if ortho else "0", str(width), str(height)], check=True, env=env)
    with open(os.path.join(out_dir, "rgba8.bin"), "rb") as f:
        return f.read()


def as_bytes(image):
    return image.tobytes() if hasattr(image, "tobytes") and not isinstance(image, bytearray) else bytes(image)


# hso-render's defaults (tools/hso_render.cpp), as io_reference sets them.
HSO_RENDER_SETTINGS = dict(step=0.5, termination=0.99, background=(0.0, 0.0, 0.0, 1.0), shading="none",
                           accelerator="octree", leap="exact", jitter=True, max_samples=10 ** 11)


class Io(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="hso-python-io-")
        self.addCleanup(shutil.rmtree, self.dir)

    def path(self, name):
        return os.path.join(self.dir, name)

    def test_struct_sizes_match_the_compiler(self):
        run_reference(self.dir, write(self.path("ball.nrrd"), nrrd("type: uchar\ndimension: 3\nsizes: 20 16 12\n"
                                                                   "encoding: raw\n", ball_voxels())),
                      "ramp", 0, 20, 1.5, 30, False, 4, 4)
        with open(self.path("struct_sizes.txt")) as f:
            for line in f.read().split("\n"):
                if line:
                    name, size = line.split()
                    with self.subTest(struct=name):
                        self.assertEqual(ctypes.sizeof(_ffi_io.STRUCTS[name]), int(size))

    def test_read_volume_nrrd_gzip_with_spacing(self):
        voxels = ball_voxels()
        path = write(self.path("ball.nrrd"), nrrd("type: uchar\ndimension: 3\nsizes: 20 16 12\nspacings: 1 1.5 2\n"
                                                  "encoding: gzip\n", gzip.compress(voxels)))
        v = hso.read_volume(path)
        self.assertEqual(v.dims, DIMS)
        self.assertEqual(v.spacing, (1.0, 1.5, 2.0))
        self.assertEqual(v.voxel_type, "uint8")
        self.assertEqual(v.format, "nrrd")
        self.assertEqual(v.name, "ball")
        self.assertEqual(v.path, path)
        self.assertEqual(v.notes, [])
        self.assertEqual(as_bytes(v.voxels), voxels)
        try:
            import numpy
        except ImportError:
            return
        self.assertIsInstance(v.voxels, numpy.ndarray)
        self.assertEqual(v.voxels.shape, (12, 16, 20))  # (z, y, x)
        self.assertEqual(v.voxels.dtype, numpy.uint8)
        self.assertEqual(int(v.voxels[6, 8, 10]), 230)  # the centre, indexed z, y, x

    def test_read_volume_keeps_the_readers_notes_and_types(self):
        # Big-endian int32 values 0 .. 3000: held exactly as int16 (signed stays signed), which the reader notes.
        values = [(i * 7) % 3001 for i in range(5 * 4 * 3)]
        path = write(self.path("wide.nrrd"), nrrd("type: int\ndimension: 3\nsizes: 5 4 3\nendian: big\n"
                                                  "encoding: raw\n", struct.pack(">60i", *values)))
        v = hso.read_volume(path)
        self.assertEqual(v.voxel_type, "int16")
        self.assertEqual(len(v.notes), 1)
        self.assertIn("stored as int32", v.notes[0])
        self.assertEqual(as_bytes(v.voxels), struct.pack("=60h", *values))

    def test_read_volume_raw_by_name_and_by_options(self):
        voxels = ball_voxels()
        v = hso.read_volume(write(self.path("ball_20x16x12_uint8.raw.gz"), gzip.compress(voxels)))
        self.assertEqual((v.name, v.format, v.dims), ("ball", "raw", DIMS))
        self.assertEqual(as_bytes(v.voxels), voxels)
        anonymous = write(self.path("anonymous.bin"), voxels)
        with self.assertRaises(hso.IoError) as caught:
            hso.read_volume(anonymous)
        self.assertEqual(caught.exception.status, -2)  # usage: hso-render exits 2
        self.assertIn("pass --dims X Y Z and --type", str(caught.exception))
        v = hso.read_volume(anonymous, dims=(12, 16, 20), voxel_type="uint8", spacing=(2, 1, 1))
        self.assertEqual((v.dims, v.spacing), ((12, 16, 20), (2.0, 1.0, 1.0)))

    def test_read_volume_without_numpy_gives_a_bytearray(self):
        voxels = ball_voxels()
        original = hso.io._numpy
        hso.io._numpy = lambda: None
        try:
            v = hso.read_volume(write(self.path("ball_20x16x12_uint8.raw"), voxels))
        finally:
            hso.io._numpy = original
        self.assertIsInstance(v.voxels, bytearray)
        self.assertEqual(bytes(v.voxels), voxels)

    def test_bad_files_raise_the_tools_message(self):
        bad = write(self.path("bad.nrrd"), b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16\nencoding: raw\n\n")
        with self.assertRaises(hso.IoError) as caught:
            hso.read_volume(bad)
        self.assertEqual(caught.exception.status, -3)
        self.assertIn("gives 2 numbers", caught.exception.message)
        self.assertIsInstance(caught.exception, RuntimeError)
        with self.assertRaises(hso.IoError) as caught:
            hso.read_volume(self.path("missing.nii.gz"))
        self.assertIn("cannot open", str(caught.exception))

    def test_read_volume_dicom_as_the_tools_read_it(self):
        # A study folder: the series one folder down. CT with intercept -1024 becomes int16 HU,
        # placed by its positions; a non-integral slope gives float32, the rescaled values.
        stored = lambda x, y, z: 37 * x - 101 * y + 523 * z - 700  # noqa: E731
        dicom_fixture.write_series(self.path("study/ct"), 6, 5, 4, stored, gap=2.5, intercept="-1024",
                                   spacing=(0.5, 0.75))
        v = hso.read_volume(self.path("study"))
        self.assertEqual((v.format, v.voxel_type, v.dims), ("dicom", "int16", (6, 5, 4)))
        self.assertEqual(v.spacing, (0.5, 0.75, 2.5))
        self.assertTrue(v.oriented)
        want = [stored(x, y, z) - 1024 for z in range(4) for y in range(5) for x in range(6)]
        self.assertEqual(as_bytes(v.voxels), struct.pack(f"={len(want)}h", *want))
        self.assertTrue(any("RescaleIntercept -1024 applied" in n for n in v.notes))
        dicom_fixture.write_series(self.path("pet"), 6, 5, 3, stored, slope="0.25", intercept="1.5",
                                   series="1.2.826.0.1.3680043.9.7777.600")
        p = hso.read_volume(self.path("pet"))
        self.assertEqual(p.voxel_type, "float32")
        want = [0.25 * stored(x, y, z) + 1.5 for z in range(3) for y in range(5) for x in range(6)]
        self.assertEqual(as_bytes(p.voxels), struct.pack(f"={len(want)}f", *want))
        # Two series side by side: listed, then picked with series=.
        shutil.copytree(self.path("pet"), self.path("study/pet"))
        with self.assertRaises(hso.IoError) as caught:
            hso.read_volume(self.path("study"))
        self.assertIn("2 DICOM series; pick one with --series", caught.exception.message)
        self.assertIn("in pet/", caught.exception.message)
        self.assertEqual(hso.read_volume(self.path("study"), series="1.2.826.0.1.3680043.9.7777.600").voxel_type,
                         "float32")

    def test_dicom_render_equals_the_c_layer(self):
        ball = ball_voxels()
        dicom_fixture.write_series(self.path("ball"), DIMS[0], DIMS[1], DIMS[2],
                                   lambda x, y, z: ball[(z * DIMS[1] + y) * DIMS[0] + x], gap=1.0)
        volume = hso.read_volume(self.path("ball"))
        self.assertEqual(volume.voxel_type, "int16")  # signed samples stay signed
        with hso.Engine(volume.voxels, volume.dims, volume.voxel_type, volume.spacing, direction=volume.direction,
                        origin=volume.origin) as engine:
            info = engine.info()
            rgba, window = hso.transfer_function("ramp", (info["value_min"], info["value_max"]))
            engine.set_transfer_function(rgba, window)
            image = as_bytes(engine.render(32, 24, "rgba8", camera=hso.orbit_camera(volume, azimuth=30),
                                           **HSO_RENDER_SETTINGS))
        self.assertEqual(image, run_reference(self.dir, self.path("ball"), "ramp", 30, 20, 1.5, 30, False, 32, 24))
        self.assertTrue(any(image[i] for i in range(0, len(image), 4)))

    def test_shared_dataset(self):
        path = os.path.join(DATA_DIR or "", "hydrogen_atom_128x128x128_uint8.raw.gz")
        if not DATA_DIR or not os.path.isfile(path):
            skip_for_missing_data(self, "no hydrogen_atom in the data directory")
        v = hso.read_volume(path)
        self.assertEqual((v.name, v.dims, v.voxel_type, v.format), ("hydrogen_atom", (128, 128, 128), "uint8", "raw"))
        self.assertEqual(len(as_bytes(v.voxels)), 128 ** 3)
        self.assertEqual(hso.default_transfer_function(v), "hydrogen")
        self.assertEqual(hso.default_transfer_function(v, opaque=True), "hydrogen-iso")

    def test_presets(self):
        presets = hso.presets()
        names = [name for name, _ in presets]
        self.assertIn("ramp", names)
        self.assertIn("engine-iso", names)
        self.assertEqual(len(set(names)), len(names))
        self.assertTrue(all(isinstance(d, str) and d for _, d in presets))
        self.assertEqual(dict(presets)["ramp"], "generic uint8 ramp: transparent below 32, then grey to white")
        suits = {name: what for name, _, what in hso.presets(suits=True)}
        self.assertEqual((suits["ct-bone"], suits["ramp"]), ("CT in HU (int16)", "any uint8 scan"))

    def test_transfer_function(self):
        rgba, window = hso.transfer_function("ramp")
        self.assertEqual(len(rgba), 4096 * 4)
        self.assertEqual(window, (0.0, 255.0))
        self.assertEqual([float(x) for x in rgba[-4:]], [1.0, 1.0, 1.0, float(ctypes.c_float(0.3).value)])
        # A far control point is fitted to the voxels' values, with a note.
        far = write(self.path("far.tf"), b"0 0 0 0 0\n100 1 1 1 0.5\n100 1 1 1 0\n1e6 1 1 1 0\n")
        notes = []
        _, fitted = hso.transfer_function(far, (0, 255), notes=notes)
        self.assertLess(fitted[1], 1e6)
        self.assertEqual(len(notes), 1)
        self.assertEqual(hso.transfer_function(far)[1], (0.0, 1e6))
        with self.assertRaises(hso.IoError) as caught:
            hso.transfer_function(write(self.path("bad.tf"), b"0 0 0 0 0\n10 1 1 1 nope\n"))
        self.assertIn("bad.tf", caught.exception.message)
        with self.assertRaises(hso.IoError):
            hso.transfer_function("no-such-preset-or-file")

    def test_orbit_camera(self):
        class Shape:
            dims, spacing, name = (20, 16, 12), (1.0, 1.0, 2.0), "ball"
        camera = hso.orbit_camera(Shape, azimuth=0, elevation=0, distance=2)
        self.assertEqual(camera["projection"], "perspective")
        self.assertEqual(camera["target"], (9.5, 7.5, 11.0))  # the box centre
        diagonal = (20 ** 2 + 16 ** 2 + 24 ** 2) ** 0.5
        self.assertAlmostEqual(camera["position"][0], 9.5 + 2 * diagonal, places=4)
        self.assertEqual(camera["up"], (0.0, 0.0, 1.0))
        self.assertEqual(camera["fov_y_degrees"], 30.0)
        ortho = hso.orbit_camera(Shape, ortho=True)
        self.assertEqual(ortho["projection"], "orthographic")
        self.assertAlmostEqual(ortho["view_height"], diagonal, places=4)
        Shape.name = "cthead"  # stored head-down: up flips, as in hso-render
        self.assertEqual(hso.orbit_camera(Shape, elevation=0)["up"], (-0.0, -0.0, -1.0))
        with self.assertRaises(hso.IoError) as caught:
            hso.orbit_camera(Shape, distance=0)
        self.assertIn("distance", caught.exception.message)

    def test_an_oriented_twin_renders_the_same_picture(self):
        # The ball stored x-flipped, with a header saying so: read with its direction and
        # origin, given to the engine, seen from the same anatomical view, the same picture.
        voxels = ball_voxels()
        flipped = bytearray(len(voxels))
        for i in range(len(voxels)):
            x, rest = i % DIMS[0], i // DIMS[0]
            flipped[i] = voxels[rest * DIMS[0] + DIMS[0] - 1 - x]
        fields = "type: uchar\ndimension: 3\nsizes: 20 16 12\nspace: LPS\nencoding: raw\n"
        plain = hso.read_volume(write(self.path("plain.nrrd"), nrrd(
            fields + "space directions: (1,0,0) (0,1,0) (0,0,1.5)\nspace origin: (0,0,0)\n", voxels)))
        twin = hso.read_volume(write(self.path("twin.nrrd"), nrrd(
            fields + "space directions: (-1,0,0) (0,1,0) (0,0,1.5)\nspace origin: (19,0,0)\n", bytes(flipped))))
        self.assertEqual(twin.direction, ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
        self.assertEqual(twin.origin, (19.0, 0.0, 0.0))
        self.assertTrue(twin.oriented)
        images = []
        for v in (plain, twin):
            with hso.Engine(v.voxels, v.dims, v.voxel_type, v.spacing, direction=v.direction,
                            origin=v.origin) as engine:
                rgba, window = hso.transfer_function("ramp", (0, 230))
                engine.set_transfer_function(rgba, window)
                camera = hso.orbit_camera(v, elevation=0, view="left")
                images.append(as_bytes(engine.render(24, 24, camera=camera)))
        self.assertEqual(len(images[0]), 24 * 24 * 4)
        self.assertGreater(sum(images[0]), 0)
        self.assertLessEqual(max(abs(a - b) for a, b in zip(*images)), 1)
        with self.assertRaises(hso.IoError) as caught:
            hso.orbit_camera(plain, view="front")
        self.assertIn("is not one of anterior", caught.exception.message)

    def test_render_equals_the_c_layer_and_hso_render(self):
        path = write(self.path("ball.nrrd"), nrrd("type: uchar\ndimension: 3\nsizes: 20 16 12\nspacings: 1 1 1.25\n"
                                                  "encoding: raw\n", ball_voxels()))
        volume = hso.read_volume(path)
        width, height = 48, 40
        with hso.Engine(volume.voxels, volume.dims, volume.voxel_type, volume.spacing, workers=2) as engine:
            info = engine.info()
            for preset, azimuth, elevation, ortho in (("ramp", 30, 20, False), ("engine-iso", -60, 45, True)):
                with self.subTest(preset=preset, ortho=ortho):
                    rgba, window = hso.transfer_function(preset, (info["value_min"], info["value_max"]))
                    engine.set_transfer_function(rgba, window)
                    camera = hso.orbit_camera(volume, azimuth=azimuth, elevation=elevation, ortho=ortho)
                    image = as_bytes(engine.render(width, height, "rgba8", camera=camera, **HSO_RENDER_SETTINGS))
                    want = run_reference(self.dir, path, preset, azimuth, elevation, 1.5, 30, ortho, width, height)
                    self.assertEqual(len(image), width * height * 4)
                    self.assertEqual(image, want)
                    self.assertTrue(any(image[i] for i in range(0, len(image), 4)))  # the ball is drawn


if __name__ == "__main__":
    REFERENCE = sys.argv[1]
    DATA_DIR = sys.argv[2] if len(sys.argv) > 2 else None
    data_skip.main()
