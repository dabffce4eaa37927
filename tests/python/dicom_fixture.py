"""Writes small DICOM CT series byte by byte (explicit VR little endian, no library), so the
Python tests can read DICOM through hso.read_volume without pydicom."""

import os
import struct

_LONG = ("OB", "OW", "SQ", "UN", "UT")


def _element(group, element, vr, value):
    if isinstance(value, str):
        value = value.encode()
    if len(value) % 2:
        value += b"\0" if vr in ("UI", "OB") else b" "
    if vr in _LONG:
        return struct.pack("<HH2sHI", group, element, vr.encode(), 0, len(value)) + value
    return struct.pack("<HH2sH", group, element, vr.encode(), len(value)) + value


def _us(value):
    return struct.pack("<H", value)


def write_slice(path, columns, rows, samples, position, slope="1", intercept="0", series="1.2.826.0.1.3680043.9.7777.500",
                instance="1.2.826.0.1.3680043.9.7777.501", spacing=(1.0, 1.0), orientation=(1, 0, 0, 0, 1, 0)):
    """One CT slice: `samples` are rows * columns signed 16-bit stored values, x fastest."""
    sop_class = "1.2.840.10008.5.1.4.1.1.2"
    meta = (_element(0x0002, 0x0001, "OB", b"\0\1") + _element(0x0002, 0x0002, "UI", sop_class) +
            _element(0x0002, 0x0003, "UI", instance) + _element(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1"))
    numbers = lambda values: "\\".join(f"{v:g}" for v in values)  # noqa: E731
    data = b"".join([
        _element(0x0008, 0x0016, "UI", sop_class), _element(0x0008, 0x0018, "UI", instance),
        _element(0x0008, 0x0060, "CS", "CT"), _element(0x0020, 0x000E, "UI", series),
        _element(0x0020, 0x0032, "DS", numbers(position)), _element(0x0020, 0x0037, "DS", numbers(orientation)),
        _element(0x0028, 0x0002, "US", _us(1)), _element(0x0028, 0x0004, "CS", "MONOCHROME2"),
        _element(0x0028, 0x0010, "US", _us(rows)), _element(0x0028, 0x0011, "US", _us(columns)),
        _element(0x0028, 0x0030, "DS", numbers((spacing[1], spacing[0]))),  # [between rows, between columns]
        _element(0x0028, 0x0100, "US", _us(16)), _element(0x0028, 0x0101, "US", _us(16)),
        _element(0x0028, 0x0102, "US", _us(15)), _element(0x0028, 0x0103, "US", _us(1)),
        _element(0x0028, 0x1052, "DS", intercept), _element(0x0028, 0x1053, "DS", slope),
        _element(0x7FE0, 0x0010, "OW", struct.pack(f"<{len(samples)}h", *samples)),
    ])
    with open(path, "wb") as f:
        f.write(b"\0" * 128 + b"DICM" + _element(0x0002, 0x0000, "UL", struct.pack("<I", len(meta))) + meta + data)


def write_series(directory, columns, rows, slices, stored, gap=2.0, **fields):
    """A series of `slices` slices, `gap` mm apart along z from the origin; stored(x, y, z) gives
    each stored value."""
    os.makedirs(directory, exist_ok=True)
    for z in range(slices):
        samples = [stored(x, y, z) for y in range(rows) for x in range(columns)]
        write_slice(os.path.join(directory, f"IM{z:04d}.dcm"), columns, rows, samples, (0, 0, gap * z),
                    instance=f"1.2.826.0.1.3680043.9.7777.501.{z}", **fields)
