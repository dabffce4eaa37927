"""hso.render: one call from a volume to a picture, with hso-render's defaults and options, so a
notebook shows what `hso-render FILE` writes (the same voxels, transfer function, camera and
settings, so the same pixels).

    import hso
    hso.render("../shared/data/bonsai_256x256x256_uint8.raw.gz")        # shows itself in Jupyter
    hso.render(nib.load("ct.nii.gz"), view="anterior", preset="ct-bone", shade=True).save("ct.png")
    hso.render(array, spacing=(1, 1, 2), mode="mip", colormap="hot")    # an array indexed [z, y, x]

Every option after mode is a keyword: hso-render's option of the same name (--azimuth, --window,
--colormap, ...; preset is --tf, size is --size (width, height), threads is --threads)."""

import os
from types import SimpleNamespace

from . import _image_object, io
from .engine import Engine
from .picture import picture


def _volume_of(source, spacing, series):
    """The volume a source names, as read_volume's Volume: a path (any format hso-render reads),
    a Volume, an image object (.affine, .dataobj) or an array indexed [z, y, x]."""
    if isinstance(source, io.Volume):
        return source
    if isinstance(source, (str, bytes, os.PathLike)):
        return io.read_volume(source, spacing=spacing, series=series)
    if spacing is not None and _image_object.is_image_object(source):
        raise ValueError("an image object gives its own spacing (its affine); pass no spacing")
    if _image_object.is_image_object(source):
        taken = _image_object.from_image(source)
        voxels = taken["voxels"]
        return io.Volume(voxels, tuple(reversed(voxels.shape)), taken["spacing"], voxels.dtype.name, taken["notes"],
                         taken["name"], "image object", "", taken["direction"], taken["origin"], taken["oriented"])
    shape = getattr(source, "shape", None)
    if shape is None or len(shape) != 3:
        raise TypeError("source must be a path, an hso.Volume, an image object (.affine and .dataobj) or a 3-D "
                        "array indexed [z, y, x]")
    dtype = getattr(source, "dtype", None)
    return io.Volume(source, tuple(reversed(shape)), tuple(spacing or (1.0, 1.0, 1.0)),
                     dtype.name if dtype is not None else None, [], "", "array", "")


def render(source, view=None, size=(512, 512), preset=None, mode="composite", *, opaque=False, colormap=None,
           window=None, level=None, shade=False, azimuth=0.0, elevation=None, distance=1.5, fov=30.0, ortho=False,
           up=None, step=0.5, termination=0.99, background=(0.0, 0.0, 0.0, 1.0), jitter=True, accelerator="default",
           leap="exact", preintegrate=False, clip_planes=(), crop=None, threads=2, max_samples=10 ** 11,
           spacing=None, series=None, max_memory=None, bricks=0, cut="voxels", temp_dir=None):
    """Renders source and returns the picture: an (height, width, 4) uint8 NumPy array of RGBA
    (hso.picture.Image) that shows itself in Jupyter and has save(path) (PNG); its notes are what
    the reader and the transfer function changed, as hso-render prints them.

    source: a path (raw, NRRD, MetaImage, NIfTI, DICOM folder or file, slice stack), an
    hso.Volume, an image object with .affine and .dataobj (a nibabel image) or a 3-D array
    indexed [z, y, x] (spacing= places it, x first). view: hso-render's --view (anterior,
    posterior, left, right, superior, inferior; elevation then defaults to 0, else 20). size:
    (width, height). preset: --tf, a preset or a transfer-function file; None is hso-render's
    choice (the dataset's preset; a grey colormap for mode "mip" and "minip", or with window or
    colormap). mode: "composite", "mip" or "minip". The keywords: --opaque, --colormap,
    --window/--level, --shade, --azimuth, --elevation, --distance, --fov, --ortho, --up (x, y,
    z), --step, --termination, --background (r, g, b, a), jitter (False: --no-jitter), --accel
    (accelerator), --leap, --preintegrate, --clip (clip_planes: up to six (nx, ny, nz, d)),
    --crop (x0, x1, y0, y1, z0, z1), --threads, --max-samples, --spacing and --series (for a
    path).

    max_memory ("8GiB", "512MiB" or bytes), bricks (a count), cut ("voxels" or "work") and
    temp_dir are hso-render --max-memory, --bricks, --cut and --temp-dir: a volume file larger
    than memory is read, rendered and freed brick by brick (hso.bricks.render_bricks, docs/LARGE.md),
    each brick ending a ray on its own opacity at termination 1 (pass termination=1.0 to the
    whole render to compare); the scene's preset, camera and rendering keywords apply, while
    mode, opaque, colormap, window, level, preintegrate, clip_planes, crop and series are
    refused. The picture's report is the brick report (brick_count, work_balance,
    peak_resident_bytes, ...)."""
    if max_memory is not None or bricks:
        return _render_in_bricks(source, size, preset, view, azimuth, elevation, distance, fov, ortho, up, spacing,
                                 refused={"mode": mode != "composite", "opaque": opaque, "colormap": colormap is not None,
                                          "window": window is not None, "level": level is not None,
                                          "preintegrate": preintegrate, "clip_planes": bool(clip_planes),
                                          "crop": crop is not None, "series": series is not None},
                                 max_memory=max_memory, bricks=bricks, cut=cut, temp_dir=temp_dir, step=step,
                                 termination=termination, shading="phong" if shade else "none",
                                 background=background, jitter=jitter, accelerator=accelerator, threads=threads)
    if mode != "composite" and (shade or preintegrate):
        raise ValueError(f"mode {mode!r} takes neither shade nor preintegrate (a projection has no lighting and no "
                         "segments), as hso-render refuses them")
    width, height = size
    volume = _volume_of(source, spacing, series)
    with Engine(volume.voxels, volume.dims, volume.voxel_type, volume.spacing, workers=threads,
                distance_map=accelerator == "distance-map", preintegration=preintegrate,
                direction=volume.direction if volume.oriented else None,
                origin=volume.origin if volume.oriented else None) as engine:
        info = engine.info()
        notes = list(volume.notes)
        rgba, tf_window = io.transfer_function(preset, (info["value_min"], info["value_max"]), notes=notes,
                                               window=window, level=level, colormap=colormap, mode=mode,
                                               opaque=opaque, dataset=volume.name)
        engine.set_transfer_function(rgba, tf_window)
        shape = SimpleNamespace(dims=volume.dims, spacing=volume.spacing, direction=volume.direction,
                                origin=volume.origin, oriented=volume.oriented, name=volume.name)
        camera = io.orbit_camera(shape, azimuth, (0.0 if view else 20.0) if elevation is None else elevation,
                                 distance, fov, ortho, view=view, up=up)
        pixels = engine.render(width, height, "rgba8", camera=camera, step=step, termination=termination,
                               background=background, shading="phong" if shade else "none", accelerator=accelerator,
                               leap=leap, jitter=jitter, max_samples=max_samples, preintegrate=preintegrate,
                               mode=mode, clip_planes=clip_planes, crop=crop)
    image = picture(pixels, width, height)
    image.notes = notes
    return image


def _render_in_bricks(source, size, preset, view, azimuth, elevation, distance, fov, ortho, up, spacing, refused,
                      **scene):
    """hso.render's max_memory / bricks path: the camera hso.render makes, from the file's header
    alone, then hso.bricks.render_bricks."""
    from . import bricks  # libhso_io's brick renderer, loaded only when asked for

    if not isinstance(source, (str, bytes, os.PathLike)):
        raise TypeError("max_memory and bricks render a volume file brick by brick: source must be a path")
    named = [name for name, given in refused.items() if given]
    if named:
        raise ValueError(f"{', '.join(named)} cannot be used with max_memory or bricks (the brick renderer "
                         "takes a preset or a transfer-function file and composites)")
    info = bricks.read_volume_info(source, spacing=spacing)
    camera = io.orbit_camera(info, azimuth, (0.0 if view else 20.0) if elevation is None else elevation, distance,
                             fov, ortho, view=view, up=up)
    pixels, report = bricks.render_bricks(source, size=size, tf=preset, camera=camera, spacing=spacing, **scene)
    image = picture(pixels, size[0], size[1])
    image.notes = list(info.notes)
    image.report = report
    return image
