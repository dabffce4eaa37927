"""The picture hso.render returns: a NumPy array (height, width, 4) of uint8 RGBA that shows
itself in Jupyter (_repr_png_) and saves as PNG (save), without PIL. Without NumPy it is a
bytearray of the same bytes with width, height and shape. The pixels are the engine's
premultiplied RGBA; with hso-render's opaque background they are plain RGB with alpha 255."""

import os
import struct
import tempfile
import zlib


def encode_png(rgba, width, height):
    """PNG bytes of width x height RGBA8 pixels (8-bit, colour type 6, no interlace): every row
    filtered with None, the whole stream deflated at level 6."""
    row = 4 * width
    data = bytes(rgba)
    if len(data) != row * height:
        raise ValueError(f"{len(data)} bytes are not {width} x {height} RGBA8 pixels")
    raw = b"".join(b"\0" + data[y * row:(y + 1) * row] for y in range(height))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def write_file(path, data):
    """Writes data to path whole or not at all, as the tools write images: into a temporary file
    beside it, renamed into place."""
    path = os.fspath(path)
    directory = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


class _Picture:
    """What both kinds of picture share: PNG for notebooks and files."""

    def _rgba_bytes(self):
        raise NotImplementedError

    def _repr_png_(self):
        # A slice or a changed array that is no longer RGBA8 shows as an array, not a picture.
        if len(self.shape) != 3 or self.shape[2] != 4 or getattr(self, "dtype", "uint8") != "uint8":
            return None
        return encode_png(self._rgba_bytes(), self.width, self.height)

    def save(self, path):
        """Writes the picture to path as PNG (the name must end in .png)."""
        if not os.fspath(path).lower().endswith(".png"):
            raise ValueError(f"{path}: save writes PNG; name the file .png")
        png = self._repr_png_()
        if png is None:
            raise ValueError(f"a {self.shape} array is not an RGBA8 picture")
        write_file(path, png)


try:
    import numpy as _np
except ImportError:
    _np = None

if _np is not None:
    class Image(_Picture, _np.ndarray):
        """A rendered picture: an (height, width, 4) uint8 NumPy array of RGBA."""

        @property
        def width(self):
            return self.shape[1]

        @property
        def height(self):
            return self.shape[0]

        def _rgba_bytes(self):
            return _np.ascontiguousarray(self, dtype=_np.uint8).tobytes()

        def __array_wrap__(self, array, context=None, return_scalar=False):
            # Arithmetic on a picture gives a plain array (it may no longer be RGBA8).
            return _np.asarray(array)


class BytesImage(_Picture, bytearray):
    """A rendered picture without NumPy: the RGBA8 bytes, rows top to bottom."""

    def __init__(self, data, width, height):
        super().__init__(data)
        self.width, self.height = width, height
        self.shape = (height, width, 4)

    def _rgba_bytes(self):
        return bytes(self)


def picture(pixels, width, height):
    """The Image for an engine's RGBA8 render: pixels are the (height, width, 4) array (viewed,
    not copied) or, without NumPy, the bytearray."""
    if isinstance(pixels, (bytes, bytearray)):
        return BytesImage(pixels, width, height)
    return pixels.view(Image)
