#!/usr/bin/env python3
"""Write safety of hso-render and hso-diff (issue 14, "Nothing lost, nothing hung"): an image
write either completes or leaves the old file byte for byte and no temporary behind, with a
non-zero exit and a message naming the user's path; nothing planted beside the output (a
symlink at a plausible temporary name, or the output itself a symlink) makes a tool write
into another file; a bad output path or format fails before the volume is read; hso-diff
refuses image headers that claim more than the file or a memory cap allows, before
allocating; --json output is valid JSON whatever bytes the file names hold.

Everything runs in a fresh temporary directory, each case in its own subdirectory, whose
exact listing afterwards is checked. Write failures come from RLIMIT_FSIZE (ulimit -f) set in
the tool's process, and as root from a full disk (ENOSPC): a tmpfs of two pages per case
(skipped, with a note, where mounting is not allowed); allocation failures would come from
RLIMIT_AS (1 GiB) set there. Nothing is timed.

usage: write_safety_test.py HSO_RENDER HSO_DIFF [-j N] [--keep]
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "UndefinedBehaviorSanitizer", "runtime error:",
                   "ThreadSanitizer", "terminate called", "Segmentation fault", "core dumped")
OLD = b"the old output: it must survive every failed write byte for byte\n"
VICTIM = b"a victim file that no run may write\n"
TINY = ["--size", "16x16", "--quiet"]


def ball(n):
    """An n^3 uint8 ball: bytes, x fastest."""
    c = (n - 1) / 2.0
    return bytes(200 if (x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2 < (n / 3.0) ** 2 else 0
                 for z in range(n) for y in range(n) for x in range(n))


def png(width, height, color_type=6, bit_depth=8, rows=None):
    """A PNG file: the IHDR claims width x height; rows (filtered scanlines) default to ten
    zero bytes, far fewer than any claim here needs."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows or bytes(10)))
            + chunk(b"IEND", b""))


def rgba_png(width, height, value):
    """A valid RGBA8 PNG, every sample `value`."""
    rows = b"".join(b"\0" + bytes([value]) * (4 * width) for _ in range(height))
    return png(width, height, rows=rows)


def victim_of(d):
    """The case's own victim file (beside the case directories, in victims/): a file no run of
    that case may write, so one case's failure cannot show up in another's."""
    return os.path.join(os.path.dirname(d), "victims", os.path.basename(d))


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def read(path):
    with open(path, "rb") as f:
        return f.read()


# Each tool runs under /bin/sh -c 'SETUP; exec "$@"': the shell sets the limit or plants the
# links, and exec keeps its PID ($$) for the tool. (Not preexec_fn: the cases run in threads,
# and Python code between fork and exec in a threaded process can deadlock.)
NO_FILE_BYTES = "ulimit -f 0"           # RLIMIT_FSIZE 0: the first byte written fails
# The same with SIGXFSZ ignored, as a parent that ignores it hands down: no signal at all, only
# EFBIG from write(), like a full disk's ENOSPC (the old code renamed the truncated file in place).
NO_FILE_BYTES_NO_SIGNAL = "trap '' XFSZ && ulimit -f 0"
ONE_GIB = "ulimit -v 1048576"           # RLIMIT_AS 1 GiB: an 8 GB allocation fails


def sanitized(path):
    """True for an ASan or TSan build, which reserves terabytes of address space for its
    shadow memory and cannot start under RLIMIT_AS: those runs check the same refusals without
    the limit."""
    with open(path, "rb") as f:
        data = f.read()
    return b"__asan_init" in data or b"__tsan_init" in data


class Case:
    def __init__(self, name, tool, args, rc, message=None, prepare=None, setup=None, check=None, absent=()):
        self.name = name          # what the case is
        self.tool = tool          # "render" or "diff"
        self.args = args          # arguments; "{in}" is the inputs directory
        self.rc = rc              # expected exit code
        self.message = message    # a fragment the last stderr line must contain (failures)
        self.prepare = prepare    # called with the case directory before the run
        self.setup = setup        # shell commands run before the tool, in its process (limits, links)
        self.check = check        # called with (directory, stdout, stderr): a list of problems
        self.absent = absent      # fragments stderr must not contain


def mount_full_disk(path):
    """A tmpfs of two pages at path (as root); None if mounted, else why not."""
    os.mkdir(path)
    if os.geteuid() != 0:
        return "not root"
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=8k,mode=0755", "hso-enospc", path],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    return None if p.returncode == 0 else p.stdout.decode(errors="replace").strip() or "mount failed"


def cases(address_limit, full_disks=()):
    good = "{in}/ball_8x8x8_uint8.raw"
    missing = "{in}/no_such_volume_8x8x8_uint8.raw"
    c = []

    # A full disk (issue 27): the old file (one page) fits, the new image (a 512x512 render,
    # tens of KiB) does not; the write fails with ENOSPC, the old file and nothing else remains.
    for disk, ext in zip(full_disks, ("png", "exr", "tif")):
        out = os.path.join(disk, "out." + ext)

        def old_on_disk(d, out=out):
            write(out, OLD)

        def disk_unchanged(d, out_, err, disk=disk, out=out):
            problems = []
            if os.listdir(disk) != [os.path.basename(out)]:
                problems.append("the full disk holds %s" % os.listdir(disk))
            if read(out) != OLD:
                problems.append("the old file changed")
            return problems
        c.append(Case("%s write on a full disk (ENOSPC): old file kept, no temporary" % ext, "render",
                      [good, "--size", "512x512", "--quiet", "-o", out], 1,
                      "out.%s: cannot write image (No space left on device)" % ext,
                      prepare=old_on_disk, check=disk_unchanged, absent=(".hso",)))

    def with_old(*names):
        def prepare(d):
            for n in names:
                write(os.path.join(d, n), OLD)
        return prepare

    def unchanged(*names):
        """The directory holds exactly `names`, each still the old bytes."""
        def check(d, out, err):
            problems = []
            if sorted(os.listdir(d)) != sorted(names):
                problems.append("the directory holds %s, wanted %s" % (sorted(os.listdir(d)), sorted(names)))
            for n in names:
                p = os.path.join(d, n)
                if os.path.isfile(p) and read(p) != OLD:
                    problems.append("%s changed" % n)
            return problems
        return check

    def replaced(*names):
        """The directory holds exactly `names`, each a regular file other than the old bytes."""
        def check(d, out, err):
            problems = []
            if sorted(os.listdir(d)) != sorted(names):
                problems.append("the directory holds %s, wanted %s" % (sorted(os.listdir(d)), sorted(names)))
            for n in names:
                p = os.path.join(d, n)
                if os.path.islink(p) or not os.path.isfile(p) or read(p) == OLD or os.path.getsize(p) == 0:
                    problems.append("%s is not a new regular file" % n)
            return problems
        return check

    # Write failures: a file size limit of 0 fails the first write.
    for ext in ("png", "exr", "tif", "jpg"):
        out = "out." + ext
        c.append(Case("control: %s replaces the old file" % out, "render", [good, *TINY, "-o", out], 0,
                      prepare=with_old(out), check=replaced(out)))
        for setup, how in ((NO_FILE_BYTES, "ulimit -f"), (NO_FILE_BYTES_NO_SIGNAL, "ulimit -f, SIGXFSZ ignored")):
            c.append(Case("%s write fails (%s): old file kept, no temporary" % (out, how), "render",
                          [good, *TINY, "-o", out], 1, "%s: cannot write image (File too large)" % out,
                          prepare=with_old(out), setup=setup, check=unchanged(out), absent=(".hso",)))
    for setup, how in ((NO_FILE_BYTES, "ulimit -f"), (NO_FILE_BYTES_NO_SIGNAL, "ulimit -f, SIGXFSZ ignored")):
        c.append(Case("turntable frame write fails (%s): stops, old frames kept" % how, "render",
                      [good, *TINY, "--turntable", "3", "-o", "spin.png"], 1,
                      "spin_0000.png: cannot write image (File too large)",
                      prepare=with_old("spin_0000.png", "spin_0001.png"), setup=setup,
                      check=unchanged("spin_0000.png", "spin_0001.png"), absent=(".hso",)))
    c.append(Case("control: turntable replaces old frames", "render", [good, *TINY, "--turntable", "2", "-o", "spin.exr"],
                  0, prepare=with_old("spin_0000.exr"), check=replaced("spin_0000.exr", "spin_0001.exr")))

    # Planted symlinks. The old temporary was .hso-tmp-PID.EXT: the shell plants that exact
    # name ($$ is the PID the tool keeps after exec), with other plausible ones, all pointing at
    # a victim outside the case.
    def plant_links(ext):
        names = " ".join('"%s"' % n for n in (".hso-tmp-$$.EXT", "out.EXT.tmp", ".out.EXT.tmp", ".out.EXT.hso-tmp",
                                                "out.EXT~", ".hso-tmp.EXT", ".out.EXT.hso-$$.tmp"))
        return 'for n in %s; do ln -s "$HSO_TEST_VICTIM" "$n" || exit 99; done' % names.replace("EXT", ext)

    def links_harmless(ext):
        def check(d, out, err):
            problems = []
            victim = victim_of(d)
            if read(victim) != VICTIM:
                problems.append("the victim file was written through a planted symlink")
            for n in os.listdir(d):
                p = os.path.join(d, n)
                if n == "out." + ext:
                    if os.path.islink(p) or read(p) == VICTIM:
                        problems.append("out.%s is a link or holds the victim's bytes" % ext)
                elif not (os.path.islink(p) and os.readlink(p) == victim):
                    problems.append("%s is no planted link (a temporary left behind?)" % n)
            if "out." + ext not in os.listdir(d):
                problems.append("out.%s was not written" % ext)
            return problems
        return check

    for ext in ("png", "exr"):
        c.append(Case("symlinks planted at plausible temporary names (.%s)" % ext, "render",
                      [good, *TINY, "-o", "out." + ext], 0, setup=plant_links(ext), check=links_harmless(ext)))

    # The output itself a symlink: rename replaces the link, never writes its target (decided
    # in tools/common/core/replace_file.h). A dangling link the same.
    def link_output(dangling):
        def prepare(d):
            os.symlink(victim_of(d) + (".missing" if dangling else ""), os.path.join(d, "out.png"))
        return prepare

    def victim_kept(d, out, err):
        problems = replaced("out.png")(d, out, err)
        if read(victim_of(d)) != VICTIM or os.path.exists(victim_of(d) + ".missing"):
            problems.append("the victim file was written through the output symlink")
        return problems

    c.append(Case("output is a symlink to another file: the link is replaced (as before; now decided)", "render", [good, *TINY, "-o", "out.png"],
                  0, prepare=link_output(False), check=victim_kept))
    c.append(Case("output is a dangling symlink: the link is replaced (as before)", "render", [good, *TINY, "-o", "out.png"], 0,
                  prepare=link_output(True), check=victim_kept))

    # Bad outputs fail before the volume is read: given a missing volume as well, the message
    # is about the output, not the volume.
    def early(name, out, rc, message, volume=missing, extra=(), prepare=None, names=()):
        c.append(Case(name, "render", [volume, *TINY, *extra, "-o", out], rc, message, prepare=prepare,
                      check=unchanged(*names), absent=(".hso", "no_such_volume")))

    early("output in a missing directory, checked first", "no/such/dir/out.png", 1,
          "no/such/dir/out.png: cannot write image (cannot create a file in no/such/dir: No such file or directory)")
    early("turntable in a missing directory, checked first", "no/dir/spin.png", 1, "no/dir/spin",
          extra=("--turntable", "2"))
    early("-o x.hdr (no RGBA), checked first", "x.hdr", 2, "x.hdr: the .hdr format cannot hold this 16x16 image of 4 channels")
    early("-o x.ppm (no RGBA), checked first", "x.ppm", 2, "x.ppm: the .ppm format cannot hold")
    early("-o x.sgi (no writing to memory), checked first", "x.sgi", 2, "cannot write .sgi files to memory")
    early("output onto a directory, checked first", "out.png", 1, "out.png: cannot move the finished image there",
          prepare=lambda d: os.mkdir(os.path.join(d, "out.png")), names=("out.png",))
    early("a turntable frame onto a directory, checked first", "spin.png", 1, "spin_0001.png: cannot move the finished",
          extra=("--turntable", "3"), prepare=lambda d: os.mkdir(os.path.join(d, "spin_0001.png")),
          names=("spin_0001.png",))
    c.append(Case("missing directory with a good volume: no render output, the user's path named", "render",
                  [good, "--size", "16x16", "--json", "-o", "gone/out.png"], 1, "gone/out.png: cannot write image",
                  check=lambda d, out, err: (["stdout holds %r" % out[:80]] if out else []) + unchanged()(d, out, err),
                  absent=(".hso",)))

    # hso-diff: headers that lie about the size, refused before allocating (RLIMIT_AS 1 GiB would
    # turn an allocation into a bad_alloc).
    def lying(name, width, height, color_type=6, bit_depth=8, message="its header claims a %dx%d image"):
        def prepare(d):
            write(os.path.join(d, "lie.png"), png(width, height, color_type, bit_depth))
            write(os.path.join(d, "ok.png"), rgba_png(16, 16, 7))
        c.append(Case(name, "diff", ["lie.png", "ok.png"], 1, message % (width, height) if "%" in message else message,
                      prepare=prepare, setup=address_limit, check=lambda d, o, e: [],
                      absent=("bad_alloc", "std::")))

    lying("PNG header claiming 65535x65535 RGBA", 65535, 65535)
    lying("PNG header claiming 32768x16384 RGBA (8 GiB as floats)", 32768, 16384)
    lying("PNG header claiming 16384x16384 RGBA (under the cap, not in 75 bytes)", 16384, 16384)
    lying("PNG header claiming 8192x8192 RGBA", 8192, 8192)
    lying("PNG header claiming 46000x46000 grey", 46000, 46000, color_type=0)
    lying("PNG header claiming 20000x20000 RGBA16", 20000, 20000, bit_depth=16)
    lying("PNG header claiming 1000000x1 grey", 1000000, 1, color_type=0, message="lie.png: ")

    def two_pngs(d):
        write(os.path.join(d, "a.png"), rgba_png(16, 16, 7))
        write(os.path.join(d, "b.png"), rgba_png(16, 16, 9))

    c.append(Case("control: hso-diff of two small PNGs under the 1 GiB limit", "diff", ["a.png", "b.png"], 0,
                  prepare=two_pngs, setup=address_limit,
                  check=lambda d, out, err: [] if b"256 of 256 pixels differ" in out else ["stdout: %r" % out]))
    c.append(Case("hso-diff of a FIFO: refused, not hung", "diff", ["fifo.png", "a.png"], 1,
                  "fifo.png: not a regular file (a FIFO)",
                  prepare=lambda d: (two_pngs(d), os.mkfifo(os.path.join(d, "fifo.png")))))
    c.append(Case("hso-diff --heatmap x.hdr: refused before the diff, nothing written", "diff",
                  ["a.png", "b.png", "--heatmap", "heat.hdr"], 2, "heat.hdr: the .hdr format cannot hold",
                  prepare=two_pngs,
                  check=lambda d, o, e: [] if sorted(os.listdir(d)) == ["a.png", "b.png"] else ["files: %s" % os.listdir(d)]))

    def heat_old(d):
        two_pngs(d)
        write(os.path.join(d, "heat.png"), OLD)

    def heat_kept(d, out, err):
        problems = [] if sorted(os.listdir(d)) == ["a.png", "b.png", "heat.png"] else ["files: %s" % os.listdir(d)]
        return problems + ([] if read(os.path.join(d, "heat.png")) == OLD else ["heat.png changed"])

    c.append(Case("hso-diff heat map write fails (ulimit -f): old heat map kept", "diff",
                  ["a.png", "b.png", "--heatmap", "heat.png"], 1, "heat.png: cannot write image (File too large)",
                  prepare=heat_old, setup=NO_FILE_BYTES, check=heat_kept))

    # --json with file names that are not UTF-8: strictly valid JSON (json.loads of the bytes
    # decodes them as UTF-8 and fails on anything else), each ill-formed part U+FFFD (what
    # Python's own decoder gives with errors="replace"); valid UTF-8 unchanged.
    names = [b"vol\xff", b"vol\xc0\xaf", b"vol\xed\xa0\x80", b"vol\xe2\x82", b"vol\xf4\x90\x80\x80", b"vol\x80x\xfe",
             "vol\u00e9\u20ac\U0001F600".encode("utf-8")]
    for stem in names:
        file_name = stem + b"_8x8x8_uint8.raw"

        def prepare(d, file_name=file_name):
            write(os.path.join(os.fsencode(d), file_name), ball(8))

        def parsed(d, out, err, file_name=file_name, stem=stem):
            try:
                doc = json.loads(out)
            except ValueError as e:
                return ["stdout is not valid JSON (%s): %r" % (e, out[:200])]
            want = file_name.decode("utf-8", "replace")
            problems = []
            if not doc.get("file", "").endswith(want):
                problems.append("file is %r, wanted it to end with %r" % (doc.get("file"), want))
            if doc.get("dataset") != stem.decode("utf-8", "replace"):
                problems.append("dataset is %r" % doc.get("dataset"))
            return problems

        valid = stem.decode("utf-8", "replace").encode("utf-8") == stem
        c.append(Case(("control: " if valid else "") + "--json with the file name %r" % file_name, "render",
                      [file_name, "--size", "16x16", "--json"], 0, prepare=prepare, check=parsed))

    def diff_names(d):
        two_pngs(d)
        os.rename(os.path.join(d, "a.png"), os.path.join(os.fsencode(d), b"a\xff.png"))

    def diff_json(d, out, err):
        try:
            doc = json.loads(out)
        except ValueError as e:
            return ["stdout is not valid JSON (%s): %r" % (e, out[:200])]
        return [] if doc.get("a") == "a\ufffd.png" else ["a is %r" % doc.get("a")]

    c.append(Case("hso-diff --json with a file name that is not UTF-8", "diff", [b"a\xff.png", "b.png", "--json"], 0,
                  prepare=diff_names, check=diff_json))
    return c


def run_case(case, tools, inputs, root, index):
    d = os.path.join(root, "case%03d" % index)
    os.mkdir(d)
    write(victim_of(d), VICTIM)
    if case.prepare:
        case.prepare(d)
    tool = tools[case.tool]
    argv = [tool] + [a.replace("{in}", inputs) if isinstance(a, str) else a for a in case.args]
    run = argv if not case.setup else ["/bin/sh", "-c", case.setup + ' && exec "$@"', "sh"] + argv
    env = dict(os.environ, HSO_TEST_VICTIM=victim_of(d))
    try:
        p = subprocess.run(run, cwd=d, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, timeout=60)
    except subprocess.TimeoutExpired:
        return ["timed out after 60 s (a hang?)"]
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
        last = err.strip().splitlines()[-1] if err.strip() else ""
        prefix = "hso-%s: " % case.tool
        if not last.startswith(prefix):
            problems.append("the last stderr line does not start with '%s'" % prefix)
        if case.message and case.message not in last:
            problems.append("the last stderr line lacks '%s'" % case.message)
    elif err.strip():
        problems.append("stderr is not empty")
    for fragment in case.absent:
        if fragment in err:
            problems.append("stderr holds '%s'" % fragment)
    if case.check:
        problems += case.check(d, p.stdout, err)
    if read(victim_of(d)) != VICTIM:
        problems.append("the case's victim file changed")
    if problems:
        problems.append("command: %s" % " ".join(os.fsdecode(a) for a in argv))
        problems.append("stderr: %s" % err.strip()[-600:])
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("hso_render")
    ap.add_argument("hso_diff")
    ap.add_argument("-j", type=int, default=2, help="cases run at once")
    ap.add_argument("--keep", action="store_true", help="keep the temporary directory")
    args = ap.parse_args()
    tools = {"render": os.path.abspath(args.hso_render), "diff": os.path.abspath(args.hso_diff)}
    root = tempfile.mkdtemp(prefix="hso-write-safety-")
    inputs = os.path.join(root, "inputs")
    os.mkdir(inputs)
    os.mkdir(os.path.join(root, "victims"))
    write(os.path.join(inputs, "ball_8x8x8_uint8.raw"), ball(8))
    full_disks, why_not = [], None
    for ext in ("png", "exr", "tif"):
        disk = os.path.join(root, "full-" + ext)
        why_not = mount_full_disk(disk)
        if why_not:
            print("note: ENOSPC cases skipped: cannot mount a tmpfs (%s); the ulimit -f cases stand in" % why_not)
            break
        full_disks.append(disk)
    selected = cases(None if sanitized(tools["diff"]) else ONE_GIB, full_disks)
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.j)) as pool:
        futures = [pool.submit(run_case, c, tools, inputs, root, i) for i, c in enumerate(selected)]
        for c, f in zip(selected, futures):
            problems = f.result()
            if problems:
                failed += 1
                print("FAIL: %s" % c.name)
                for line in problems:
                    print("    " + line)
            else:
                print("ok:   %s" % c.name)
    print("%d of %d cases passed" % (len(selected) - failed, len(selected)))
    for disk in full_disks:
        subprocess.run(["umount", disk])
    if not args.keep:
        shutil.rmtree(root, ignore_errors=True)
    else:
        print("kept %s" % root)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
