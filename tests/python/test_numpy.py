"""NumPy first (issue 12, item 2): hso.Engine takes dims, dtype and strides from a [z, y, x]
array. Views the library can read in place (padded rows, sliced steps) and views it cannot
(transposed, Fortran order, reversed, misaligned: copied) must all render, bit for bit, what
the C path rendered from the C-contiguous volume; refused dtypes raise TypeError naming the
dtype; integers outside their C type are refused before anything is allocated.

usage: test_numpy.py PYTHON_REFERENCE_EXECUTABLE   (as test_binding.py, whose scene it shares)"""

import os
import sys
import tracemalloc
import unittest

import test_binding as tb  # puts tools/python on sys.path unless HSO_TEST_INSTALLED=1
from test_binding import hso

try:
    import numpy as np
except ImportError:
    np = None

SPACING = (1.0, 1.25, 1.5)


def setUpModule():
    if np is None:
        raise unittest.SkipTest("NumPy is not installed")
    tb.setUpModule()


def reference_volume():
    """The scene's int16 voxels as a read-only [z, y, x] array (x fastest, as the C side wrote)."""
    return np.frombuffer(tb.REFERENCE["volume.bin"], dtype=np.int16).reshape(tuple(reversed(tb.DIMS)))


def render(voxels, **kwargs):
    with hso.Engine(voxels, spacing=SPACING, workers=2, **kwargs) as e:
        e.set_transfer_function(tb.REFERENCE["tf.bin"], window=(-100.0, 900.0))
        return e.render(tb.WIDTH, tb.HEIGHT, "rgba32f", **tb.RENDER), e


class Layouts(unittest.TestCase):
    def assert_renders_the_reference(self, voxels, in_place):
        image, e = render(voxels)
        self.assertEqual(image.shape, (tb.HEIGHT, tb.WIDTH, 4))
        self.assertEqual(image.dtype, np.float32)
        self.assertEqual(image.tobytes(), tb.REFERENCE["rgba32f.bin"])
        self.assertEqual(e.dims, tb.DIMS)
        self.assertEqual(e.voxel_type, "int16")
        # In place means the engine holds the caller's memory, not a copy of it.
        self.assertEqual(np.shares_memory(e._voxels, voxels), in_place)

    def test_c_order_read_only_array_in_place(self):
        self.assert_renders_the_reference(reference_volume(), in_place=True)

    def test_row_padded_view_in_place_through_the_row_stride(self):
        vol = reference_volume()
        padded = np.full(vol.shape[:2] + (32,), 12345, dtype=np.int16)
        padded[:, :, :tb.DIMS[0]] = vol
        view = padded[:, :, :tb.DIMS[0]]
        self.assertFalse(view.flags.c_contiguous)
        self.assert_renders_the_reference(view, in_place=True)

    def test_slice_with_steps_in_y_and_z_in_place(self):
        vol = reference_volume()
        big = np.full((vol.shape[0] * 2, vol.shape[1] * 3, vol.shape[2]), -32768, dtype=np.int16)
        big[::2, ::3] = vol
        self.assert_renders_the_reference(big[::2, ::3], in_place=True)

    def test_step_in_x_is_copied(self):
        vol = reference_volume()
        big = np.zeros(vol.shape[:2] + (vol.shape[2] * 2,), dtype=np.int16)
        big[:, :, ::2] = vol
        self.assert_renders_the_reference(big[:, :, ::2], in_place=False)

    def test_transposed_view_is_copied(self):
        stored_x_major = np.ascontiguousarray(reference_volume().transpose(2, 1, 0))
        view = stored_x_major.transpose(2, 1, 0)  # [z, y, x] again, x not contiguous
        self.assert_renders_the_reference(view, in_place=False)

    def test_fortran_order_is_copied(self):
        self.assert_renders_the_reference(np.asfortranarray(reference_volume()), in_place=False)

    def test_negative_strides_are_copied(self):
        reversed_view = reference_volume()[::-1, :, ::-1]
        self.assert_renders_the_reference(np.ascontiguousarray(reversed_view)[::-1, :, ::-1], in_place=False)

    def test_misaligned_data_is_copied(self):
        raw = np.zeros(len(tb.REFERENCE["volume.bin"]) + 1, dtype=np.uint8)
        raw[1:] = np.frombuffer(tb.REFERENCE["volume.bin"], dtype=np.uint8)
        view = raw[1:].view(np.int16).reshape(reference_volume().shape)
        self.assertFalse(view.flags.aligned)
        self.assert_renders_the_reference(view, in_place=False)

    def test_flat_array_with_dims_and_explicit_little_endian(self):
        flat = np.frombuffer(tb.REFERENCE["volume.bin"], dtype="<i2")
        image, _ = render(flat, dims=tb.DIMS, voxel_type="int16")
        self.assertEqual(image.tobytes(), tb.REFERENCE["rgba32f.bin"])

    def test_uint16_above_32767_is_read_as_uint16(self):
        wide = reference_volume().astype(np.int32)
        vol = (wide + (40000 - wide.max())).astype(np.uint16)  # the scene shifted to end at 40000
        low = int(vol.min())
        self.assertGreater(low, 32767)
        with hso.Engine(vol, spacing=SPACING) as e:
            info = e.info()
            self.assertEqual(e.voxel_type, "uint16")
            self.assertEqual((info["value_min"], info["value_max"]), (float(low), 40000.0))
            e.set_transfer_function(tb.REFERENCE["tf.bin"], window=(39000.0, 40000.0))
            image = e.render(tb.WIDTH, tb.HEIGHT, "rgba8", **tb.RENDER)
        # The same bytes through the explicit buffer path, named uint16, render the same.
        with hso.Engine(vol.tobytes(), tb.DIMS, "uint16", spacing=SPACING) as e:
            e.set_transfer_function(tb.REFERENCE["tf.bin"], window=(39000.0, 40000.0))
            self.assertEqual(e.render(tb.WIDTH, tb.HEIGHT, "rgba8", output="bytearray", **tb.RENDER),
                             image.tobytes())
        self.assertEqual(image.shape, (tb.HEIGHT, tb.WIDTH, 4))
        self.assertEqual(image.dtype, np.uint8)
        self.assertTrue(image[..., 3].any())

    def test_render_returns_height_width_4(self):
        with hso.Engine(np.full((4, 5, 6), 200, dtype=np.uint8)) as e:
            self.assertEqual(e.dims, (6, 5, 4))
            e.set_transfer_function([1, 1, 1, 1, 1, 1, 1, 1], window=(0, 255))
            self.assertEqual(e.render(7, 3).shape, (3, 7, 4))
            self.assertEqual(e.render(np.int64(2), np.uint16(9), "rgba32f").shape, (9, 2, 4))


class Float32(unittest.TestCase):
    """float32 arrays (hso.h, FLOAT VOXELS): read in place, the same image as the buffer path,
    NaN voxels classified as the first entry, so a transparent first entry hides them."""

    def volume(self):
        z, y, x = np.mgrid[0:12, 0:10, 0:9].astype(np.float32)
        vol = (np.sqrt((x - 4) ** 2 + (y - 4.5) ** 2 + (z - 5.5) ** 2) * np.float32(-0.25) + np.float32(1.5))
        vol[2:5, 2:5, 2:5] = np.nan
        vol[8, 8, 7] = np.inf
        return vol.astype(np.float32)

    def render(self, engine):
        engine.set_transfer_function([0, 0, 0, 0, 1, 0.8, 0.6, 0.5, 1, 1, 1, 0.9], window=(-0.5, 1.5))
        return engine.render(24, 20, "rgba32f")

    def test_array_and_buffer_give_the_same_bits(self):
        vol = self.volume()
        with hso.Engine(vol) as a, hso.Engine(vol.tobytes(), (9, 10, 12), "float32") as b:
            self.assertEqual(a.voxel_type, "float32")
            first, second = self.render(a), self.render(b)
            self.assertEqual(first.tobytes(), second.tobytes())
            self.assertGreater(float(first[..., 3].max()), 0.0)

    def test_nan_voxels_show_as_the_first_entry(self):
        nan = np.full((6, 6, 6), np.nan, np.float32)
        with hso.Engine(nan) as e:
            e.set_transfer_function([0, 0, 0, 0, 1, 1, 1, 1], window=(0, 1))
            self.assertEqual(float(e.render(8, 8, "rgba32f")[..., 3].max()), 0.0)
            e.set_transfer_function([1, 0, 0, 0.5, 1, 1, 1, 0], window=(0, 1))
            self.assertGreater(float(e.render(8, 8, "rgba32f")[..., 3].max()), 0.0)


class LabelMaps(unittest.TestCase):
    """set_transfer_function(labels=True): labels 1 and 3 side by side never show label 2's
    colour (nearest voxel, never a blend), which a scalar window over the same voxels does."""

    TABLE = [0, 0, 0, 0,  1, 0, 0, 0.2,  0, 1, 0, 0.2,  0, 0, 1, 0.2]

    def render(self, voxels, **table):
        with hso.Engine(voxels, spacing=(1.0, 1.0, 1.0)) as e:
            e.set_transfer_function(self.TABLE, **table)
            camera = {"position": (11.0, 60.0, 9.0), "target": (11.0, 8.0, 9.0), "up": (0.0, 0.0, 1.0)}
            return e.render(32, 32, "rgba32f", camera=camera, shading="phong" if table.get("labels") else "default")

    def test_nearest_labels_never_blend(self):
        z, y, x = np.mgrid[0:19, 0:17, 0:23]
        voxels = np.where(x < 11, 1, 3).astype(np.uint16)
        labels = self.render(voxels, labels=True)
        unshaded = None
        with hso.Engine(voxels, spacing=(1.0, 1.0, 1.0)) as e:
            e.set_transfer_function(self.TABLE, labels=True)
            unshaded = e.render(32, 32, "rgba32f", camera={"position": (11.0, 60.0, 9.0), "target": (11.0, 8.0, 9.0),
                                                            "up": (0.0, 0.0, 1.0)})
        self.assertEqual(float(unshaded[..., 1].max()), 0.0)
        self.assertGreater(float(unshaded[..., 0].max()), 0.0)
        self.assertGreater(float(unshaded[..., 2].max()), 0.0)
        self.assertGreater(float(labels[..., 3].max()), 0.0)
        scalar = self.render(voxels, window=(0.0, 3.0))
        self.assertGreater(float(scalar[..., 1].max()), 0.0)

    def test_a_scalar_table_needs_a_window(self):
        with hso.Engine(np.zeros((2, 2, 2), np.uint8)) as e:
            with self.assertRaises(ValueError):
                e.set_transfer_function(self.TABLE)


class Refusals(unittest.TestCase):
    def test_refused_dtypes_raise_type_error_naming_the_dtype(self):
        shape = (3, 4, 5)
        for dtype in ("float64", "float16", "bool", "object", "int8", "int32", "uint32",
                      "int64", "uint64", "complex64", ">u2", ">i2", "S2", [("a", "<u2")]):
            with self.subTest(dtype=dtype):
                array = np.zeros(shape, dtype=dtype)
                with self.assertRaises(TypeError) as caught:
                    hso.Engine(array)
                self.assertTrue(str(array.dtype) in str(caught.exception) or array.dtype.str in str(caught.exception),
                                str(caught.exception))
        with self.assertRaisesRegex(TypeError, "float32"):  # float64 names the dtype it takes
            hso.Engine(np.zeros(shape, np.float64))
        with self.assertRaisesRegex(TypeError, "byte order"):
            hso.Engine(np.zeros(shape, ">f4"))

    def test_voxel_type_disagreeing_with_the_dtype(self):
        vol = reference_volume()
        for voxel_type in ("uint16", "uint8", "float32"):
            with self.subTest(voxel_type=voxel_type), self.assertRaises(TypeError):
                hso.Engine(vol, voxel_type=voxel_type)
        with self.assertRaises(TypeError):  # the report's case: 40000 read as -25536
            hso.Engine(np.full((2, 2, 2), 40000, np.uint16), voxel_type="int16")
        with self.assertRaises(ValueError):  # not a voxel type at all (float32 is one now)
            hso.Engine(vol, voxel_type="float64")
        hso.Engine(vol, voxel_type="int16").close()  # agreeing is fine

    def test_shapes_that_do_not_fit(self):
        with self.assertRaises(ValueError):
            hso.Engine(np.zeros((4, 4), np.uint8))
        with self.assertRaises(ValueError):
            hso.Engine(np.zeros((2, 3, 4, 5), np.uint8))
        with self.assertRaises(ValueError):  # dims must be the shape reversed
            hso.Engine(np.zeros((2, 3, 4), np.uint8), dims=(2, 3, 4))
        hso.Engine(np.zeros((2, 3, 4), np.uint8), dims=(4, 3, 2)).close()
        with self.assertRaises(ValueError):
            hso.Engine(np.zeros(10, np.uint8), dims=(2, 2, 2))
        with self.assertRaises(hso.HsoError) as caught:
            hso.Engine(np.zeros((0, 4, 4), np.uint8))
        self.assertEqual(caught.exception.status, -4)  # HSO_ERROR_INVALID_DIMS

    def test_out_of_range_integers_are_refused_before_allocation(self):
        with hso.Engine(np.full((4, 4, 4), 200, np.uint8)) as e:
            e.set_transfer_function([1, 1, 1, 1, 1, 1, 1, 1], window=(0, 255))
            cases = [((2 ** 32 + 8, 1), {}, OverflowError, "width"), ((1, 2 ** 32 + 8), {}, OverflowError, "height"),
                     ((2 ** 64, 1), {}, OverflowError, "width"), ((-1, 1), {}, ValueError, "width"),
                     ((1, -1), {}, ValueError, "height"), ((16385, 1), {}, ValueError, "width"),
                     ((1, 16385), {}, ValueError, "height"), ((2.0, 1), {}, TypeError, "width"),
                     ((True, 1), {}, TypeError, "width"), (("8", 1), {}, TypeError, "width"),
                     ((1, 1), {"max_samples": 2 ** 64}, OverflowError, "max_samples"),
                     ((1, 1), {"max_samples": -1}, ValueError, "max_samples"),
                     ((1, 1), {"max_samples": 1.5}, TypeError, "max_samples")]
            for args, kwargs, error, name in cases:
                with self.subTest(args=args, kwargs=kwargs):
                    tracemalloc.start()
                    try:
                        with self.assertRaises(error) as caught:
                            e.render(*args, **kwargs)
                        peak = tracemalloc.get_traced_memory()[1]
                    finally:
                        tracemalloc.stop()
                    self.assertLess(peak, 1 << 20)  # NumPy's buffers are traced: none was made
                    self.assertIn(name, str(caught.exception))
            self.assertEqual(e.render(16384, 1).shape, (1, 16384, 4))  # the largest allowed
        vol = np.zeros((2, 2, 2), np.uint8)
        for kwargs, error in [({"workers": 2 ** 32 + 2}, OverflowError), ({"workers": -1}, ValueError),
                              ({"octree_levels": 2 ** 32 + 1}, OverflowError), ({"workers": 2.0}, TypeError),
                              ({"octree_levels": -1}, ValueError)]:
            with self.subTest(**kwargs), self.assertRaises(error) as caught:
                hso.Engine(vol, **kwargs)
            self.assertIn(next(iter(kwargs)), str(caught.exception))
        for dims in [(2 ** 32 + 2, 2, 2), (2, -1, 2), (2, 2, 2 ** 64)]:
            with self.subTest(dims=dims), self.assertRaises((OverflowError, ValueError)) as caught:
                hso.Engine(b"\0" * 8, dims, "uint8")
            self.assertIn("dims", str(caught.exception))
        with self.assertRaises(hso.HsoError) as caught:  # in uint32_t, past HSO_MAX_WORKERS
            hso.Engine(vol, workers=9)
        self.assertEqual(caught.exception.status, -2)  # HSO_ERROR_INVALID_ARGUMENT

    def test_non_finite_floats_are_refused_by_the_library(self):
        with self.assertRaises(hso.HsoError) as caught:
            hso.Engine(np.zeros((2, 2, 2), np.uint8), spacing=(1.0, float("nan"), 1.0))
        self.assertEqual(caught.exception.status, -5)  # HSO_ERROR_INVALID_SPACING
        with self.assertRaises(hso.HsoError):  # 1e300 is inf as a float: refused, not clamped
            hso.Engine(np.zeros((2, 2, 2), np.uint8), spacing=(1.0, 1e300, 1.0))
        with self.assertRaises(ValueError):
            hso.Engine(np.zeros((2, 2, 2), np.uint8), spacing=(1.0, 1.0))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    unittest.main(argv=sys.argv[:1], verbosity=2)
