"""Image objects in nibabel's shape, duck-typed (hso does not depend on nibabel): anything with
`.affine` (4 x 4, RAS+, over the indices [i, j, k]) and `.dataobj` (an array indexed [i, j, k],
or nibabel's ArrayProxy with get_unscaled(), slope and inter). Their samples become the voxel
types hso-render's readers give the same file (tools/common/core/sample_type.cpp): scaling
applied when every scaled value is exact, integers held as uint8, uint16 or int16, floats as
float32; and their affine the placement the NIfTI reader gives it."""

import os

from ._geometry import affine_placement

# hso-render's NIfTI datatypes (tools/common/zlib/nifti_reader.cpp).
_INTEGER_KINDS = {("u", 1), ("i", 1), ("u", 2), ("i", 2), ("u", 4), ("i", 4)}
_FLOAT32_MAX = 3.4028234663852886e38


def is_image_object(source):
    return hasattr(source, "affine") and hasattr(source, "dataobj")


def _stem(path):
    """The file name without its directory and volume extension, as the tools name a volume."""
    name = os.path.basename(path)
    for ext in (".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd", ".nii", ".hdr", ".img.gz", ".img"):
        if name.lower().endswith(ext) and len(name) > len(ext):
            return name[:-len(ext)]
    return name


def _scaling(dataobj):
    """(stored samples, slope, intercept): an ArrayProxy's unscaled data and its scaling, else the
    array as it is."""
    import numpy as np
    if hasattr(dataobj, "get_unscaled"):
        slope = float(getattr(dataobj, "slope", 1.0))
        inter = float(getattr(dataobj, "inter", 0.0))
        return np.asanyarray(dataobj.get_unscaled()), slope, inter
    return np.asanyarray(dataobj), 1.0, 0.0


def _held(np, stored, slope, inter):
    """The engine's voxels for the stored samples scaled by slope and intercept; ValueError(why)
    when the values cannot be held exactly, TypeError for a dtype the readers refuse."""
    kind, size = stored.dtype.kind, stored.dtype.itemsize
    identity = slope == 1.0 and inter == 0.0
    values = stored.astype(np.float64)
    if not identity:
        values = slope * values + inter
    if kind == "f" and size in (4, 8):
        finite = values[np.isfinite(values)]
        if finite.size and np.abs(finite).max() > _FLOAT32_MAX:
            raise ValueError("a value is beyond the float32 range")
        return values.astype(np.float32)
    if (kind, size) not in _INTEGER_KINDS:
        raise TypeError(f"samples of dtype {stored.dtype} cannot be rendered (hso-render reads 8-, 16- and 32-bit "
                        "integers, float32 and float64)")
    if values.size == 0:
        raise ValueError("the image holds no voxels")
    if not np.all(values == np.floor(values)):
        raise ValueError("a value is not a whole number")
    lo, hi = float(values.min()), float(values.max())
    if size == 1 and lo >= 0 and hi <= 255:
        return values.astype(np.uint8)
    if lo >= -32768 and hi <= 32767 and (lo < 0 or kind == "i" or not identity):
        return values.astype(np.int16)  # signed data stays signed, so a CT transfer function keeps its HU
    if lo >= 0 and hi <= 65535:
        return values.astype(np.uint16)
    raise ValueError(f"values span {lo:g} .. {hi:g}, beyond what 16 bits hold (integer data is held as uint8, "
                     "uint16 or int16)")


def _header_codes(image):
    """(sform_code, qform_code, zooms) from a NIfTI header, or None when the image has no such
    header (then its affine is taken as given)."""
    header = getattr(image, "header", None)
    try:
        return int(header["sform_code"]), int(header["qform_code"]), tuple(header.get_zooms())
    except (TypeError, KeyError, AttributeError, ValueError):
        return None


def from_image(image):
    """What Engine needs of an image object: a dict with voxels (NumPy, indexed [z, y, x]),
    spacing, direction, origin, oriented (the affine placed it), name (the file's, for presets)
    and notes."""
    try:
        import numpy as np
    except ImportError:
        raise ImportError("image objects (.affine, .dataobj) need NumPy") from None
    stored, slope, inter = _scaling(image.dataobj)
    if stored.ndim == 4 and stored.shape[3] == 1:
        stored = stored[..., 0]
    if stored.ndim != 3:
        raise ValueError(f"the image is {stored.ndim}-D {tuple(stored.shape)}; hso renders 3-D volumes")
    if not stored.dtype.isnative:
        stored = stored.astype(stored.dtype.newbyteorder("="))
    notes = []
    voxels = None
    if not (slope == 1.0 and inter == 0.0):
        try:
            voxels = _held(np, stored, slope, inter)
            notes.append(f"value scaling {slope:g} * stored + {inter:g} applied")
        except ValueError as why:
            notes.append(f"value scaling {slope:g} * stored + {inter:g} NOT applied ({why}); values are the stored ones")
    if voxels is None:
        try:
            voxels = _held(np, stored, 1.0, 0.0)
        except ValueError as why:
            raise ValueError(f"{stored.dtype} voxels cannot be rendered: {why}") from None
    codes = _header_codes(image)
    if codes is not None and codes[0] <= 0 and codes[1] <= 0:
        # Neither sform nor qform: the reader takes the index axes as they are (nibabel's
        # affine would be its own guess), with pixdim as the spacing.
        spacing = tuple(abs(float(z)) for z in codes[2][:3])
        direction, origin, oriented = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), (0.0, 0.0, 0.0), False
    else:
        spacing, direction, origin = affine_placement(image.affine, codes[2] if codes else None)
        oriented = True
    filename = image.get_filename() if callable(getattr(image, "get_filename", None)) else None
    return {"voxels": voxels.T, "spacing": spacing, "direction": direction, "origin": origin, "oriented": oriented,
            "name": _stem(filename) if filename else "", "notes": notes}
