"""hso for Python: the volume ray caster through ctypes, no compiled extension.

    import hso
    with hso.Engine(voxel_bytes, dims=(64, 64, 64), voxel_type="uint8") as engine:
        engine.set_transfer_function([0, 0, 0, 0,  1, 1, 1, 0.05], window=(20, 255))
        rgba = engine.render(256, 256)          # NumPy array if NumPy is there, else bytearray

The library is libhso.so (configure with -DHSO_BUILD_SHARED=ON); point HSO_LIBRARY at it or put
it on the loader's path."""

from ._ffi import load_library
from .engine import Engine, HsoError, status_string, version
# The tools' readers, presets and camera (libhso_io.so; see hso.io). Loaded on first use only.
from .io import IoError, Volume, default_transfer_function, orbit_camera, presets, read_volume, transfer_function

__all__ = ["Engine", "HsoError", "load_library", "status_string", "version"]
__all__ += ["IoError", "Volume", "default_transfer_function", "orbit_camera", "presets", "read_volume",
            "transfer_function"]
