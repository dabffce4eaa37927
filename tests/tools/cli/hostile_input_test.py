#!/usr/bin/env python3
"""Hostile input for hso-render: every case must end with a clear message on stderr
("hso-render: ..." naming the problem), a non-zero exit code (1 for bad files, 2 for bad
usage; never a signal, a sanitizer report or a bare "std::bad_alloc"), and no output or
temporary file left behind.

Inputs are generated into a fresh temporary directory: truncated, oversized and zero-length
volumes, dims that do not match the size, file names that lie, gzip streams that are corrupt
or end early, headers of the other formats that lie, transfer-function files with garbage,
NaN, negative, out-of-range or out-of-order values, absurd options, and (issue 14) FIFOs,
/dev/zero, directories and sparse huge files where a file is read. Each case runs in its own
empty directory (its outputs go there), which must still be empty afterwards. A few valid
renders are run the same way as controls: they must exit 0 and leave exactly their output; a
successful case that names a message must also print it (a note). A case that runs longer
than the subprocess timeout (a reader blocked on a FIFO) fails.

usage: hostile_input_test.py HSO_RENDER [--known-failures] [-j N] [--keep]

--known-failures runs only the cases that document bugs not fixed yet (see docs/ROBUSTNESS.md);
they are not part of the default run, which CTest registers.
"""
import argparse
import concurrent.futures
import gzip
import os
import math
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "UndefinedBehaviorSanitizer", "runtime error:",
                   "ThreadSanitizer", "terminate called", "Segmentation fault", "core dumped")


class Case:
    def __init__(self, name, args, rc, message, prepare=None, known_failure=False, outputs=()):
        self.name = name          # what the case is
        self.args = args          # hso-render arguments; "{in}/" is the inputs directory
        self.rc = rc              # expected exit code
        self.message = message    # a fragment the stderr message must contain
        self.prepare = prepare    # called with the case's directory before the run
        self.known_failure = known_failure
        self.outputs = outputs    # files a successful run must leave (and nothing else)


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def ball(n):
    """An n^3 uint8 ball: bytes, x fastest."""
    c = (n - 1) / 2.0
    return bytes(200 if (x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2 < (n / 3.0) ** 2 else 0
                 for z in range(n) for y in range(n) for x in range(n))


def png(width, height, rows, channels=1):
    """An 8-bit PNG: grey (channels 1) or grey+alpha (2); rows are bytes, one per image row."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    header = struct.pack(">IIBBBBB", width, height, 8, {1: 0, 2: 4}[channels], 0, 0, 0)
    pixels = zlib.compress(b"".join(b"\0" + r for r in rows))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", pixels) + chunk(b"IEND", b"")


def grey_png(n, value):
    return png(n, n, [bytes([value]) * n] * n)


def tiff(width, height, pages):
    """A little-endian TIFF of 8-bit grey pages (bytes, width * height each), one strip per page."""
    out = bytearray(b"II*\0" + struct.pack("<I", 8))
    for k, page in enumerate(pages):
        ifd = len(out)
        data = ifd + 2 + 9 * 12 + 4
        following = data + len(page) + (len(page) & 1)
        tags = [(256, 4, width), (257, 4, height), (258, 3, 8), (259, 3, 1), (262, 3, 1), (273, 4, data),
                (277, 3, 1), (278, 4, height), (279, 4, len(page))]
        out += struct.pack("<H", len(tags))
        for tag, kind, value in tags:
            out += struct.pack("<HHI", tag, kind, 1) + (struct.pack("<HH", value, 0) if kind == 3 else struct.pack("<I", value))
        out += struct.pack("<I", following if k + 1 < len(pages) else 0)
        out += page + b"\0" * (len(page) & 1)
    return bytes(out)


def nifti(dims, slope=0.0, inter=0.0, magic=b"n+1\0", vox_offset=352.0, sform=None):
    """A NIfTI-1 uint8 header (348 bytes); n+1 files add 4 extension bytes before the voxels.
    sform: three rows of four numbers (sform_code 1)."""
    h = bytearray(348)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, *dims, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 2, 8)
    struct.pack_into("<8f", h, 76, 1, 1, 1, 1, 0, 0, 0, 0)
    struct.pack_into("<3f", h, 108, vox_offset, slope, inter)
    if sform:
        struct.pack_into("<h", h, 254, 1)
        for r, row in enumerate(sform):
            struct.pack_into("<4f", h, 280 + 16 * r, *row)
    h[344:348] = magic
    return bytes(h) + (b"\0" * 4 if magic == b"n+1\0" else b"")


def make_reader_inputs(d, vox):
    """Issue 14's inputs: FIFOs, devices, directories and huge files where files are read."""
    os.mkfifo(os.path.join(d, "fifo_8x8x8_uint8.raw"))
    os.mkfifo(os.path.join(d, "fifo.nrrd"))
    os.mkfifo(os.path.join(d, "fifo.tf"))
    os.mkfifo(os.path.join(d, "fifo_pair.img"))
    write(os.path.join(d, "fifo_data.nhdr"),
          b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: fifo_8x8x8_uint8.raw\n")
    write(os.path.join(d, "fifo_skip.nhdr"), b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: raw\n"
          b"line skip: 1\ndata file: fifo_8x8x8_uint8.raw\n")
    write(os.path.join(d, "fifo_data.mhd"), b"ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n"
          b"ElementDataFile = fifo_8x8x8_uint8.raw\n")
    write(os.path.join(d, "fifo_pair.hdr"), nifti((8, 8, 8), magic=b"ni1\0", vox_offset=0.0))
    write(os.path.join(d, "nan_inter.nii"), nifti((8, 8, 8), slope=2.0, inter=math.nan) + vox)
    write(os.path.join(d, "nan_slope.nii"), nifti((8, 8, 8), slope=math.nan, inter=-1024.0) + vox)
    write(os.path.join(d, "far_origin.nii"), nifti((8, 8, 8), sform=((1, 0, 0, 3e38), (0, 1, 0, 0), (0, 0, 1, 0))) + vox)
    # slice stacks with a FIFO, /dev/zero or a directory among their slices
    for stack, odd in (("fifo_slices", os.mkfifo), ("zero_slices", lambda p: os.symlink("/dev/zero", p)),
                       ("dir_slices", os.mkdir)):
        os.mkdir(os.path.join(d, stack))
        write(os.path.join(d, stack, "s0.png"), grey_png(8, 200))
        odd(os.path.join(d, stack, "s1.png"))
        write(os.path.join(d, stack, "s2.png"), grey_png(8, 200))
    write(os.path.join(d, "pattern_0.png"), grey_png(8, 200))
    os.mkfifo(os.path.join(d, "pattern_1.png"))
    write(os.path.join(d, "pattern_2.png"), grey_png(8, 200))
    os.mkdir(os.path.join(d, "grey_alpha"))
    for z in range(2):
        write(os.path.join(d, "grey_alpha", "s%d.png" % z), png(8, 8, [bytes([200, 100]) * 8] * 8, channels=2))
    os.mkdir(os.path.join(d, "pages"))
    write(os.path.join(d, "pages", "s0.tif"), tiff(8, 8, [bytes([200]) * 64] * 3))
    os.mkdir(os.path.join(d, "misnamed"))
    write(os.path.join(d, "misnamed", "s0.png"), tiff(8, 8, [bytes([200]) * 64]))
    # explicit names against sniffing: raw voxels that begin like gzip or like a NRRD header,
    # and a .raw.gz that is not gzip
    write(os.path.join(d, "gzip_magic_8x8x8_uint8.raw"), b"\x1f\x8b" + vox[2:])
    write(os.path.join(d, "nrrd_magic.raw"), b"NRRD0004\n" + vox[9:])
    write(os.path.join(d, "not_gzip_8x8x8_uint8.raw.gz"), vox)
    # transfer functions: a point far beyond uint8, a one-value step over the whole uint16 range
    write(os.path.join(d, "far_point.tf"), b"0 0 0 0 0\n100 0 0 0 0\n110 1 1 1 1\n1e6 1 1 1 1\n")
    write(os.path.join(d, "step_uint16.tf"), b"0 0 0 0 0\n1000 0 0 0 0\n1001 1 1 1 1\n65535 1 1 1 1\n")
    write(os.path.join(d, "wide_8x8x8_uint16.raw"), struct.pack("<512H", *([0] * 256 + [65535] * 256)))
    # sparse: cheap to make, huge to read
    with open(os.path.join(d, "huge.tf"), "wb") as f:
        f.truncate(4 << 30)
    with open(os.path.join(d, "huge_65535x65535x16_uint16.raw"), "wb") as f:
        f.truncate(65535 * 65535 * 16 * 2)


def make_inputs(d):
    vox = ball(8)                       # 512 bytes: an 8x8x8 uint8 volume
    gz = gzip.compress(vox, mtime=0)
    files = {
        "good_8x8x8_uint8.raw": vox,
        "good_8x8x8_uint8.raw.gz": gz,
        "zero_8x8x8_uint8.raw": b"",
        "zero_8x8x8_uint8.raw.gz": gzip.compress(b"", mtime=0),
        "truncated_8x8x8_uint8.raw": vox[:511],
        "halved_8x8x8_uint8.raw": vox[:256],
        "oversized_8x8x8_uint8.raw": vox + b"\0",
        "doubled_8x8x8_uint8.raw": vox + vox,
        # names that lie: the type, the dims, zero and too-large dims, a non-number
        "lying_type_8x8x8_uint16.raw": vox,
        "lying_dims_9x8x8_uint8.raw": vox,
        "lying_dims_4x4x4_uint8.raw": vox,
        "dim_zero_0x8x8_uint8.raw": b"",
        "dim_huge_70000x1x1_uint8.raw": vox,
        "dim_big_999999x8x8_uint8.raw": vox,
        "bad_type_8x8x8_float.raw": vox,
        "no_dims_at_all.raw": vox,
        "uint16_odd_8x8x8_uint16.raw": vox + vox[:511],   # 1023 bytes: half a voxel short
        # gzip streams: cut short, cut at the header, bit flips in the data and in the CRC,
        # a CRC-correct stream of the wrong length
        "gz_cut_8x8x8_uint8.raw.gz": gz[: len(gz) // 2],
        "gz_header_only_8x8x8_uint8.raw.gz": gz[:10],
        "gz_flipped_8x8x8_uint8.raw.gz": gz[:20] + bytes([gz[20] ^ 0xFF]) + gz[21:],
        "gz_bad_crc_8x8x8_uint8.raw.gz": gz[:-8] + bytes([gz[-8] ^ 0x01]) + gz[-7:],
        "gz_short_8x8x8_uint8.raw.gz": gzip.compress(vox[:500], mtime=0),
        "gz_long_8x8x8_uint8.raw.gz": gzip.compress(vox + b"\1" * 100, mtime=0),
        "gz_trailing_garbage_8x8x8_uint8.raw.gz": gz + b"trailing garbage",
        "gz_two_members_8x8x8_uint8.raw.gz": gzip.compress(vox[:200], mtime=0) + gzip.compress(vox[200:], mtime=0),
        # a name claiming 65535^3 uint16 (562 TB) for 10 bytes
        "lie_huge_65535x65535x65535_uint16.raw": b"0123456789",
        # other formats whose headers lie or break
        "not_really.nrrd": b"this is not a NRRD header\n",
        "lying.nrrd": b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4096 4096 256\nencoding: raw\n\n0123456789",
        "lying_gzip.nrrd": b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4096 4096 256\nencoding: gzip\n\n"
                           + gzip.compress(b"0123456789", mtime=0),
        "two_dims.nrrd": b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8\nencoding: raw\n\n" + vox,
        "device.nhdr": b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: /dev/zero\n",
        "short.mha": b"ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n"
                     b"ElementDataFile = LOCAL\n" + vox[:100],
        "missing_data.mhd": b"ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n"
                            b"ElementDataFile = no_such_file.raw\n",
        "not_nifti.nii": bytes(400),
        "not_nifti.nii.gz": gzip.compress(bytes(range(256)) * 2, mtime=0),
        # transfer functions
        "good.tf": b"# scalar r g b a\n0 0 0 0 0\n100 1 0.5 0.2 0.1\n255 1 1 1 0.8\n",
        "garbage.tf": b"this is not a transfer function\n",
        "binary.tf": bytes(range(256)) * 4,
        "nan.tf": b"0 0 0 0 0\n100 nan 1 1 1\n",
        "inf.tf": b"0 0 0 0 0\ninf 1 1 1 1\n",
        "negative.tf": b"0 0 0 0 0\n100 1 1 1 -0.5\n",
        "above_one.tf": b"0 0 0 0 0\n100 1 1.5 1 1\n",
        "out_of_order.tf": b"100 0 0 0 0\n50 1 1 1 1\n",
        "four_fields.tf": b"0 0 0 0\n",
        "six_fields.tf": b"0 0 0 0 0 0\n",
        "empty.tf": b"",
        "comments_only.tf": b"# nothing\n   # here either\n\n",
        "trailing_text.tf": b"0 0 0 0 0\n255 1 1 1 1x\n",
        "beyond_float.tf": b"0 0 0 0 0\n1e300 1 1 1 1\n",
        "bom.tf": b"\xef\xbb\xbf0 0 0 0 0\n255 1 1 1 1\n",
        "nul_byte.tf": b"0\x00junk 0 0 0 0\n255 1 1 1 1\n",
    }
    for name, data in files.items():
        write(os.path.join(d, name), data)
    os.mkdir(os.path.join(d, "empty_dir"))
    make_reader_inputs(d, vox)


def cases():
    good = "{in}/good_8x8x8_uint8.raw"
    tiny = ["--size", "8x8"]
    c = []

    def file_case(name, volume, message, extra=(), rc=1, **kw):
        c.append(Case(name, [volume, *tiny, *extra, "-o", "out.png"], rc, message, **kw))

    def usage(name, extra, message, volume=good):
        c.append(Case(name, ([volume] if volume else []) + [*tiny, *extra, "-o", "out.png"], 2, message))

    # Controls: valid renders leave exactly their output.
    c.append(Case("control: raw volume", [good, *tiny, "--quiet", "-o", "out.png"], 0, "", outputs=("out.png",)))
    c.append(Case("control: gzip file of two members (cat a.gz b.gz)",
                  ["{in}/gz_two_members_8x8x8_uint8.raw.gz", *tiny, "--quiet", "-o", "out.png"], 0, "", outputs=("out.png",)))
    c.append(Case("control: gzip volume, float EXR", ["{in}/good_8x8x8_uint8.raw.gz", *tiny, "--quiet", "-o", "out.exr"],
                  0, "", outputs=("out.exr",)))
    c.append(Case("control: transfer-function file", [good, *tiny, "--quiet", "--tf", "{in}/good.tf", "-o", "out.tif"],
                  0, "", outputs=("out.tif",)))
    c.append(Case("control: --dims and --type override a bare name",
                  ["{in}/no_dims_at_all.raw", "--dims", "8", "8", "8", "--type", "uint8", *tiny, "--quiet", "-o", "out.png"],
                  0, "", outputs=("out.png",)))

    # Volume files.
    file_case("zero-length raw", "{in}/zero_8x8x8_uint8.raw", "holds 0 bytes of voxels but 8x8x8 uint8 needs 512")
    file_case("zero-length gzip", "{in}/zero_8x8x8_uint8.raw.gz", "decodes to 0 bytes, but 512 bytes are needed")
    file_case("truncated by one byte", "{in}/truncated_8x8x8_uint8.raw", "holds 511 bytes of voxels but 8x8x8 uint8 needs 512")
    file_case("truncated by half", "{in}/halved_8x8x8_uint8.raw", "holds 256 bytes")
    file_case("oversized by one byte", "{in}/oversized_8x8x8_uint8.raw", "holds more than the 512 bytes")
    file_case("oversized twice", "{in}/doubled_8x8x8_uint8.raw", "holds more than the 512 bytes")
    file_case("name lies about the type", "{in}/lying_type_8x8x8_uint16.raw", "8x8x8 uint16 needs 1024")
    file_case("name lies about the dims (too many)", "{in}/lying_dims_9x8x8_uint8.raw", "9x8x8 uint8 needs 576")
    file_case("name lies about the dims (too few)", "{in}/lying_dims_4x4x4_uint8.raw", "holds more than the 64 bytes")
    file_case("half a uint16 voxel short", "{in}/uint16_odd_8x8x8_uint16.raw", "holds 1023 bytes")
    file_case("dim 0 in the name", "{in}/dim_zero_0x8x8_uint8.raw", "dimension 0 is outside 1..65535")
    file_case("dim above 65535 in the name", "{in}/dim_huge_70000x1x1_uint8.raw", "dimension 70000 is outside 1..65535")
    file_case("six-digit dim in the name", "{in}/dim_big_999999x8x8_uint8.raw", "dimension 999999 is outside")
    file_case("unknown type in the name", "{in}/bad_type_8x8x8_float.raw", "pass --dims", rc=2)
    file_case("no dims in the name", "{in}/no_dims_at_all.raw", "pass --dims X Y Z", rc=2)
    file_case("--dims that do not match the size", good, "8x8x9 uint8 needs 576", extra=("--dims", "8", "8", "9"))
    file_case("--type that does not match the size", good, "8x8x8 int16 needs 1024", extra=("--type", "int16"))
    file_case("missing file", "{in}/no_such_8x8x8_uint8.raw", "cannot open (No such file or directory)")
    file_case("a directory named like a volume", "{in}/empty_dir", "holds no .png, .tif or .tiff slices")
    file_case("gzip cut in half", "{in}/gz_cut_8x8x8_uint8.raw.gz", "(truncated, or wrong sizes/type)")
    file_case("gzip header only", "{in}/gz_header_only_8x8x8_uint8.raw.gz", "decodes to 0 bytes, but 512 bytes are needed")
    file_case("gzip with a flipped data byte", "{in}/gz_flipped_8x8x8_uint8.raw.gz", "corrupt")
    file_case("gzip with a bad CRC", "{in}/gz_bad_crc_8x8x8_uint8.raw.gz", "incorrect data check")
    file_case("gzip of too few bytes", "{in}/gz_short_8x8x8_uint8.raw.gz", "decodes to 500 bytes, but 512 bytes are needed")
    file_case("gzip of too many bytes", "{in}/gz_long_8x8x8_uint8.raw.gz", "holds more than the 512 bytes of voxel data")
    file_case("NRRD without its magic", "{in}/not_really.nrrd", "not a NRRD file")
    file_case("NRRD whose sizes lie (raw)", "{in}/lying.nrrd", "holds 10 bytes of voxel data")
    file_case("NRRD whose sizes lie (gzip)", "{in}/lying_gzip.nrrd", "cannot hold that much")
    file_case("NRRD with too few sizes", "{in}/two_dims.nrrd", "gives 2 numbers")
    file_case("detached NRRD pointing at a device", "{in}/device.nhdr", "not a regular file")
    file_case("MetaImage with a short payload", "{in}/short.mha", "holds 100 bytes")
    file_case("MetaImage with a missing data file", "{in}/missing_data.mhd", "cannot open")
    file_case("NIfTI that is not", "{in}/not_nifti.nii", "not a NIfTI-1 file")
    file_case("gzipped NIfTI that is not", "{in}/not_nifti.nii.gz", "not a NIfTI-1 file")

    # Transfer-function files.
    tf = lambda name, f, message: file_case(name, good, message, extra=("--tf", "{in}/" + f))
    tf("transfer function: garbage", "garbage.tf", "garbage.tf:1: expected 'scalar r g b a', got 6 fields")
    tf("transfer function: binary", "binary.tf", "binary.tf:1:")
    tf("transfer function: NaN", "nan.tf", "nan.tf:2: 'nan' is not a finite number")
    tf("transfer function: infinity", "inf.tf", "inf.tf:2: 'inf' is not a finite number")
    tf("transfer function: negative opacity", "negative.tf", "must lie in [0, 1], got -0.5")
    tf("transfer function: colour above 1", "above_one.tf", "must lie in [0, 1], got 1.5")
    tf("transfer function: scalars out of order", "out_of_order.tf", "scalar 50 is smaller than the previous point's")
    tf("transfer function: four fields", "four_fields.tf", "got 4 fields")
    tf("transfer function: six fields", "six_fields.tf", "got 6 fields")
    tf("transfer function: empty file", "empty.tf", "no control points")
    tf("transfer function: comments only", "comments_only.tf", "no control points")
    tf("transfer function: text after a number", "trailing_text.tf", "'1x' is not a finite number")
    tf("transfer function: scalar beyond float", "beyond_float.tf", "invalid transfer function")
    tf("transfer function: byte-order mark", "bom.tf", "is not a finite number")
    tf("transfer function: missing file", "no_such.tf", "neither a preset")

    # Absurd options.
    usage("--size 0x0", ["--size", "0x0"], "--size: 0 is outside")
    usage("--size above 16384", ["--size", "100000x1"], "--size: 100000 is outside")
    usage("--size not numbers", ["--size", "axb"], "'a' is not a number")
    usage("--size three values", ["--size", "8x8x8"], "expected 2 values")
    usage("--size fractional", ["--size", "8.5x8"], "whole numbers")
    usage("--step 0", ["--step", "0"], "--step: 0 is outside")
    usage("--step 1000", ["--step", "1000"], "--step: 1000 is outside")
    usage("--step nan", ["--step", "nan"], "'nan' is not a number")
    usage("--step underflowing", ["--step", "1e-400"], "is not a number")
    usage("--fov 180", ["--fov", "180"], "--fov: 180 is outside")
    usage("--fov negative", ["--fov", "-1"], "--fov: -1 is outside")
    usage("--threads 0", ["--threads", "0"], "--threads: 0 is outside [1, 8]")
    usage("--threads 2^66", ["--threads", "99999999999999999999"], "is outside [1, 8]")
    usage("--threads negative", ["--threads", "-2"], "not a whole number")
    usage("--levels 17", ["--levels", "17"], "--levels: 17 is outside [1, 16]")
    usage("--frames 0", ["--frames", "0"], "--frames: 0 is outside")
    usage("--azimuth inf", ["--azimuth", "inf"], "'inf' is not a number")
    usage("--elevation 1e300", ["--elevation", "1e300"], "is outside")
    usage("--distance 0", ["--distance", "0"], "--distance: 0 is outside")
    usage("--background out of range", ["--background", "2,0,0,1"], "--background: 2 is outside")
    usage("--background three values", ["--background", "1,1,1"], "expected 4 values")
    usage("--background empty value", ["--background", "1,,1,1"], "'' is not a number")
    usage("--termination 0", ["--termination", "0"], "--termination: 0 is outside")
    usage("--accel unknown", ["--accel", "bogus"], "'bogus' is not one of none|octree|half-skewed|distance-map")
    usage("--leap unknown", ["--leap", "x"], "'x' is not one of template|exact")
    usage("--resume unknown", ["--resume", "x"], "'x' is not one of top|stay|up-one|climb|highest")
    usage("--dims 0", ["--dims", "0", "8", "8"], "--dims: 0 is outside [1, 65535]")
    usage("--dims two values", ["--dims", "8", "8"], "is not a whole number")
    usage("--type unknown", ["--type", "float"], "unknown voxel type 'float'")
    usage("--spacing 0", ["--spacing", "0", "1", "1"], "--spacing: 0 is outside")
    usage("--spacing nan", ["--spacing", "nan", "1", "1"], "'nan' is not a number")
    usage("unknown option", ["--bogus"], "unknown option '--bogus'")
    usage("two volumes", ["{in}/good_8x8x8_uint8.raw.gz"], "more than one volume given")
    usage("no volume", [], "no volume given", volume=None)
    usage("--turntable 0", ["--turntable", "0"], "--turntable: 0 is outside")
    usage("--turntable with --frames", ["--turntable", "2", "--frames", "2"], "drop --frames")
    c.append(Case("-o without a value", [good, *tiny, "-o"], 2, "-o needs a value"))
    c.append(Case("--tf without a value", [good, *tiny, "--tf"], 2, "--tf needs a value"))
    c.append(Case("--turntable without -o", [good, *tiny, "--turntable", "2"], 2, "--turntable needs -o"))
    c.append(Case("output without an extension", [good, *tiny, "-o", "out"], 2, "give the output an extension"))
    c.append(Case("output with an unknown extension", [good, *tiny, "-o", "out.xyz"], 2, "cannot write .xyz files"))
    c.append(Case("output into a missing directory", [good, *tiny, "-o", "no/such/dir/out.png"], 1, "cannot write image"))
    c.append(Case("output onto a directory", [good, *tiny, "-o", "out.png"], 1, "cannot move the finished image",
                  prepare=lambda d: os.mkdir(os.path.join(d, "out.png")), outputs=("out.png",)))
    c.append(Case("spacings more than 1000x apart", [good, *tiny, "--spacing", "1e-6", "1", "1", "-o", "out.png"], 1,
                  "the spacings differ by more than 1000x"))

    # Found by this suite and fixed (docs/ROBUSTNESS.md).
    file_case("a name claiming 65535^3 uint16 for a 10-byte file", "{in}/lie_huge_65535x65535x65535_uint16.raw",
              "holds 10 bytes of voxels")
    file_case("gzip followed by trailing garbage", "{in}/gz_trailing_garbage_8x8x8_uint8.raw.gz", "trailing bytes")
    tf("transfer function: a NUL byte inside a number", "nul_byte.tf", "nul_byte.tf:1:")

    # Readers (issue 14): nothing read blocks, reads without end, or reads what its name denies.
    fifo = "not a regular file (a FIFO)"
    file_case("a FIFO as a raw volume", "{in}/fifo_8x8x8_uint8.raw", fifo)
    file_case("a FIFO as a NRRD header", "{in}/fifo.nrrd", fifo)
    file_case("a FIFO as a detached NRRD data file", "{in}/fifo_data.nhdr", fifo)
    file_case("a FIFO as a detached NRRD data file with a line skip", "{in}/fifo_skip.nhdr", fifo)
    file_case("a FIFO as a MetaImage data file", "{in}/fifo_data.mhd", fifo)
    file_case("a FIFO as the .img of a NIfTI pair", "{in}/fifo_pair.hdr", fifo)
    file_case("a FIFO among the slices of a directory", "{in}/fifo_slices", "s1.png: " + fifo)
    file_case("a FIFO among the slices of a pattern", "{in}/pattern_%d.png", "pattern_1.png: " + fifo)
    file_case("/dev/zero among the slices of a directory", "{in}/zero_slices",
              "s1.png: not a regular file (a character device)")
    file_case("a directory among the slices of a directory", "{in}/dir_slices", "s1.png: not a regular file (a directory)")
    file_case("/dev/zero as a volume", "/dev/zero", "not a regular file (a character device)",
              extra=("--dims", "8", "8", "8", "--type", "uint8"))
    file_case("a file where a directory is expected", "{in}/good_8x8x8_uint8.raw/", "not a directory (a regular file)")
    file_case("a volume larger than the memory cap (sparse; --max-voxels lifted)", "{in}/huge_65535x65535x16_uint16.raw",
              "a volume may take", extra=("--max-voxels", "281462092005375"))
    file_case("a volume over --max-voxels (sparse, default cap)", "{in}/huge_65535x65535x16_uint16.raw",
              "65535x65535x16 is 68717379600 voxels, more than the 4294967296 a volume may have")
    file_case("a .raw.gz that is not gzip", "{in}/not_gzip_8x8x8_uint8.raw.gz", "corrupt compressed data")
    file_case("NIfTI scl_slope with a NaN scl_inter", "{in}/nan_inter.nii", "scl_inter nan")
    file_case("a multi-page TIFF slice", "{in}/pages", "holds more than one page")
    file_case("a slice whose content denies its name", "{in}/misnamed", "holds tiff data, but its name says png")
    tf("transfer function: a FIFO", "fifo.tf", fifo)
    file_case("transfer function: /dev/zero", good, "not a regular file (a character device)", extra=("--tf", "/dev/zero"))
    tf("transfer function: a directory", "empty_dir", "not a regular file (a directory)")
    tf("transfer function: 4 GiB (sparse)", "huge.tf", "more than the 1048576 a transfer-function file may have")
    c.append(Case("control: a .raw volume that begins with the gzip magic",
                  ["{in}/gzip_magic_8x8x8_uint8.raw", *tiny, "--quiet", "-o", "out.png"], 0, "", outputs=("out.png",)))
    c.append(Case("control: a .raw volume that begins like a NRRD header",
                  ["{in}/nrrd_magic.raw", "--dims", "8", "8", "8", "--type", "uint8", *tiny, "--quiet", "-o", "out.png"],
                  0, "", outputs=("out.png",)))
    # Notes (exit 0, the note on stderr): what the reader did that the output does not show.
    c.append(Case("note: a transfer-function point far beyond the values",
                  [good, *tiny, "--tf", "{in}/far_point.tf", "-o", "out.png"], 0,
                  "sampled over the volume's values 0..200 instead", outputs=("out.png",)))
    c.append(Case("note: a one-value step over the whole uint16 range",
                  ["{in}/wide_8x8x8_uint16.raw", *tiny, "--tf", "{in}/step_uint16.tf", "-o", "out.png"], 0,
                  "is smoothed over about", outputs=("out.png",)))
    c.append(Case("note: grey+alpha slices are read unassociated", ["{in}/grey_alpha", *tiny, "-o", "out.png"], 0,
                  "grey with alpha; the grey values are used as stored", outputs=("out.png",)))
    # Issue 27: the camera is degenerate because of the file's origin, and the message says so.
    c.append(Case("a NIfTI sform origin of 3e38 (a degenerate camera) names the file", ["{in}/far_origin.nii", *tiny,
                  "-o", "out.png"], 1, "far_origin.nii: its NIfTI sform puts the volume's centre at (-3e+38, -3.5, 3.5) mm"))
    c.append(Case("note: NIfTI scl_inter beside a NaN scl_slope", ["{in}/nan_slope.nii", *tiny, "-o", "out.png"], 0,
                  "scl_inter -1024 is ignored", outputs=("out.png",)))
    return c


def run_case(case, hso_render, inputs, root, index):
    d = os.path.join(root, "case%03d" % index)
    os.mkdir(d)
    if case.prepare:
        case.prepare(d)
    before = sorted(os.listdir(d))
    argv = [hso_render] + [a.replace("{in}", inputs) for a in case.args]
    try:
        p = subprocess.run(argv, cwd=d, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=120)
    except subprocess.TimeoutExpired:
        return ["timed out after 120 s (a hang?)"]
    err = p.stderr.decode("utf-8", "replace")
    problems = []
    if p.returncode < 0:
        problems.append("killed by signal %d" % -p.returncode)
    elif p.returncode != case.rc:
        problems.append("exit code %d, wanted %d" % (p.returncode, case.rc))
    for mark in SANITIZER_MARKS:
        if mark in err:
            problems.append("stderr holds '%s'" % mark)
    if case.rc != 0:
        first = err.strip().splitlines()[-1] if err.strip() else ""
        if not first.startswith("hso-render: "):
            problems.append("the last stderr line does not start with 'hso-render: '")
        if case.message not in err:
            problems.append("stderr lacks '%s'" % case.message)
        if "std::bad_alloc" in err or "basic_string" in err or "vector::" in err:
            problems.append("an internal exception text instead of a message")
    elif case.message and case.message not in err:
        problems.append("stderr lacks the note '%s'" % case.message)
    after = sorted(os.listdir(d))
    wanted = sorted(set(before) | set(case.outputs))
    if after != wanted:
        problems.append("the directory holds %s, wanted %s" % (after, wanted))
    for out in case.outputs:
        path = os.path.join(d, out)
        if case.rc == 0 and not (os.path.isfile(path) and os.path.getsize(path) > 0):
            problems.append("%s is missing or empty" % out)
    if problems:
        problems.append("command: %s" % " ".join(argv))
        problems.append("stderr: %s" % err.strip()[-600:])
    return problems


def listing(d):
    return sorted((n, os.path.getsize(os.path.join(d, n)), os.path.getmtime(os.path.join(d, n))) for n in os.listdir(d))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("hso_render")
    ap.add_argument("--known-failures", action="store_true", help="run only the cases of unfixed bugs")
    ap.add_argument("-j", type=int, default=3, help="cases run at once")
    ap.add_argument("--keep", action="store_true", help="keep the temporary directory")
    args = ap.parse_args()
    hso_render = os.path.abspath(args.hso_render)
    root = tempfile.mkdtemp(prefix="hso-hostile-")
    inputs = os.path.join(root, "inputs")
    os.mkdir(inputs)
    make_inputs(inputs)
    inputs_before = listing(inputs)
    selected = [c for c in cases() if c.known_failure == args.known_failures]
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.j)) as pool:
        futures = [pool.submit(run_case, c, hso_render, inputs, root, i) for i, c in enumerate(selected)]
        for c, f in zip(selected, futures):
            problems = f.result()
            if problems:
                failed += 1
                print("FAIL: %s" % c.name)
                for line in problems:
                    print("    " + line)
            else:
                print("ok:   %s" % c.name)
    if listing(inputs) != inputs_before:
        print("FAIL: the input files changed")
        failed += 1
    print("%d of %d cases passed" % (len(selected) - failed, len(selected)))
    if not args.keep:
        shutil.rmtree(root, ignore_errors=True)
    else:
        print("kept %s" % root)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
