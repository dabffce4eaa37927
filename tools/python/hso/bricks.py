"""Volumes larger than memory, from Python: hso-render --max-memory through libhso_io.so
(hso_io_render_bricks, tools/include/hso/hso_io.h). The volume file is read one brick at a
time, each brick rendered on the whole volume's lattice, composited front to back and freed, so
the process holds about `max_memory` plus the image, whatever the volume's size.

    import hso.bricks
    image, report = hso.bricks.render_bricks("scan.nii.gz", max_memory="8GiB", size=(1024, 1024),
                                             azimuth=30, shading="phong")
    print(report["brick_count"], report["work_balance"], report["peak_resident_bytes"])

read_volume_info(path) gives the volume without its voxels (dims, spacing, orientation, name),
for a camera (hso.orbit_camera) before anything large is read."""

import ctypes
import os
import re

from . import _ffi, _ffi_io, engine, io

_UNITS = {"": 1, "B": 1, "K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}


def parse_size(size):
    """Bytes from an int or a string as hso-render --max-memory takes it: "512MiB", "8GiB",
    "1.5G", "300000000" (K, M, G, T are powers of 1024, with or without "iB" or "B")."""
    if isinstance(size, int) and not isinstance(size, bool):
        if size <= 0:
            raise ValueError(f"a size must be positive, not {size}")
        return size
    m = re.fullmatch(r"\s*((?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(?:([KMGTkmgt])(?:i?[Bb])?|[Bb])?\s*", str(size))
    if not m:
        raise ValueError(f"{size!r} is not a size (e.g. 512MiB, 8GiB, 1.5G or a number of bytes)")
    value = int(float(m.group(1)) * _UNITS[(m.group(2) or "").upper()])
    if value <= 0:
        raise ValueError(f"{size!r} is not a positive size")
    return value


def _options(dims, voxel_type, spacing):
    options = _ffi_io.ReadOptions()
    if dims is not None:
        options.dims[:] = [int(d) for d in dims]
    if voxel_type is not None:
        if voxel_type not in io.VOXEL_ENUMS:
            raise ValueError(f"voxel_type must be one of {', '.join(io.VOXEL_ENUMS)}, not {voxel_type!r}")
        options.type = io.VOXEL_ENUMS[voxel_type]
    if spacing is not None:
        options.spacing[:] = [float(s) for s in spacing]
    return options


def read_volume_info(path, dims=None, voxel_type=None, spacing=None, library=None):
    """The volume at path without its voxels (hso_io_read_volume_info): an hso.Volume whose
    voxels are None. Only the files render_bricks reads (raw, NRRD, MetaImage, NIfTI-1 with
    voxels stored unscaled as uint8, uint16, int16 or float32); others raise IoError."""
    lib = _ffi_io.load_library(library)
    error = ctypes.create_string_buffer(_ffi_io.ERROR_SIZE)
    handle = ctypes.POINTER(_ffi_io.Volume)()
    io._check(lib, lib.hso_io_read_volume_info(os.fsencode(path), ctypes.byref(_options(dims, voxel_type, spacing)),
                                               ctypes.byref(handle), error, len(error)), error)
    try:
        v = handle.contents
        direction = tuple(tuple(float(v.direction[3 * r + c]) for c in range(3)) for r in range(3))
        return io.Volume(None, tuple(v.dims), tuple(float(s) for s in v.spacing), io.VOXEL_TYPES[v.type],
                         io._strings(v.notes, v.note_count), v.name.decode(errors="replace"), v.format.decode(),
                         v.path.decode(errors="replace"), direction, tuple(float(o) for o in v.origin),
                         bool(v.oriented))
    finally:
        lib.hso_io_volume_free(handle)


def render_bricks(path, max_memory=None, bricks=0, size=(512, 512), tf=None, camera=None, azimuth=0.0,
                  elevation=20.0, distance=1.5, fov=30.0, ortho=False, view=None, up=None, step=0.5,
                  termination=1.0, shading="none", background=(0.0, 0.0, 0.0, 1.0), jitter=True,
                  accelerator="default", cut="voxels", temp_dir=None, threads=2, simd="auto",
                  pixel_format="rgba8", progress=None, dims=None, voxel_type=None, spacing=None, library=None):
    """Renders the volume file at path brick by brick and returns (image, report).

    max_memory: the bytes the process may hold besides the image (int, or "512MiB", "8GiB"...),
    None for no limit; bricks: 0 for the fewest that fit max_memory, else exactly that many
    (one of the two is needed). cut: "voxels" (bricks of equal voxels, the fewest for a limit)
    or "work" (of equal expected samples). temp_dir: where a compressed file's decoded copy goes
    (None: $TMPDIR or /tmp). The scene is hso-render's: tf a preset or file (None: the dataset's
    preset, else "ramp"), camera a dict as hso.orbit_camera gives (None: hso.orbit_camera of the
    volume with azimuth, elevation, distance, fov, ortho, view and up), step, termination (1:
    each brick ends a ray on its own opacity, as hso-render --max-memory does), shading "none"
    or "phong", background (premultiplied RGBA), jitter, accelerator. pixel_format: "rgba8" or
    "rgba32f". progress: None or a function (done, total) called before the first brick and
    after each. The image is a NumPy array (height, width, 4) when NumPy is importable, else a
    bytearray; the report a dict (hso_io_brick_report: brick_count, samples, work_balance,
    peak_resident_bytes, decoded_copy_bytes, ...). Failures raise hso.IoError."""
    lib = _ffi_io.load_library(library)
    width, height = (int(size[0]), int(size[1]))
    if not (1 <= width <= 16384 and 1 <= height <= 16384):
        raise ValueError(f"size must be within 1 .. 16384 on each side, not {size!r}")
    format_enum, pixel_bytes = engine._pick(engine.FORMATS, pixel_format, "pixel_format")
    options = _options(dims, voxel_type, spacing)
    if camera is None:
        info = read_volume_info(path, dims, voxel_type, spacing, library)
        camera = io.orbit_camera(info, azimuth, elevation, distance, fov, ortho, view, up, library)
    rd = _ffi.RenderDesc()
    rd.camera.projection = engine._pick(engine.PROJECTIONS, camera.get("projection", "perspective"), "projection")
    for key in ("position", "target", "up"):
        getattr(rd.camera, key)[:] = [float(v) for v in camera.get(key, (0.0, 0.0, 0.0))]
    rd.camera.fov_y_degrees = float(camera.get("fov_y_degrees", 0.0))
    rd.camera.view_height = float(camera.get("view_height", 0.0))
    rd.step, rd.termination_opacity = float(step), float(termination)
    rd.background[:] = [float(v) for v in background]
    rd.shading = engine._pick(engine.SHADING, shading, "shading")
    rd.accelerator = engine._pick(engine.ACCELERATORS, accelerator, "accelerator")
    rd.jitter = 1 if jitter else 0
    brick_options = _ffi_io.BrickOptions()
    brick_options.max_memory = 0 if max_memory is None else parse_size(max_memory)
    brick_options.bricks = int(bricks)
    brick_options.cut_by_work = engine._pick({"voxels": 0, "work": 1}, cut, "cut")
    brick_options.temp_dir = None if temp_dir is None else os.fsencode(temp_dir)
    brick_options.worker_count = int(threads)
    brick_options.simd = engine._pick(engine.SIMD_LEVELS, simd, "simd")
    callback = _ffi_io.BrickProgress(lambda done, total, _user: progress(done, total)) if progress else None
    if callback:
        brick_options.progress = callback
    np = engine._numpy()
    if np is not None:
        pixels = np.zeros((height, width, 4), dtype=np.uint8 if format_enum == 1 else np.float32)
        address = pixels.ctypes.data
    else:
        pixels = bytearray(width * height * pixel_bytes)
        address = ctypes.addressof((ctypes.c_char * len(pixels)).from_buffer(pixels))
    image = _ffi.Image(address, width, height, 0, format_enum)
    report = _ffi_io.BrickReport()
    error = ctypes.create_string_buffer(_ffi_io.ERROR_SIZE)
    io._check(lib, lib.hso_io_render_bricks(os.fsencode(path), ctypes.byref(options),
                                            None if tf is None else os.fsencode(tf), ctypes.byref(rd),
                                            ctypes.byref(brick_options), ctypes.byref(image), ctypes.byref(report),
                                            error, len(error)), error)
    return pixels, {name: getattr(report, name) for name, _ in report._fields_}
