"""hso for Python: the volume ray caster through ctypes, no compiled extension.

    import hso
    hso.render("ct.nii.gz", view="anterior", preset="ct-bone", shade=True)  # a picture (Jupyter shows it)
    hso.render(nib.load("ct.nii.gz")).save("ct.png")    # a nibabel image, placed by its affine

    import numpy as np
    voxels = np.zeros((64, 64, 64), np.uint8)   # indexed [z, y, x]; dims are the shape reversed
    voxels[16:48, 16:48, 16:48] = 200
    with hso.Engine(voxels, spacing=(1.0, 1.0, 1.0)) as engine:
        engine.set_transfer_function([0, 0, 0, 0,  1, 1, 1, 0.05], window=(20, 255))
        rgba = engine.render(256, 256)          # (256, 256, 4) uint8; a bytearray without NumPy

Without NumPy, pass a buffer with dims=(x, y, z) and voxel_type. The library is libhso.so:
`pip install ./tools/python` puts it inside this package; otherwise point HSO_LIBRARY at one
built with -DHSO_BUILD_SHARED=ON, or put it on the loader's path."""

from ._ffi import load_library
from .engine import Engine, HsoError, status_string, version
# The tools' readers, presets and camera (libhso_io.so; see hso.io). Loaded on first use only.
from .io import IoError, Volume, default_transfer_function, orbit_camera, presets, read_volume, transfer_function
from .render import render

__all__ = ["Engine", "HsoError", "load_library", "status_string", "version"]
__all__ += ["IoError", "Volume", "default_transfer_function", "orbit_camera", "presets", "read_volume",
            "transfer_function", "render"]
