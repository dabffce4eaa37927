#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into tests/fuzz/corpus/<target>/ (they are
committed; rerun this after changing the input layout of a target). Seeds are small, valid or
nearly valid inputs: one per volume format load_volume knows, a few transfer functions, and
render inputs of a few shapes. usage: make_seeds.py [CORPUS_DIR]"""
import gzip
import zlib
import os
import random
import struct
import sys


def volume_seed(name, content, flags=0, overrides=b""):
    """The fuzz_volume_file layout: NAME '\\n' FLAGS [OVERRIDES] CONTENT."""
    return name.encode() + b"\n" + bytes([flags]) + overrides + content


def ball(nx, ny, nz, bpv=1):
    out = bytearray()
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                v = 200 if (x - nx / 2) ** 2 + (y - ny / 2) ** 2 + (z - nz / 2) ** 2 < (nx / 3) ** 2 else 3
                out += struct.pack("<H", v * 100) if bpv == 2 else bytes([v])
    return bytes(out)


def nifti(nx, ny, nz, datatype, bitpix, payload, gz=False, slope=0.0, inter=0.0):
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, nx, ny, nz, 1, 1, 1, 1)
    struct.pack_into("<h", h, 70, datatype)
    struct.pack_into("<h", h, 72, bitpix)
    struct.pack_into("<8f", h, 76, 1, 1.0, 1.0, 2.0, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352.0)
    struct.pack_into("<f", h, 112, slope)
    struct.pack_into("<f", h, 116, inter)
    h[344:348] = b"n+1\0"
    data = bytes(h) + payload
    return gzip.compress(data, mtime=0) if gz else data


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")
    seeds = {"volume_file": {}, "transfer_function": {}, "render": {}}
    v = ball(6, 5, 4)
    v16 = ball(4, 4, 3, 2)
    vs = seeds["volume_file"]
    vs["raw_uint8"] = volume_seed("seed_6x5x4_uint8.raw", v)
    vs["raw_gz"] = volume_seed("seed_6x5x4_uint8.raw.gz", gzip.compress(v, mtime=0))
    vs["raw_uint16"] = volume_seed("seed_4x4x3_uint16.raw", v16)
    vs["raw_int16_gz"] = volume_seed("seed_4x4x3_int16.raw.gz", gzip.compress(v16, mtime=0))
    vs["raw_overrides"] = volume_seed("plain.raw", v, flags=7, overrides=bytes([5, 4, 3, 0, 15, 15, 31]))
    vs["raw_truncated"] = volume_seed("seed_6x5x4_uint8.raw", v[:50])
    vs["nrrd_raw"] = volume_seed("seed.nrrd", b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 5 4\n"
                                 b"spacings: 1 1 2\nencoding: raw\n\n" + v)
    vs["nrrd_gzip_u16"] = volume_seed("seed.nrrd", b"NRRD0005\ntype: unsigned short\ndimension: 3\nsizes: 4 4 3\n"
                                      b"endian: little\nencoding: gzip\nspace directions: (1,0,0) (0,1,0) (0,0,1.5)\n\n"
                                      + gzip.compress(v16, mtime=0))
    vs["nrrd_ascii"] = volume_seed("seed.nrrd", b"NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n"
                                   b"-5 0 7 100\n-1024 3 2 1\n")
    vs["nrrd_sniffed"] = volume_seed("no_extension", b"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
                                     b"encoding: raw\n\n" + bytes(range(8)))
    vs["nhdr_detached"] = volume_seed("seed.nhdr", b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 5 4\n"
                                      b"encoding: raw\ndata file: seed_data.raw\n")
    vs["mha_local"] = volume_seed("seed.mha", b"ObjectType = Image\nNDims = 3\nDimSize = 6 5 4\n"
                                  b"ElementSpacing = 1 1 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + v)
    vs["mha_compressed"] = volume_seed("seed.mha", b"ObjectType = Image\nNDims = 3\nDimSize = 4 4 3\n"
                                       b"ElementType = MET_USHORT\nBinaryDataByteOrderMSB = False\n"
                                       b"CompressedData = True\nElementDataFile = LOCAL\n"
                                       + zlib.compress(v16))
    vs["mhd_detached"] = volume_seed("seed.mhd", b"ObjectType = Image\nNDims = 3\nDimSize = 6 5 4\n"
                                     b"ElementType = MET_UCHAR\nElementDataFile = seed.raw\n")
    vs["nii"] = volume_seed("seed.nii", nifti(6, 5, 4, 2, 8, v))
    vs["nii_gz_scaled"] = volume_seed("seed.nii.gz", nifti(4, 4, 3, 512, 16, v16, gz=True, slope=1.0, inter=-1024.0))
    vs["nii_sniffed"] = volume_seed("scan.dat", nifti(6, 5, 4, 2, 8, v))
    vs["nii_float"] = volume_seed("seed.nii", nifti(2, 2, 2, 16, 32, struct.pack("<8f", 0, 1, 2, 3, 4, 5, 6, 7)))

    ts = seeds["transfer_function"]
    ts["ramp"] = b"# scalar r g b a\n0 0 0 0 0\n255 1 1 1 0.5\n"
    ts["band"] = b"0 1 1 1 0\n99.5 1 0.8 0.6 0\n100 1 0.8 0.6 1\n120 1 0.8 0.6 1\n120.5 1 1 1 0\n"
    ts["step"] = b"-1024 0 0 0 0\n300 0 0 0 0\n300 1 1 0.9 0.8   # a step at 300 HU\n3071 1 1 1 1\n"
    ts["tiny"] = b"0 0.1 0.2 0.3 1e-6\n65535 0.9 0.8 0.7 1e-6\n"
    ts["one_point"] = b"\t128 0.5 0.5 0.5 1\r\n"
    ts["exponents"] = b"0x10 1 1 1 0\n1.5e2 1 1 1 .5\n+2e2 1 1 1 1.0\n"

    rs = seeds["render"]
    rnd = random.Random(5)
    rs["zeros"] = bytes(64)
    rs["ones"] = bytes([0xFF]) * 96
    rs["ramp"] = bytes(range(200))
    for i in range(6):
        rs["random%d" % i] = bytes(rnd.randrange(256) for _ in range(48 + 40 * i))

    for target, files in seeds.items():
        d = os.path.join(root, target)
        os.makedirs(d, exist_ok=True)
        for name, data in files.items():
            with open(os.path.join(d, name), "wb") as f:
                f.write(data)
        print("%s: %d seeds in %s" % (target, len(files), d))


if __name__ == "__main__":
    main()
