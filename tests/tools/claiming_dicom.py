#!/usr/bin/env python3
"""Writes DICOM Part 10 files (explicit VR little endian, CT, 16-bit signed) whose Rows and
Columns claim SIZE x SIZE pixels while their pixel data holds 256 bytes: the size-claim case of
issue 27 (docs/ROBUSTNESS.md), for measuring a reader with /usr/bin/time. The doctest twin is
tests/tools/dicom_refusals_test.cpp "size claims".

usage: claiming_dicom.py DIR [--size 16384] [--files 2]"""
import argparse
import os
import struct


def element(group, elem, vr, value):
    if isinstance(value, str):
        value = value.encode()
        if len(value) % 2:
            value += b"\0" if vr == "UI" else b" "
    if vr in ("OB", "OW", "SQ", "UN", "UT"):
        return struct.pack("<HH2s2xI", group, elem, vr.encode(), len(value)) + value
    return struct.pack("<HH2sH", group, elem, vr.encode(), len(value)) + value


def us(v):
    return struct.pack("<H", v)


def write(path, size, z):
    uid = "1.2.826.0.1.3680043.9.7777.27.%d" % z
    meta = (element(0x0002, 0x0001, "OB", b"\0\1") + element(0x0002, 0x0002, "UI", "1.2.840.10008.5.1.4.1.1.2") +
            element(0x0002, 0x0003, "UI", uid) + element(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1"))
    data = b"".join([
        element(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2"), element(0x0008, 0x0018, "UI", uid),
        element(0x0008, 0x0060, "CS", "CT"), element(0x0020, 0x000d, "UI", "1.2.826.0.1.3680043.9.7777.27"),
        element(0x0020, 0x000e, "UI", "1.2.826.0.1.3680043.9.7777.27.100"), element(0x0020, 0x0013, "IS", str(z + 1)),
        element(0x0020, 0x0032, "DS", "0\\0\\%d" % (2 * z)), element(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0"),
        element(0x0028, 0x0002, "US", us(1)), element(0x0028, 0x0004, "CS", "MONOCHROME2"),
        element(0x0028, 0x0010, "US", us(size)), element(0x0028, 0x0011, "US", us(size)),
        element(0x0028, 0x0030, "DS", "1\\1"),
        element(0x0028, 0x0100, "US", us(16)), element(0x0028, 0x0101, "US", us(16)),
        element(0x0028, 0x0102, "US", us(15)), element(0x0028, 0x0103, "US", us(1)),
        element(0x0028, 0x1052, "DS", "0"), element(0x0028, 0x1053, "DS", "1"),
        element(0x7fe0, 0x0010, "OW", bytes(256))])
    with open(path, "wb") as f:
        f.write(b"\0" * 128 + b"DICM" + element(0x0002, 0x0000, "UL", struct.pack("<I", len(meta))) + meta + data)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--size", type=int, default=16384)
    ap.add_argument("--files", type=int, default=2)
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    for z in range(a.files):
        write(os.path.join(a.dir, "claim%d.dcm" % z), a.size, z)


if __name__ == "__main__":
    main()
