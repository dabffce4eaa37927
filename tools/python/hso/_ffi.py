"""ctypes mirror of engine/include/hso/hso.h and the loading of libhso.so.

Every struct below copies a struct of hso.h field for field; the tests compare their sizes with
the C compiler's, so a change to the header that is not made here fails loudly instead of
corrupting memory. Enums are 32-bit (the header pins them with *_FORCE_32)."""

import ctypes
import os

c_enum = ctypes.c_int32


class VolumeDesc(ctypes.Structure):
    _fields_ = [
        ("voxels", ctypes.c_void_p),
        ("type", c_enum),
        ("dims", ctypes.c_uint32 * 3),
        ("spacing", ctypes.c_float * 3),
        ("row_stride", ctypes.c_size_t),
        ("slice_stride", ctypes.c_size_t),
        ("direction", ctypes.c_float * 9),
        ("origin", ctypes.c_float * 3),
        ("global_dims", ctypes.c_uint32 * 3),
        ("brick_offset", ctypes.c_uint32 * 3),
        ("owned_first", ctypes.c_uint32 * 3),
        ("owned_end", ctypes.c_uint32 * 3),
    ]


class EngineDesc(ctypes.Structure):
    _fields_ = [
        ("volume", VolumeDesc),
        ("worker_count", ctypes.c_uint32),
        ("octree_levels", ctypes.c_uint32),
        ("build_distance_map", ctypes.c_uint32),
        ("simd", c_enum),
        ("preintegration", ctypes.c_uint32),
    ]


class MemoryRequirements(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in (
        "size", "alignment", "octree_bytes", "half_skewed_bytes", "template_bytes",
        "transfer_function_bytes", "distance_map_bytes", "scratch_bytes")]


class TransferFunctionDesc(ctypes.Structure):
    _fields_ = [
        ("rgba", ctypes.POINTER(ctypes.c_float)),
        ("entry_count", ctypes.c_uint32),
        ("window_lo", ctypes.c_float),
        ("window_hi", ctypes.c_float),
        ("labels", ctypes.c_uint32),
    ]


class Camera(ctypes.Structure):
    _fields_ = [
        ("projection", c_enum),
        ("position", ctypes.c_float * 3),
        ("target", ctypes.c_float * 3),
        ("up", ctypes.c_float * 3),
        ("fov_y_degrees", ctypes.c_float),
        ("view_height", ctypes.c_float),
    ]


class RenderDesc(ctypes.Structure):
    _fields_ = [
        ("camera", Camera),
        ("step", ctypes.c_float),
        ("termination_opacity", ctypes.c_float),
        ("background", ctypes.c_float * 4),
        ("shading", c_enum),
        ("accelerator", c_enum),
        ("leap", c_enum),
        ("resume", c_enum),
        ("jitter", ctypes.c_uint32),
        ("cancel", ctypes.POINTER(ctypes.c_uint32)),
        ("max_samples", ctypes.c_uint64),
        ("preintegrate", ctypes.c_uint32),
        ("mode", c_enum),
        ("clip_plane_count", ctypes.c_uint32),
        ("clip_planes", (ctypes.c_float * 4) * 6),
        ("crop", ctypes.c_uint32),
        ("crop_box", ctypes.c_uint32 * 6),
    ]


class Image(ctypes.Structure):
    _fields_ = [
        ("pixels", ctypes.c_void_p),
        ("width", ctypes.c_uint32),
        ("height", ctypes.c_uint32),
        ("row_stride", ctypes.c_size_t),
        ("format", c_enum),
    ]


class RenderStats(ctypes.Structure):
    _fields_ = [(name, ctypes.c_uint64) for name in (
        "rays", "rays_hit", "lattice_points", "samples", "node_visits", "level_shifts_down",
        "level_shifts_up", "leaps", "skipped", "runs", "terminated", "nanoseconds")]


class EngineInfo(ctypes.Structure):
    _fields_ = [
        ("dims", ctypes.c_uint32 * 3),
        ("worker_count", ctypes.c_uint32),
        ("octree_levels", ctypes.c_uint32),
        ("value_min", ctypes.c_float),
        ("value_max", ctypes.c_float),
        ("octree_nodes", ctypes.c_uint64),
        ("half_skewed_nodes", ctypes.c_uint64),
        ("memory_size", ctypes.c_size_t),
        ("octree_build_ns", ctypes.c_uint64),
        ("half_skewed_build_ns", ctypes.c_uint64),
        ("transfer_function_ns", ctypes.c_uint64),
        ("distance_map_ns", ctypes.c_uint64),
        ("simd", c_enum),
        ("simd_lanes", ctypes.c_uint32),
    ]


# The struct names of hso.h, for the size check against the C compiler.
STRUCTS = {
    "hso_volume_desc": VolumeDesc,
    "hso_engine_desc": EngineDesc,
    "hso_memory_requirements": MemoryRequirements,
    "hso_transfer_function_desc": TransferFunctionDesc,
    "hso_camera": Camera,
    "hso_render_desc": RenderDesc,
    "hso_image": Image,
    "hso_render_stats": RenderStats,
    "hso_engine_info": EngineInfo,
}

_library = None


def _declare(lib):
    P = ctypes.POINTER
    lib.hso_status_string.argtypes = [c_enum]
    lib.hso_status_string.restype = ctypes.c_char_p
    lib.hso_version.argtypes = []
    lib.hso_version.restype = ctypes.c_uint32
    lib.hso_engine_memory_requirements.argtypes = [P(EngineDesc), P(MemoryRequirements)]
    lib.hso_engine_memory_requirements.restype = c_enum
    lib.hso_engine_create.argtypes = [P(EngineDesc), ctypes.c_void_p, ctypes.c_size_t, P(ctypes.c_void_p)]
    lib.hso_engine_create.restype = c_enum
    lib.hso_engine_destroy.argtypes = [ctypes.c_void_p]
    lib.hso_engine_destroy.restype = None
    lib.hso_engine_set_transfer_function.argtypes = [ctypes.c_void_p, P(TransferFunctionDesc)]
    lib.hso_engine_set_transfer_function.restype = c_enum
    lib.hso_render.argtypes = [ctypes.c_void_p, P(RenderDesc), P(Image), P(RenderStats)]
    lib.hso_render.restype = c_enum
    lib.hso_engine_get_info.argtypes = [ctypes.c_void_p, P(EngineInfo)]
    lib.hso_engine_get_info.restype = c_enum
    return lib


def package_library(name):
    """The path of `name` (e.g. "libhso_io.so") inside this package, or None if it is not there.

    A bundled library that links libhso.so (DT_NEEDED libhso.so.0.3, RUNPATH $ORIGIN) must be
    loaded after load_library(): the package holds libhso.so under that name only (a wheel
    cannot hold the symlink), and the loader then matches libhso.so.0.3 against the SONAME of
    the copy already loaded, so both use the same one."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), name)
    return path if os.path.exists(path) else None


def load_library(path=None):
    """Loads libhso.so once: from `path`, else the copy inside this package (what
    `pip install ./tools/python` puts there), else $HSO_LIBRARY (a build tree), else the
    loader's search path (an installed library)."""
    global _library
    if _library is not None and path is None:
        return _library
    candidates = [path] if path else []
    if not path:
        if package_library("libhso.so"):
            candidates.append(package_library("libhso.so"))
        if os.environ.get("HSO_LIBRARY"):
            candidates.append(os.environ["HSO_LIBRARY"])
    candidates += ["libhso.so", "libhso.so.0.3"]
    errors = []
    for candidate in candidates:
        try:
            _library = _declare(ctypes.CDLL(candidate))
            return _library
        except OSError as error:
            errors.append(f"{candidate}: {error}")
    raise OSError("cannot load libhso.so (pip install ./tools/python, or build with -DHSO_BUILD_SHARED=ON"
                  " and set HSO_LIBRARY): " + "; ".join(errors))
