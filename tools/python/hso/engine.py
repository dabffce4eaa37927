"""The Python face of hso: an Engine over a volume held in a NumPy array or a Python buffer,
rendering into arrays it allocates. Errors from the library raise HsoError carrying hso_status_string."""

import ctypes
import threading

from . import _ffi, _geometry, _image_object, _volume

VOXEL_TYPES = _volume.VOXEL_TYPES                                   # name -> (enum, bytes)
FORMATS = {"rgba8": (1, 4), "rgba32f": (2, 16)}                      # name -> (enum, bytes per pixel)
# "default" is the header's 0: the engine picks (see hso.h), so the binding follows its choice.
SHADING = {"default": 0, "none": 1, "phong": 2}
ACCELERATORS = {"default": 0, "none": 1, "octree": 2, "half-skewed": 3, "distance-map": 4}
LEAPS = {"default": 0, "template": 1, "exact": 2}
RESUMES = {"default": 0, "top": 1, "stay": 2, "up-one": 3, "climb": 4}
PROJECTIONS = {"perspective": 1, "orthographic": 2}
MODES = {"default": 0, "composite": 1, "mip": 2, "minip": 3}
MAX_CLIP_PLANES = 6
SIMD_LEVELS = {"auto": 0, "scalar": 1, "avx2": 2, "avx512": 3}


class HsoError(RuntimeError):
    """A call into libhso failed. `status` is the hso_status code, `message` its string."""

    def __init__(self, what, status):
        self.status = status
        self.message = _ffi.load_library().hso_status_string(status).decode()
        super().__init__(f"{what}: {self.message} (status {status})")


def _check(status, what):
    if status != 0:
        raise HsoError(what, status)


def _pick(table, value, what):
    if value not in table:
        raise ValueError(f"{what} must be one of {', '.join(table)}, not {value!r}")
    return table[value]


def _numpy():
    try:
        import numpy
        return numpy
    except ImportError:
        return None


def _ijk_as_zyx(voxels):
    """An array indexed [i, j, k] (nibabel's order) as the [z, y, x] view the engine takes."""
    np = _numpy()
    if np is None or not isinstance(voxels, np.ndarray) or voxels.ndim != 3:
        raise ValueError("affine= takes a 3-D NumPy array indexed [i, j, k] (nibabel's order)")
    return voxels.T


def version():
    """The library's version as (major, minor, patch)."""
    v = _ffi.load_library().hso_version()
    return (v // 10000, v // 100 % 100, v % 100)


def status_string(status):
    return _ffi.load_library().hso_status_string(status).decode()


class Engine:
    """One hso engine over a volume the library reads in place (it must not change while the
    engine lives; the engine keeps a reference to it).

    NumPy first: `voxels` is a 3-D array indexed [z, y, x] (x fastest in C order), so dims are
    its shape reversed: Engine(np.zeros((128, 256, 256), np.uint8)) is 256 x 256 x 128. The
    voxel type is the dtype: uint8, uint16, int16 or float32, in native byte order (big-endian,
    float64, float16, bool, object and other dtypes raise TypeError; a voxel_type that disagrees
    with the dtype too). float32 may hold NaN and infinities (hso.h, FLOAT VOXELS). Its strides become the library's row and slice strides, so a padded or sliced view
    is read in place; an array whose x axis is not contiguous (a transposed view, a Fortran-
    order array), reversed axes (negative strides) or misaligned data is copied once to C
    order. A flat 1-D array with dims is taken as the buffer path takes it.

    Without NumPy: any C-contiguous buffer (bytes, bytearray, memoryview, array.array) with
    dims (x, y, z) and voxel_type (default uint8), x fastest, native byte order. A writable,
    aligned buffer is used in place; a read-only or misaligned one is copied once.

    spacing, direction and origin place the volume in the world (hso.h, ORIENTATION):
    direction is 3 rows of 3 numbers whose column a is the world direction of index axis a
    (None = identity; hso.io volumes carry the file's), origin the world position of voxel 0.
    Cameras and clip planes are then world space. Engine.from_volume(hso.read_volume(path))
    takes all of them from the file.

    affine: instead of spacing, direction and origin, nibabel's 4 x 4 voxel-to-world matrix
    (RAS+ millimetres) for an array in nibabel's order, indexed [i, j, k] (x first, as
    img.get_fdata() and np.asanyarray(img.dataobj) give it): the array is read in that order
    (a Fortran-order [i, j, k] array is a C-order [k, j, i] one, read in place) and placed as
    hso-render places the NIfTI file that affine came from (RAS turned to LPS). An image object
    with .affine and .dataobj (a nibabel image; duck-typed, hso does not need nibabel) may be
    passed as voxels: its samples become the voxels hso-render's NIfTI reader makes of the file
    (scl_slope and scl_inter applied when exact, integers as uint8, uint16 or int16, floats as
    float32) and its affine places them.

    Integers are checked against their C types before ctypes sees them (dims, workers,
    octree_levels, render's width and height: uint32_t, the image sizes also at most
    HSO_MAX_IMAGE_DIM; max_samples: uint64_t): TypeError, ValueError or OverflowError naming the
    parameter, never truncation. Floats the library needs finite (spacing, step, camera, ...)
    it checks itself: NaN or a value beyond float's range raises HsoError.

    Threads: an engine may be shared between threads. Its calls are serialised (a call waits for
    the one running on the same engine; the library itself would refuse the overlap with
    HSO_ERROR_BUSY). cancel() stops the render in progress from any thread; close() cancels it
    too, waits for it to return and only then frees the engine's memory, so it never hangs
    behind a long render and never frees memory a render is using."""

    def __init__(self, voxels, dims=None, voxel_type=None, spacing=None, workers=2,
                 octree_levels=0, distance_map=False, simd="auto", preintegration=False, library=None,
                 direction=None, origin=None, affine=None):
        self._lib = _ffi.load_library(library)
        self._engine = None
        self._lock = threading.Lock()      # held for every call into the library
        self._cancel = ctypes.c_uint32(0)  # hso_render_desc.cancel of every render
        self._closing = False
        self.notes = []                    # what taking an image object changed (its value scaling)
        placed = affine is not None or _image_object.is_image_object(voxels)
        if placed and (spacing is not None or direction is not None or origin is not None):
            raise ValueError("an affine (or an image object's) gives the spacing, direction and origin; "
                             "pass either it or them")
        if _image_object.is_image_object(voxels):
            if affine is not None:
                raise ValueError("an image object carries its own affine; pass it alone")
            taken = _image_object.from_image(voxels)
            voxels, spacing, direction, origin = taken["voxels"], taken["spacing"], taken["direction"], taken["origin"]
            self.notes = taken["notes"]
        elif affine is not None:
            spacing, direction, origin = _geometry.affine_placement(affine)
            voxels = _ijk_as_zyx(voxels)
        spacing = (1.0, 1.0, 1.0) if spacing is None else spacing
        origin = (0.0, 0.0, 0.0) if origin is None else origin
        volume = _volume.volume(voxels, dims, voxel_type)
        self._voxels = volume.keep         # the library reads it in place until close()

        desc = _ffi.EngineDesc()
        desc.volume.voxels = volume.address
        desc.volume.type = volume.type_enum
        desc.volume.dims[:] = volume.dims
        spacing = [float(s) for s in spacing]  # the library refuses what is not finite and > 0
        if len(spacing) != 3:
            raise ValueError("spacing must hold three numbers")
        desc.volume.spacing[:] = spacing
        desc.volume.row_stride, desc.volume.slice_stride = volume.row_stride, volume.slice_stride
        # ORIENTATION in hso.h: 3 x 3 row-major, column a the world direction of index axis a.
        direction = [0.0] * 9 if direction is None else [float(d) for row in direction for d in row]
        origin = [float(o) for o in origin]
        if len(direction) != 9 or len(origin) != 3:
            raise ValueError("direction must be 3 rows of 3 numbers and origin three numbers")
        desc.volume.direction[:] = direction
        desc.volume.origin[:] = origin
        desc.worker_count = _volume.c_uint(workers, 32, "workers")
        desc.octree_levels = _volume.c_uint(octree_levels, 32, "octree_levels")
        desc.build_distance_map = 1 if distance_map else 0
        desc.simd = _pick(SIMD_LEVELS, simd, "simd")
        desc.preintegration = 1 if preintegration else 0
        req = _ffi.MemoryRequirements()
        _check(self._lib.hso_engine_memory_requirements(ctypes.byref(desc), ctypes.byref(req)),
               "hso_engine_memory_requirements")
        self.requirements = {name: getattr(req, name) for name, _ in req._fields_}
        # The engine lives in memory we own: over-allocate and align by hand.
        self._block = (ctypes.c_char * (req.size + req.alignment))()
        start = ctypes.addressof(self._block)
        aligned = (start + req.alignment - 1) // req.alignment * req.alignment
        handle = ctypes.c_void_p()
        _check(self._lib.hso_engine_create(ctypes.byref(desc), ctypes.c_void_p(aligned), req.size,
                                           ctypes.byref(handle)), "hso_engine_create")
        self._engine = handle.value
        self.dims, self.voxel_type = volume.dims, volume.voxel_type

    @classmethod
    def from_volume(cls, volume, **options):
        """An engine over a volume hso.read_volume gave, placed where its file says (voxels, dims,
        voxel type, spacing, direction and origin); options are the constructor's others
        (workers, octree_levels, distance_map, simd, preintegration, library)."""
        return cls(volume.voxels, volume.dims, volume.voxel_type, volume.spacing, direction=volume.direction,
                   origin=volume.origin, **options)

    def cancel(self):
        """Stops the render in progress on another thread, if any: it raises HsoError with
        status -20 (HSO_ERROR_CANCELLED). Renders started afterwards run normally."""
        self._set_cancel(1)

    def _set_cancel(self, value):
        # The engine reads the flag with an atomic load; a 4-byte aligned store is atomic on
        # every platform the library supports.
        self._cancel.value = value

    def close(self):
        """Cancels a render in progress, waits for it to return, joins the worker thread and
        frees the engine's memory. Safe to call twice, and from any thread."""
        self._closing = True
        self._set_cancel(1)
        with self._lock:
            if self._engine is not None:
                self._lib.hso_engine_destroy(ctypes.c_void_p(self._engine))
                self._engine = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def _handle(self):
        if self._engine is None:
            raise ValueError("the engine is closed")
        return ctypes.c_void_p(self._engine)

    def set_transfer_function(self, rgba, window=None, labels=False):
        """rgba: a flat sequence (or float32 buffer) of entry_count * 4 values in [0, 1]
        (colour not premultiplied, alpha per reference voxel); window: (lo, hi) in voxel units.
        labels=True: a label table (hso_transfer_function_desc.labels): entry v colours the
        voxels whose value is exactly v, nearest voxel, never blended; window is ignored."""
        if window is None and not labels:
            raise ValueError("a scalar transfer function needs window=(lo, hi)")
        window = (0.0, 0.0) if window is None else window
        values = list(memoryview(rgba).cast("B").cast("f")) if isinstance(rgba, (bytes, bytearray, memoryview)) \
            else [float(v) for v in (rgba.ravel() if hasattr(rgba, "ravel") else rgba)]
        if len(values) % 4:
            raise ValueError("rgba must hold four values per entry")
        table = (ctypes.c_float * max(len(values), 1))(*values)
        tf = _ffi.TransferFunctionDesc(table, len(values) // 4, float(window[0]), float(window[1]),
                                       1 if labels else 0)
        with self._lock:
            _check(self._lib.hso_engine_set_transfer_function(self._handle(), ctypes.byref(tf)),
                   "hso_engine_set_transfer_function")

    def render(self, width, height, pixel_format="rgba8", camera=None, step=0.0, termination=0.0,
               background=(0.0, 0.0, 0.0, 0.0), shading="default", accelerator="default", leap="default",
               resume="default", jitter=False, output="auto", stats=None, max_samples=0,
               preintegrate=False, mode="default", clip_planes=(), crop=None):
        """Renders one image and returns it: a NumPy array of shape (height, width, 4) when
        NumPy is importable and output is "auto" or "numpy", else a bytearray of premultiplied
        RGBA (uint8, or float32 for "rgba32f"). camera: None for the default camera, or a dict
        with position, target, up, fov_y_degrees, view_height, projection. step, termination,
        shading, accelerator, leap and resume left at their defaults mean the header's 0 (the
        engine's default). jitter: offset each pixel's lattice start by a fixed fraction of a
        step (hso_render_desc.jitter). stats: a dict to fill with the render counters.
        max_samples: 0 for no limit, else a render that needs more samples raises HsoError with
        status -21 (HSO_ERROR_WORK_LIMIT). preintegrate: classify the segments between samples
        (hso_render_desc.preintegrate; the engine must be made with preintegration=True).
        mode: "composite", "mip" or "minip" (hso_render_desc.mode). clip_planes: up to six
        (nx, ny, nz, d), each keeping world points with nx*x + ny*y + nz*z + d >= 0. crop: None,
        or (x0, x1, y0, y1, z0, z1), the first and last voxel kept per axis."""
        format_enum, pixel_bytes = _pick(FORMATS, pixel_format, "pixel_format")
        # Checked before anything is allocated: ctypes would truncate 2**32 + 8 to 8 after
        # NumPy had allocated (2**32 + 8) x 1 pixels. 0 passes: the library refuses it.
        width = _volume.c_uint(width, 32, "width", _volume.MAX_IMAGE_DIM)
        height = _volume.c_uint(height, 32, "height", _volume.MAX_IMAGE_DIM)
        max_samples = _volume.c_uint(max_samples, 64, "max_samples")
        if output not in ("auto", "numpy", "bytearray"):
            raise ValueError("output must be auto, numpy or bytearray")
        np = _numpy() if output != "bytearray" else None
        if output == "numpy" and np is None:
            raise ImportError("output='numpy' needs NumPy")
        if np is not None:
            pixels = np.zeros((height, width, 4), dtype=np.uint8 if format_enum == 1 else np.float32)
            address = pixels.ctypes.data
        else:
            pixels = bytearray(max(width * height * pixel_bytes, 1))
            address = ctypes.addressof((ctypes.c_char * len(pixels)).from_buffer(pixels))
        rd = _ffi.RenderDesc()
        if camera:
            rd.camera.projection = _pick(PROJECTIONS, camera.get("projection", "perspective"), "projection")
            for key in ("position", "target", "up"):
                getattr(rd.camera, key)[:] = [float(v) for v in camera.get(key, (0.0, 0.0, 0.0))]
            rd.camera.fov_y_degrees = float(camera.get("fov_y_degrees", 0.0))
            rd.camera.view_height = float(camera.get("view_height", 0.0))
        rd.step, rd.termination_opacity = float(step), float(termination)
        rd.background[:] = [float(v) for v in background]
        rd.shading = _pick(SHADING, shading, "shading")
        rd.accelerator = _pick(ACCELERATORS, accelerator, "accelerator")
        rd.leap = _pick(LEAPS, leap, "leap")
        rd.resume = _pick(RESUMES, resume, "resume")
        rd.jitter = 1 if jitter else 0
        rd.preintegrate = 1 if preintegrate else 0
        rd.mode = _pick(MODES, mode, "mode")
        planes = [tuple(float(v) for v in p) for p in clip_planes]
        if len(planes) > MAX_CLIP_PLANES or any(len(p) != 4 for p in planes):
            raise ValueError(f"clip_planes must be at most {MAX_CLIP_PLANES} (nx, ny, nz, d) tuples")
        rd.clip_plane_count = len(planes)
        for i, p in enumerate(planes):
            rd.clip_planes[i][:] = p
        if crop is not None:
            box = [_volume.c_uint(v, 32, "crop") for v in crop]
            if len(box) != 6:
                raise ValueError("crop must be (x0, x1, y0, y1, z0, z1)")
            rd.crop = 1
            rd.crop_box[:] = box
        rd.max_samples = max_samples
        rd.cancel = ctypes.pointer(self._cancel)
        image = _ffi.Image(address, width, height, 0, format_enum)
        counters = _ffi.RenderStats()
        with self._lock:
            handle = self._handle()
            # Clear an earlier cancel, then look again: a close() that set the flag before the
            # clear has set _closing first, so it is never lost.
            self._set_cancel(0)
            if self._closing:
                raise ValueError("the engine is closed")
            status = self._lib.hso_render(handle, ctypes.byref(rd), ctypes.byref(image), ctypes.byref(counters))
        _check(status, "hso_render")
        if stats is not None:
            stats.update({name: getattr(counters, name) for name, _ in counters._fields_})
        return pixels

    def info(self):
        """hso_engine_get_info as a dict."""
        out = _ffi.EngineInfo()
        with self._lock:
            _check(self._lib.hso_engine_get_info(self._handle(), ctypes.byref(out)), "hso_engine_get_info")
        result = {name: getattr(out, name) for name, _ in out._fields_}
        result["dims"] = tuple(out.dims)
        return result
