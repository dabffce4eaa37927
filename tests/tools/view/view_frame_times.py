#!/usr/bin/env python3
"""Measures what a hso-view user waits for and what each request costs the server (not a test:
timings are noisy). Per dataset, FRAMES views of an orbit: each rung of the page's ladder (a
quarter of the size at four times the step as JPEG, half at twice as JPEG, the full frame as
PNG), the engine's render time, the whole round trip, the bytes sent and the server's CPU time
(its utime + stime from /proc, all threads), medians; the same for the other requests the page
makes (/api/info, /api/command, a slice pane, /api/voxel); and how long a new frame takes to
come back while a huge frame is in flight (the cancel path).

usage: view_frame_times.py HSO_VIEW DATA_DIR [DATASET ...] [--frames N] [--size S] [--step S]"""
import json
import os
import statistics
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_server import View  # noqa: E402

TICK = os.sysconf("SC_CLK_TCK")


def cpu_ms(pid):
    """The process's user + system CPU time so far, in ms (clock ticks: 10 ms steps)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) * 1000.0 / TICK


def measure(v, repeats, request):
    """Medians of (round trip ms, bytes, server CPU ms, render ms or None) over `repeats` calls of
    request(i) -> (status, headers, body); the CPU time is the total over the calls / repeats
    (one call is often below the 10 ms tick)."""
    trips, sizes, renders = [], [], []
    cpu0 = cpu_ms(v.proc.pid)
    for i in range(repeats):
        t0 = time.perf_counter()
        status, headers, body = request(i)
        trips.append((time.perf_counter() - t0) * 1e3)
        assert status == 200, (status, body[:200])
        sizes.append(len(body))
        if headers.get("X-HSO-Render-Ms"):
            renders.append(float(headers["X-HSO-Render-Ms"]))
    cpu = (cpu_ms(v.proc.pid) - cpu0) / repeats
    return (statistics.median(trips), statistics.median(sizes), cpu,
            statistics.median(renders) if renders else None)


def main():
    args = sys.argv[1:]
    opts = {"--frames": "9", "--size": "512", "--step": "0.5"}
    for k in list(opts):
        if k in args:
            i = args.index(k)
            opts[k] = args[i + 1]
            del args[i:i + 2]
    hso_view, data, datasets = os.path.abspath(args[0]), args[1], args[2:] or ["engine_256x256x128_uint8.raw.gz"]
    frames, size, step = int(opts["--frames"]), int(opts["--size"]), float(opts["--step"])
    print("| dataset | request | size | step | format | render ms | round trip ms | bytes | server CPU ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in datasets:
        with View(hso_view, os.path.join(data, name)) as v:
            info = json.loads(v.request("/api/info")[2])
            tf = "".join(" ".join(str(x) for x in p) + "\n" for p in info["initial"]["points"]).encode()

            def row(what, w, s, fmt, result):
                trip, nbytes, cpu, render = result
                print(f"| {info['name']} | {what} | {w} | {s} | {fmt} | {'' if render is None else f'{render:.1f}'} "
                      f"| {trip:.1f} | {nbytes:.0f} | {cpu:.1f} |")

            for what, k, fmt in [("frame, rung 1 (quarter)", 4, "jpeg"), ("frame, rung 2 (half)", 2, "jpeg"),
                                 ("frame, rung 3 (full)", 1, "png")]:
                w, s = max(16, size // k), min(64, step * k)
                result = measure(v, frames, lambda f: v.request(
                    f"/api/frame?az={f * 40}&el=20&w={w}&h={w}&step={s}&format={fmt}", body=tf))
                row(what, f"{w}²", s, fmt, result)
            row("/api/info", "", "", "json", measure(v, frames, lambda f: v.request("/api/info")))
            row("/api/command", "", "", "text", measure(v, frames, lambda f: v.request(f"/api/command?az={f}&w={size}&h={size}")))
            dims = info["dims"]
            for pane in info["panes"]:
                n = dims[pane["normal"]]
                lo, hi = info["value_min"], info["value_max"]
                row(f"/api/slice ({pane['name']})", f"{dims[pane['across']]}x{dims[pane['down']]}", "", "png",
                    measure(v, frames, lambda f: v.request(
                        f"/api/slice?pane={info['panes'].index(pane)}&index={(f * 7) % n}&lo={lo}&hi={hi}", body=b"")))
            row("/api/voxel", "", "", "json", measure(v, frames, lambda f: v.request(f"/api/voxel?x={f}&y={f}&z={f}")))
            # A 4096^2 frame at step 1/1024 (minutes of work) in flight, then a quarter-size rung.
            slow = threading.Thread(target=v.request, args=("/api/frame?w=4096&h=4096&step=0.0009765625", tf, True,
                                                             "text/plain", 900))
            slow.start()
            while not json.loads(v.request("/api/status")[2])["rendering"]:
                time.sleep(0.01)
            t0 = time.perf_counter()
            v.request(f"/api/frame?w={size // 4}&h={size // 4}&step={min(64, step * 4)}&format=jpeg", body=tf)
            print(f"\n{info['name']}: a quarter-size frame sent while a 4096² frame at step 1/1024 renders came "
                  f"back after {(time.perf_counter() - t0) * 1e3:.1f} ms")
            slow.join()


if __name__ == "__main__":
    main()
