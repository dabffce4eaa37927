"""ctypes mirror of tools/include/hso/hso_io.h and the loading of libhso_io.so.

Kept apart from _ffi.py (the engine's mirror) so each library's declarations live with its
loader; the structs of hso.h that hso_io.h embeds come from _ffi.py. The
tests compare every struct's size with the C compiler's (tests/python/io_reference.c), so a
header change not made here fails loudly instead of corrupting memory."""

import ctypes
import glob
import os

from ._ffi import Camera, Image, RenderDesc, TransferFunctionDesc  # the hso.h structs hso_io.h uses

c_enum = ctypes.c_int32
ERROR_SIZE = 1024  # HSO_IO_ERROR_SIZE


class ReadOptions(ctypes.Structure):
    _fields_ = [
        ("dims", ctypes.c_uint32 * 3),
        ("type", c_enum),
        ("spacing", ctypes.c_float * 3),
        ("series", ctypes.c_char_p),
    ]


class Volume(ctypes.Structure):
    _fields_ = [
        ("path", ctypes.c_char_p),
        ("name", ctypes.c_char_p),
        ("format", ctypes.c_char_p),
        ("type", c_enum),
        ("dims", ctypes.c_uint32 * 3),
        ("spacing", ctypes.c_float * 3),
        ("voxels", ctypes.c_void_p),
        ("size_bytes", ctypes.c_size_t),
        ("note_count", ctypes.c_uint32),
        ("notes", ctypes.POINTER(ctypes.c_char_p)),
        ("direction", ctypes.c_float * 9),
        ("origin", ctypes.c_float * 3),
        ("oriented", ctypes.c_int),
        ("internal", ctypes.c_void_p),
    ]


class TransferRequest(ctypes.Structure):
    _fields_ = [
        ("tf", ctypes.c_char_p),
        ("opaque", ctypes.c_int),
        ("colormap", ctypes.c_char_p),
        ("window", ctypes.c_double),
        ("level", ctypes.c_double),
        ("mode", c_enum),
        ("dataset_name", ctypes.c_char_p),
    ]


class TransferTable(ctypes.Structure):
    _fields_ = [
        ("desc", TransferFunctionDesc),
        ("note_count", ctypes.c_uint32),
        ("notes", ctypes.POINTER(ctypes.c_char_p)),
        ("internal", ctypes.c_void_p),
    ]


# void (*progress)(uint32_t done, uint32_t total, void *user)
BrickProgress = ctypes.CFUNCTYPE(None, ctypes.c_uint32, ctypes.c_uint32, ctypes.c_void_p)


class BrickOptions(ctypes.Structure):
    _fields_ = [
        ("max_memory", ctypes.c_uint64),
        ("bricks", ctypes.c_uint32),
        ("cut_by_work", ctypes.c_int),
        ("temp_dir", ctypes.c_char_p),
        ("worker_count", ctypes.c_uint32),
        ("simd", c_enum),
        ("progress", BrickProgress),
        ("user", ctypes.c_void_p),
    ]


class BrickReport(ctypes.Structure):
    _fields_ = [
        ("brick_count", ctypes.c_uint32),
        ("samples", ctypes.c_uint64),
        ("lattice_points", ctypes.c_uint64),
        ("least_brick_samples", ctypes.c_uint64),
        ("most_brick_samples", ctypes.c_uint64),
        ("work_balance", ctypes.c_double),
        ("largest_brick_bytes", ctypes.c_uint64),
        ("peak_resident_bytes", ctypes.c_uint64),
        ("decoded_copy_bytes", ctypes.c_uint64),
        ("milliseconds", ctypes.c_double),
    ]


# The struct names of hso_io.h (and the hso.h ones it embeds), for the size check.
STRUCTS = {
    "hso_io_read_options": ReadOptions,
    "hso_io_volume": Volume,
    "hso_io_transfer_table": TransferTable,
    "hso_io_transfer_request": TransferRequest,
    "hso_transfer_function_desc": TransferFunctionDesc,
    "hso_camera": Camera,
    "hso_io_brick_options": BrickOptions,
    "hso_io_brick_report": BrickReport,
}

_library = None


def _declare(lib):
    P = ctypes.POINTER
    lib.hso_io_status_string.argtypes = [c_enum]
    lib.hso_io_status_string.restype = ctypes.c_char_p
    lib.hso_io_version.argtypes = []
    lib.hso_io_version.restype = ctypes.c_uint32
    lib.hso_io_read_volume.argtypes = [ctypes.c_char_p, P(ReadOptions), P(P(Volume)), ctypes.c_char_p,
                                       ctypes.c_size_t]
    lib.hso_io_read_volume.restype = c_enum
    lib.hso_io_volume_free.argtypes = [P(Volume)]
    lib.hso_io_volume_free.restype = None
    lib.hso_io_preset_count.argtypes = []
    lib.hso_io_preset_count.restype = ctypes.c_uint32
    lib.hso_io_preset_name.argtypes = [ctypes.c_uint32]
    lib.hso_io_preset_name.restype = ctypes.c_char_p
    lib.hso_io_preset_description.argtypes = [ctypes.c_uint32]
    lib.hso_io_preset_description.restype = ctypes.c_char_p
    lib.hso_io_preset_suits.argtypes = [ctypes.c_uint32]
    lib.hso_io_preset_suits.restype = ctypes.c_char_p
    lib.hso_io_default_transfer_function.argtypes = [P(Volume), ctypes.c_int]
    lib.hso_io_default_transfer_function.restype = ctypes.c_char_p
    lib.hso_io_transfer_function.argtypes = [ctypes.c_char_p, ctypes.c_double, ctypes.c_double,
                                             P(P(TransferTable)), ctypes.c_char_p, ctypes.c_size_t]
    lib.hso_io_transfer_function.restype = c_enum
    lib.hso_io_scene_transfer_function.argtypes = [P(TransferRequest), ctypes.c_double, ctypes.c_double,
                                                   P(P(TransferTable)), ctypes.c_char_p, ctypes.c_size_t]
    lib.hso_io_scene_transfer_function.restype = c_enum
    lib.hso_io_transfer_table_free.argtypes = [P(TransferTable)]
    lib.hso_io_transfer_table_free.restype = None
    lib.hso_io_orbit_camera.argtypes = [P(ctypes.c_uint32), P(ctypes.c_float), ctypes.c_char_p, ctypes.c_double,
                                        ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_int, P(Camera),
                                        ctypes.c_char_p, ctypes.c_size_t]
    lib.hso_io_orbit_camera.restype = c_enum
    lib.hso_io_view_camera.argtypes = [P(ctypes.c_uint32), P(ctypes.c_float), P(ctypes.c_float), P(ctypes.c_float),
                                       ctypes.c_char_p, ctypes.c_char_p, P(ctypes.c_float), ctypes.c_double,
                                       ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_int, P(Camera),
                                       ctypes.c_char_p, ctypes.c_size_t]
    lib.hso_io_view_camera.restype = c_enum
    lib.hso_io_read_volume_info.argtypes = [ctypes.c_char_p, P(ReadOptions), P(P(Volume)), ctypes.c_char_p,
                                            ctypes.c_size_t]
    lib.hso_io_read_volume_info.restype = c_enum
    lib.hso_io_render_bricks.argtypes = [ctypes.c_char_p, P(ReadOptions), ctypes.c_char_p, P(RenderDesc),
                                         P(BrickOptions), P(Image), P(BrickReport), ctypes.c_char_p, ctypes.c_size_t]
    lib.hso_io_render_bricks.restype = c_enum
    return lib


def _package_candidates():
    # A wheel puts libhso_io.so (and the libhso.so it needs) beside these files.
    here = os.path.dirname(os.path.abspath(__file__))
    return sorted(glob.glob(os.path.join(here, "libhso_io.so*")), key=len)


def load_library(path=None):
    """Loads libhso_io.so once: from `path`, else the package directory, else $HSO_IO_LIBRARY,
    else the loader's search path."""
    global _library
    if _library is not None and path is None:
        return _library
    candidates = [path] if path else []
    if not path:
        candidates += _package_candidates()
        if os.environ.get("HSO_IO_LIBRARY"):
            candidates.append(os.environ["HSO_IO_LIBRARY"])
        candidates += ["libhso_io.so", "libhso_io.so.0.3"]
    # libhso_io.so needs libhso.so (DT_NEEDED libhso.so.0.3): load the engine's library first, so
    # the loader matches that name against the copy already loaded (a wheel holds it as
    # libhso.so only; see _ffi.package_library). Without it, RUNPATH and the search path decide.
    try:
        from . import _ffi
        _ffi.load_library()
    except OSError:
        pass
    errors = []
    for candidate in candidates:
        try:
            _library = _declare(ctypes.CDLL(candidate))
            return _library
        except OSError as error:
            errors.append(f"{candidate}: {error}")
    raise OSError("cannot load libhso_io.so (build target hso_io_shared with -DHSO_BUILD_SHARED=ON and set "
                  "HSO_IO_LIBRARY): " + "; ".join(errors))
