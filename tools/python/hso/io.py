"""The tools' side of hso for Python, through libhso_io.so (tools/include/hso/hso_io.h): the
volume readers of hso-render (raw, gzip, NRRD, MetaImage, NIfTI-1, slice stacks, DICOM), its
transfer-function presets and files, and its orbit camera.

    import hso
    volume = hso.read_volume("../shared/data/engine_256x256x128_uint8.raw.gz")
    with hso.Engine(volume.voxels, volume.dims, volume.voxel_type, volume.spacing,
                    direction=volume.direction, origin=volume.origin) as engine:
        info = engine.info()
        rgba, window = hso.transfer_function("engine", (info["value_min"], info["value_max"]))
        engine.set_transfer_function(rgba, window)
        image = engine.render(256, 256, camera=hso.orbit_camera(volume, azimuth=30))

Failures raise IoError with the message hso-render would print."""

import ctypes
import os

from . import _ffi_io

VOXEL_TYPES = {1: "uint8", 2: "uint16", 3: "int16", 4: "float32"}  # hso_voxel_type -> name
VOXEL_ENUMS = {name: value for value, name in VOXEL_TYPES.items()}


class IoError(RuntimeError):
    """A call into libhso_io failed. `status` is the hso_io_status code, `message` the tools'
    message (what hso-render prints after "hso-render: ")."""

    def __init__(self, status, message):
        self.status = status
        self.message = message
        super().__init__(message)


def _numpy():
    try:
        import numpy
        return numpy
    except ImportError:
        return None


def _check(lib, status, error):
    if status != 0:
        message = error.value.decode(errors="replace") or lib.hso_io_status_string(status).decode()
        raise IoError(status, message)


def _path_bytes(path):
    return os.fsencode(path)


def _strings(pointer, count):
    return [pointer[i].decode(errors="replace") for i in range(count)]


class Volume:
    """A volume as hso-render reads it. voxels: a NumPy array shaped (z, y, x) of the voxel type
    when NumPy is importable, else a bytearray (x fastest, native byte order); both are writable
    and aligned, so Engine(volume.voxels, ...) uses them in place. dims: (x, y, z); spacing:
    (x, y, z); voxel_type: "uint8", "uint16", "int16" or "float32"; notes: what the reader changed or
    ignored; name: the dataset name (it picks presets and the camera's up); format: the reader;
    path: the file; direction (3 rows of 3) and origin: where the file puts the volume in patient
    LPS (hso.h, ORIENTATION; the identity and 0 when it says nothing, oriented False), for
    Engine(..., direction=volume.direction, origin=volume.origin)."""

    def __init__(self, voxels, dims, spacing, voxel_type, notes, name, format, path,
                 direction=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), origin=(0.0, 0.0, 0.0),
                 oriented=False):
        self.voxels, self.dims, self.spacing, self.voxel_type = voxels, dims, spacing, voxel_type
        self.notes, self.name, self.format, self.path = notes, name, format, path
        self.direction, self.origin, self.oriented = direction, origin, oriented

    def __repr__(self):
        return (f"Volume(name={self.name!r}, format={self.format!r}, dims={self.dims}, spacing={self.spacing}, "
                f"voxel_type={self.voxel_type!r}, notes={len(self.notes)})")


def read_volume(path, dims=None, voxel_type=None, spacing=None, series=None, library=None):
    """Reads the volume at path with hso-render's readers and checks: raw, NRRD, MetaImage,
    NIfTI-1, slice stacks and DICOM (a folder, searched with its subfolders, or one file). dims,
    voxel_type and spacing are hso-render's --dims, --type and --spacing (for raw files whose
    name does not give NAME_XxYxZ_TYPE, or to override the file); series its --series (which
    DICOM series of a folder holding several: its number in the list the error gives, or its
    SeriesInstanceUID). The voxels are copied once into memory Python owns; the library's copy
    is freed before returning."""
    lib = _ffi_io.load_library(library)
    options = _ffi_io.ReadOptions()
    if series is not None:
        options.series = str(series).encode()
    if dims is not None:
        options.dims[:] = [int(d) for d in dims]
    if voxel_type is not None:
        if voxel_type not in VOXEL_ENUMS:
            raise ValueError(f"voxel_type must be one of {', '.join(VOXEL_ENUMS)}, not {voxel_type!r}")
        options.type = VOXEL_ENUMS[voxel_type]
    if spacing is not None:
        options.spacing[:] = [float(s) for s in spacing]
    error = ctypes.create_string_buffer(_ffi_io.ERROR_SIZE)
    handle = ctypes.POINTER(_ffi_io.Volume)()
    _check(lib, lib.hso_io_read_volume(_path_bytes(path), ctypes.byref(options), ctypes.byref(handle), error,
                                       len(error)), error)
    try:
        v = handle.contents
        voxel_type_name = VOXEL_TYPES[v.type]
        dims = tuple(v.dims)
        np = _numpy()
        if np is not None:
            voxels = np.empty((dims[2], dims[1], dims[0]), dtype=np.dtype(voxel_type_name))
            ctypes.memmove(voxels.ctypes.data, v.voxels, v.size_bytes)
        else:
            voxels = bytearray(v.size_bytes)
            if v.size_bytes:
                ctypes.memmove((ctypes.c_char * len(voxels)).from_buffer(voxels), v.voxels, v.size_bytes)
        direction = tuple(tuple(float(v.direction[3 * r + c]) for c in range(3)) for r in range(3))
        return Volume(voxels, dims, tuple(float(s) for s in v.spacing), voxel_type_name,
                      _strings(v.notes, v.note_count), v.name.decode(errors="replace"),
                      v.format.decode(), v.path.decode(errors="replace"), direction,
                      tuple(float(o) for o in v.origin), bool(v.oriented))
    finally:
        lib.hso_io_volume_free(handle)


def presets(library=None, suits=False):
    """hso-render --list-presets: a list of (name, description), or with suits=True of (name,
    description, what data it is for: "CT in HU (int16)", "any uint8 scan", ...)."""
    lib = _ffi_io.load_library(library)
    return [(lib.hso_io_preset_name(i).decode(), lib.hso_io_preset_description(i).decode()) +
            ((lib.hso_io_preset_suits(i).decode(),) if suits else ())
            for i in range(lib.hso_io_preset_count())]


def default_transfer_function(volume, opaque=False):
    """The preset hso-render picks for this volume without --tf: the dataset's translucent (or,
    with opaque, isosurface-like) preset for the datasets of ../shared/data, else "ramp"."""
    lib = _ffi_io.load_library()
    # Only the name decides; a Volume struct carrying it is enough.
    v = _ffi_io.Volume()
    v.name = str(getattr(volume, "name", "")).encode()
    return lib.hso_io_default_transfer_function(ctypes.byref(v), 1 if opaque else 0).decode()


MODES = {"composite": 1, "mip": 2, "minip": 3}  # hso_mode


def transfer_function(name_or_path=None, value_range=None, notes=None, library=None, *, window=None, level=None,
                      colormap=None, mode="composite", opaque=False, dataset=None):
    """Bakes a preset or a transfer-function file as hso-render does and returns (rgba, window)
    for Engine.set_transfer_function(rgba, window). value_range: (lo, hi), the voxels' values
    (Engine.info()'s value_min and value_max), to which the table is fitted; None spans the
    control points. rgba is a float32 NumPy array of 4 values per entry when NumPy is
    importable, else a list of floats. notes: a list to extend with what fitting changed.

    The keywords are hso-render's other transfer-function options, and need value_range:
    window and level (--window W --level L: a colormap spans L - W/2 .. L + W/2, a preset's or
    file's control points are moved onto it), colormap (--colormap: "grey", "bone", "hot",
    "viridis", "inferno", "magma", "plasma"), mode ("composite", "mip", "minip": a projection
    without name_or_path is a grey colormap), opaque (--opaque) and dataset (a volume's name:
    its preset when name_or_path is None). So transfer_function(None, value_range,
    dataset=volume.name) is hso-render's default for that volume."""
    lib = _ffi_io.load_library(library)
    error = ctypes.create_string_buffer(_ffi_io.ERROR_SIZE)
    handle = ctypes.POINTER(_ffi_io.TransferTable)()
    scene = name_or_path is None or window is not None or level is not None or colormap is not None or \
        mode != "composite" or opaque or dataset is not None
    if scene:
        if value_range is None:
            raise ValueError("window, level, colormap, mode, opaque, dataset and a missing name need value_range")
        if (window is None) != (level is None):
            raise ValueError("window and level go together (hso-render --window W --level L)")
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, not {mode!r}")
        request = _ffi_io.TransferRequest()
        request.tf = None if name_or_path is None else _path_bytes(name_or_path)
        request.opaque = 1 if opaque else 0
        request.colormap = None if colormap is None else str(colormap).encode()
        request.window, request.level = (0.0, 0.0) if window is None else (float(window), float(level))
        request.mode = MODES[mode]
        request.dataset_name = None if dataset is None else str(dataset).encode()
        status = lib.hso_io_scene_transfer_function(ctypes.byref(request), float(value_range[0]),
                                                    float(value_range[1]), ctypes.byref(handle), error, len(error))
    else:
        lo, hi = (float("nan"), float("nan")) if value_range is None else (float(value_range[0]),
                                                                           float(value_range[1]))
        status = lib.hso_io_transfer_function(_path_bytes(name_or_path), lo, hi, ctypes.byref(handle), error,
                                              len(error))
    _check(lib, status, error)
    try:
        t = handle.contents
        count = t.desc.entry_count * 4
        np = _numpy()
        if np is not None:
            rgba = np.ctypeslib.as_array(t.desc.rgba, shape=(count,)).copy()
        else:
            rgba = t.desc.rgba[:count]
        if notes is not None:
            notes.extend(_strings(t.notes, t.note_count))
        return rgba, (float(t.desc.window_lo), float(t.desc.window_hi))
    finally:
        lib.hso_io_transfer_table_free(handle)


def orbit_camera(volume, azimuth=0.0, elevation=20.0, distance=1.5, fov=30.0, ortho=False, view=None, up=None,
                 library=None):
    """hso-render's camera (--azimuth, --elevation, --distance in bounding-box diagonals, --fov,
    --ortho, --view anterior|posterior|left|right|superior|inferior, --up (x, y, z)) for volume
    (anything with dims, spacing and optionally direction and origin, where the camera turns about
    the centre of its box in the world; name, for the datasets of ../shared/data, which get the
    orbit that shows them upright unless view or up is given or the volume is oriented), as the
    camera dict Engine.render(camera=...) takes. hso-render uses elevation 0 with a view: pass it."""
    lib = _ffi_io.load_library(library)
    dims = (ctypes.c_uint32 * 3)(*[int(d) for d in volume.dims])
    spacing = (ctypes.c_float * 3)(*[float(s) for s in getattr(volume, "spacing", (1.0, 1.0, 1.0))])
    # A volume whose file gave no orientation (oriented False) is placed as the C side places
    # one without: that is when a dataset of ../shared/data gets its upright orbit.
    placed = getattr(volume, "oriented", True)
    direction = getattr(volume, "direction", None) if placed else None
    origin = getattr(volume, "origin", None) if placed else None
    direction = None if direction is None else (ctypes.c_float * 9)(*[float(d) for row in direction for d in row])
    origin = None if origin is None else (ctypes.c_float * 3)(*[float(o) for o in origin])
    up = None if up is None else (ctypes.c_float * 3)(*[float(u) for u in up])
    name = getattr(volume, "name", None)
    camera = _ffi_io.Camera()
    error = ctypes.create_string_buffer(_ffi_io.ERROR_SIZE)
    _check(lib, lib.hso_io_view_camera(dims, spacing, direction, origin, name.encode() if name else None,
                                       view.encode() if view else None, up, float(azimuth), float(elevation),
                                       float(distance), float(fov), 1 if ortho else 0, ctypes.byref(camera),
                                       error, len(error)), error)
    return {
        "projection": "orthographic" if camera.projection == 2 else "perspective",
        "position": tuple(camera.position),
        "target": tuple(camera.target),
        "up": tuple(camera.up),
        "fov_y_degrees": camera.fov_y_degrees,
        "view_height": camera.view_height,
    }
