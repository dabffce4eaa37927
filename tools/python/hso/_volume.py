"""How a Python object becomes an hso_volume_desc: a NumPy array (dims, voxel type and strides
taken from the array) or a plain buffer with explicit dims and voxel type. Every integer is
checked against its C type here, before ctypes sees it: ctypes truncates silently."""

import ctypes
import operator
import sys

VOXEL_TYPES = {"uint8": (1, 1), "uint16": (2, 2), "int16": (3, 2), "float32": (4, 4)}  # name -> (enum, bytes)
MAX_DIM = 65535          # HSO_MAX_DIM
MAX_IMAGE_DIM = 16384    # HSO_MAX_IMAGE_DIM


def c_uint(value, bits, name, maximum=None):
    """`value` as a Python int that fits uintBITS_t (and is at most `maximum`), else TypeError
    (not an integer: 2.5 would be truncated), ValueError (negative or above `maximum`) or
    OverflowError (past the C type), each naming the parameter."""
    if isinstance(value, bool):
        raise TypeError(f"{name} must be an integer, not a bool")
    try:
        number = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer, not {type(value).__name__}") from None
    if number < 0:
        raise ValueError(f"{name} must not be negative, not {number}")
    if number >= 1 << bits:
        raise OverflowError(f"{name} must be below 2**{bits} (uint{bits}_t), not {number}")
    if maximum is not None and number > maximum:
        raise ValueError(f"{name} must be at most {maximum}, not {number}")
    return number


def _voxel_type(name):
    if name not in VOXEL_TYPES:
        raise ValueError(f"voxel_type must be one of {', '.join(VOXEL_TYPES)}, not {name!r}")
    return name


def _dtype_voxel_type(dtype):
    """The hso voxel type of a NumPy dtype, or TypeError naming the dtype."""
    name = None
    if dtype.fields is None and dtype.kind in "ui" and dtype.itemsize in (1, 2):
        name = f"{'uint' if dtype.kind == 'u' else 'int'}{8 * dtype.itemsize}"
    elif dtype.fields is None and dtype.kind == "f" and dtype.itemsize == 4:
        name = "float32"
    if name is not None:
        if name in VOXEL_TYPES:
            if not dtype.isnative:
                raise TypeError(f"voxels of dtype {dtype.str} are not in this machine's byte order;"
                                f" pass array.astype('{dtype.newbyteorder('=').str}')")
            return name
    why = " (float voxels are float32: pass array.astype(numpy.float32))" if dtype.kind == "f" else ""
    raise TypeError(f"voxels of dtype {dtype} ({dtype.str}) cannot be rendered{why};"
                    f" the engine takes {', '.join(VOXEL_TYPES)}")


class Volume:
    """What hso_volume_desc needs, plus `keep`: the object owning the memory at `address`, held
    as long as the engine (the library reads the voxels in place, never copies them)."""

    def __init__(self, keep, address, voxel_type, dims, row_stride, slice_stride):
        self.keep, self.address, self.voxel_type = keep, address, voxel_type
        self.dims, self.row_stride, self.slice_stride = dims, row_stride, slice_stride
        self.type_enum, self.voxel_bytes = VOXEL_TYPES[voxel_type]


def volume(voxels, dims, voxel_type):
    np = sys.modules.get("numpy")  # an ndarray means NumPy is imported already
    if np is not None and isinstance(voxels, np.ndarray):
        return _from_numpy(np, voxels, dims, voxel_type)
    return _from_buffer(voxels, dims, "uint8" if voxel_type is None else voxel_type)


def _checked_dims(dims):
    dims = tuple(dims)
    if len(dims) != 3:
        raise ValueError("dims must hold three numbers")
    return tuple(c_uint(d, 32, f"dims[{a}]") for a, d in enumerate(dims))


def _from_numpy(np, array, dims, voxel_type):
    name = _dtype_voxel_type(array.dtype)
    if voxel_type is not None and _voxel_type(voxel_type) != name:
        raise TypeError(f"voxel_type {voxel_type!r} disagrees with the array's dtype {array.dtype}"
                        " (leave voxel_type out: it comes from the array)")
    if array.ndim == 1 and dims is not None:
        # A flat array with explicit dims, as the buffer path takes it.
        d = _checked_dims(dims)
        if min(d) > 0 and array.size != d[0] * d[1] * d[2]:
            raise ValueError(f"voxels hold {array.size} values, but dims {d} need {d[0] * d[1] * d[2]}")
        array = np.ascontiguousarray(array).reshape(d[::-1])
    elif array.ndim != 3:
        raise ValueError(f"voxels must be a 3-D array indexed [z, y, x], not {array.ndim}-D")
    d = tuple(reversed(array.shape))
    if dims is not None and _checked_dims(dims) != d:
        raise ValueError(f"dims {tuple(dims)} disagree with the array's shape {array.shape}"
                         f" (indexed [z, y, x], so dims are {d})")
    d = _checked_dims(d)
    strides = _strides(array, d)
    if strides is None:
        # Not expressible as x-contiguous rows and slices with non-negative strides (a transposed
        # view, reversed axes, a broadcast axis, a misaligned buffer): one C-order copy, which
        # NumPy aligns (ascontiguousarray would return a misaligned C-order array as it is).
        array = np.array(array, order="C")
        strides = _strides(array, d)
    return Volume(array, array.ctypes.data, name, d, *strides)


def _strides(array, dims):
    """(row_stride, slice_stride) in bytes if the library can read `array` in place, else None.
    Mirrors engine_desc.cpp: x contiguous, voxels aligned, strides multiples of the voxel size,
    rows inside a slice not overlapping. The stride of an axis of length 1 is never used, so
    NumPy may give it any value; it is replaced by the tight one."""
    size = array.itemsize
    if min(dims) == 0:
        return 0, 0  # the library refuses the dims (HSO_ERROR_INVALID_DIMS) before looking
    sz, sy, sx = array.strides
    tight_row = dims[0] * size
    row = sy if dims[1] > 1 else tight_row
    slice_ = sz if dims[2] > 1 else row * dims[1]
    if dims[0] > 1 and sx != size:
        return None
    if array.ctypes.data % size or row < tight_row or row % size:
        return None
    if slice_ < row * (dims[1] - 1) + tight_row or slice_ % size:
        return None
    return row, slice_


def _from_buffer(voxels, dims, voxel_type):
    _, voxel_bytes = VOXEL_TYPES[_voxel_type(voxel_type)]
    if dims is None:
        raise TypeError("dims are needed for a buffer that is not a NumPy array")
    d = _checked_dims(dims)
    view = memoryview(voxels)
    if not view.c_contiguous:
        raise ValueError("voxels must be a C-contiguous buffer")
    view = view.cast("B")
    expected = d[0] * d[1] * d[2] * voxel_bytes
    if min(d) > 0 and view.nbytes != expected:
        raise ValueError(f"voxels hold {view.nbytes} bytes, but {d} {voxel_type} needs {expected}")
    keep = _buffer_pointer(view, voxel_bytes)
    return Volume(keep, ctypes.addressof(keep), voxel_type, d, 0, 0)


def _buffer_pointer(view, voxel_bytes):
    """A writable, aligned buffer is used in place; a read-only or misaligned one is copied."""
    n = max(view.nbytes, 1)
    if not view.readonly:
        array = (ctypes.c_char * n).from_buffer(view) if view.nbytes else (ctypes.c_char * 1)()
        if ctypes.addressof(array) % voxel_bytes == 0:
            return array
    copy = (ctypes.c_char * n)()  # ctypes arrays are malloc-aligned
    ctypes.memmove(copy, bytes(view), view.nbytes)
    return copy
