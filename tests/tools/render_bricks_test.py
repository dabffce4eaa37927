"""hso-render --max-memory / --bricks (issue 30): a volume rendered brick by brick in one
process equals the whole render within the bound hso-render-mpi is held to; the bricks share
out the whole render's lattice points (and, cut on even voxels, its samples); a volume larger
than the limit renders with the process's own peak (getrusage, reported in --json) under the
limit plus the images; the work balance is reported, and the work cut reaches it; compressed
input is decoded once into a temporary file that is gone afterwards; bad requests get a
message and no image.

usage: render_bricks_test.py TOOLS_DIR [DATA_DIR]"""

import glob
import json
import os
import subprocess
import sys
import tempfile

# The largest RGBA32F difference allowed against the whole render: hso-render-mpi's
# (tests/tools/render_mpi_test.sh, docs/MPI.md "Exactness"); the same bricks, the same engine.
BOUND = 5e-4

tools = os.path.abspath(sys.argv[1])
data = sys.argv[2] if len(sys.argv) > 2 else ""
failures = []


def check(what, ok, detail=""):
    if not ok:
        failures.append(what)
        print(f"FAIL: {what} {detail}", file=sys.stderr)


def run(*args, **kw):
    return subprocess.run(list(args), capture_output=True, text=True, timeout=300, **kw)


def render(*args):
    """hso-render ARGS --json: the parsed report (the run must succeed)."""
    r = run(f"{tools}/hso-render", *args, "--json")
    if r.returncode != 0:
        raise RuntimeError(f"hso-render {' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def max_error(a, b):
    r = run(f"{tools}/hso-diff", a, b)
    for part in r.stdout.split(","):
        if "max error" in part:
            return float(part.split()[2])
    raise RuntimeError(f"hso-diff {a} {b}: {r.stdout} {r.stderr}")


def write_raw(path, dims, voxel_bytes_of_slice):
    with open(path, "wb") as f:
        for z in range(dims[2]):
            f.write(voxel_bytes_of_slice(z))


def ball_slices(dims, value=200):
    """A ball filling most of the box, a shell of rising values, and a second small ball (so the
    work is uneven across the volume): uint8, one z slice at a time."""
    import numpy as np
    y, x = np.mgrid[0:dims[1], 0:dims[0]]
    cx, cy, cz, r = dims[0] * 0.45, dims[1] * 0.5, dims[2] * 0.5, min(dims) * 0.4

    def slice_of(z):
        d2 = (x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2
        v = np.where(d2 < r * r, value - 120 * np.sqrt(d2) / r, 0)
        small = (x - dims[0] * 0.85) ** 2 + (y - cy) ** 2 + (z - cz) ** 2 < (r * 0.2) ** 2
        return np.where(small, 250, v).astype(np.uint8).tobytes()
    return slice_of


def main():
    try:
        import numpy  # noqa: F401 (the generated volumes)
    except ImportError:
        print("render_bricks: NumPy is missing; skipped")
        return 77
    work = tempfile.mkdtemp(prefix="hso-bricks-")
    os.environ["TMPDIR"] = work  # the decoded copies go here, so the test sees them go
    os.chdir(work)

    # A 61x47x53 uint8 volume, stored and gzip-compressed (odd dims: cuts that cannot all be even).
    dims = (61, 47, 53)
    write_raw("ball_61x47x53_uint8.raw", dims, ball_slices(dims))
    subprocess.run(["gzip", "-k", "-9", "ball_61x47x53_uint8.raw"], check=True)
    scenes = [("plain", "ball_61x47x53_uint8.raw", []),
              ("shaded-ortho", "ball_61x47x53_uint8.raw.gz", ["--shade", "--ortho", "--azimuth", "70", "--elevation", "-30"]),
              ("no-accel", "ball_61x47x53_uint8.raw", ["--accel", "none", "--no-jitter", "--azimuth", "90", "--elevation", "0"])]
    # The shared dataset's scene, or a skip (exit 77 below): the generated ones still run first.
    missing_data = not (data and os.path.exists(f"{data}/tooth_103x94x161_uint8.raw.gz"))
    if missing_data:
        print(f"render_bricks: tooth_103x94x161_uint8.raw.gz is not in '{data}'; its scene is skipped")
    else:
        scenes.append(("tooth", f"{data}/tooth_103x94x161_uint8.raw.gz", ["--azimuth", "200"]))
    for name, volume, extra in scenes:
        whole = render(volume, "--size", "96x80", "--termination", "1", *extra, "-o", f"{name}-whole.exr")
        for bricks, cut in ((2, "voxels"), (3, "work"), (8, "work")):
            tag = f"{name}, {bricks} bricks cut by {cut}"
            out = f"{name}-{bricks}-{cut}.exr"
            b = render(volume, "--size", "96x80", "--bricks", str(bricks), "--cut", cut, *extra, "-o", out)
            err = max_error(f"{name}-whole.exr", out)
            print(f"render_bricks: {tag}: max error {err:g}, work balance {b['work_balance']:.3f}")
            check(f"{tag}: within {BOUND} of the whole render", err <= BOUND, f"({err:g})")
            check(f"{tag}: {bricks} bricks", b["brick_count"] == bricks and len(b["bricks"]) == bricks)
            check(f"{tag}: termination 1 by default", b["settings"]["termination"] == 1)
            samples = [x["samples"] for x in b["bricks"]]
            check(f"{tag}: the bricks' samples are the total", sum(samples) == b["stats"]["samples"])
            check(f"{tag}: balance is smallest over largest",
                  abs(b["work_balance"] - min(samples) / max(samples)) < 1e-6)
            if whole["stats"]["terminated"] == 0:
                check(f"{tag}: lattice points add up", b["stats"]["lattice_points"] == whole["stats"]["lattice_points"])
                # Each brick's octree skips on its own; cut on even voxels its leaves are the
                # whole volume's, so the samples add up too (uint8: the same bins).
                even = all(x["owned"][2 * a] % 2 == 0 for x in b["bricks"] for a in range(3))
                if even or "none" in extra:
                    check(f"{tag}: samples add up", b["stats"]["samples"] == whole["stats"]["samples"],
                          f"({b['stats']['samples']} against {whole['stats']['samples']})")
            check(f"{tag}: the copy is gone", not glob.glob(os.path.join(work, "hso-decoded-*")))
            if volume.endswith(".gz"):
                check(f"{tag}: decoded once into a copy", b["compressed_input"]["decoded_copy"] and
                      b["compressed_input"]["copy_bytes"] == b["dims"][0] * b["dims"][1] * b["dims"][2])
    # One brick is the whole volume: bit for bit.
    render("ball_61x47x53_uint8.raw", "--size", "64x64", "--bricks", "1", "-o", "one.exr")
    render("ball_61x47x53_uint8.raw", "--size", "64x64", "--termination", "1", "-o", "one-whole.exr")
    check("one brick: bit for bit", max_error("one.exr", "one-whole.exr") == 0)

    # The work cut balances what the voxel cut does not: the small bright ball holds work the
    # big one's share of voxels does not say; on the tooth it reaches the target of 0.9.
    by_voxels = render("ball_61x47x53_uint8.raw", "--size", "96x80", "--bricks", "4", "--cut", "voxels")
    by_work = render("ball_61x47x53_uint8.raw", "--size", "96x80", "--bricks", "4", "--cut", "work")
    print(f"render_bricks: ball, 4 bricks, work balance by voxels {by_voxels['work_balance']:.3f}, "
          f"by work {by_work['work_balance']:.3f} (estimated {by_work['estimated_balance']:.3f})")
    check("work cut: better than the voxel cut", by_work["work_balance"] > by_voxels["work_balance"])
    check("work cut: each brick's estimate reported", all(x["estimated_work"] > 0 for x in by_work["bricks"]))
    if len(scenes) > 3:
        for bricks in (2, 4, 8):
            b = render(scenes[3][1], "--size", "256x256", "--bricks", str(bricks), "--cut", "work")
            print(f"render_bricks: tooth 256x256, {bricks} bricks cut by work: balance {b['work_balance']:.3f}")
            check(f"tooth, {bricks} bricks: work balance at least 0.9", b["work_balance"] >= 0.9)

    # A volume larger than the limit: 40 MiB of voxels (plus 13 MiB of engine) under a limit
    # that leaves 16 MiB for a brick beyond what the process holds before any (measured first:
    # mostly the libraries OpenImageIO maps, about 130 MB here).
    baseline = render("ball_61x47x53_uint8.raw", "--size", "64x64", "--max-memory", "4GiB")["memory_bytes"]["baseline"]
    big = (344, 344, 344)
    write_raw("big_344x344x344_uint8.raw", big, ball_slices(big))
    limit = baseline + (24 << 20)
    b = render("big_344x344x344_uint8.raw", "--size", "64x64", "--max-memory", str(limit), "-o", "big.png")
    m = b["memory_bytes"]
    print(f"render_bricks: 344^3 under --max-memory {limit}: {b['brick_count']} bricks, largest {m['largest_brick']}"
          f" bytes, peak resident {m['peak_resident']} (limit plus images {limit + m['images']})")
    check("big: does not fit the limit whole", 344 ** 3 > m["brick_budget"])
    check("big: several bricks", b["brick_count"] >= 3)
    check("big: each brick within its budget", m["largest_brick"] <= m["brick_budget"])
    check("big: peak resident under the limit plus the images", 0 < m["peak_resident"] <= limit + m["images"])
    check("big: the image written", os.path.getsize("big.png") > 0)

    # Refusals: a message, the exit code, no image.
    def refused(code, fragment, *args):
        r = run(f"{tools}/hso-render", *args)
        check(f"refused ({' '.join(args)}): exit {code}", r.returncode == code, f"(exit {r.returncode}: {r.stderr})")
        check(f"refused ({' '.join(args)}): says '{fragment}'", fragment in r.stderr, f"({r.stderr.strip()})")
    refused(2, "leaves nothing for the voxels", "ball_61x47x53_uint8.raw", "--max-memory", "1MiB", "-o", "never.png")
    refused(1, "the largest needs", "big_344x344x344_uint8.raw", "--max-memory", str(limit), "--bricks", "2",
            "-o", "never.png")
    refused(2, "is not a size", "ball_61x47x53_uint8.raw", "--max-memory", "12XB", "-o", "never.png")
    refused(2, "not available with --max-memory", "ball_61x47x53_uint8.raw", "--bricks", "2", "--mode", "mip",
            "-o", "never.png")
    refused(2, "not available with --max-memory", "ball_61x47x53_uint8.raw", "--bricks", "2", "--turntable", "4",
            "-o", "never.png")
    refused(2, "is for brick rendering", "ball_61x47x53_uint8.raw", "--cut", "work", "-o", "never.png")
    refused(1, "not a directory", "ball_61x47x53_uint8.raw.gz", "--bricks", "2", "--temp-dir", "ball_61x47x53_uint8.raw",
            "-o", "never.png")
    os.mkdir("stack")
    refused(1, "box reads are not supported", "stack", "--bricks", "2", "-o", "never.png")
    check("no image from a refused run", not os.path.exists("never.png"))

    subprocess.run(["rm", "-rf", work])
    print(f"render_bricks: {len(failures)} failed")
    return 1 if failures else 77 if missing_data else 0


if __name__ == "__main__":
    sys.exit(main())
