#!/usr/bin/env python3
"""Measures what a hso-view user waits for (not a test: timings are noisy): per dataset, the
preview frame (half size, twice the step, JPEG) and the full frame (PNG) of an orbit, the
engine's render time and the whole round trip, medians over FRAMES views; and how long a new
frame takes to come back while a huge frame is in flight (the cancel path).

usage: view_frame_times.py HSO_VIEW DATA_DIR [DATASET ...] [--frames N] [--size S] [--step S]"""
import json
import os
import statistics
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_server import View  # noqa: E402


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
    print("| dataset | frame | size | step | format | render ms (median) | round trip ms (median) |")
    print("|---|---|---|---|---|---|---|")
    for name in datasets:
        with View(hso_view, os.path.join(data, name)) as v:
            info = json.loads(v.request("/api/info")[2])
            tf = "".join(" ".join(str(x) for x in p) + "\n" for p in info["initial"]["points"]).encode()
            for kind, w, s, fmt in [("preview", size // 2, min(64, step * 2), "jpeg"), ("full", size, step, "png")]:
                render, trip = [], []
                for f in range(frames):
                    q = f"az={f * 40}&el=20&w={w}&h={w}&step={s}&format={fmt}"
                    t0 = time.perf_counter()
                    status, headers, _ = v.request("/api/frame?" + q, body=tf)
                    trip.append((time.perf_counter() - t0) * 1e3)
                    assert status == 200, status
                    render.append(float(headers["X-HSO-Render-Ms"]))
                print(f"| {info['name']} | {kind} | {w}² | {s} | {fmt} | {statistics.median(render):.1f} "
                      f"| {statistics.median(trip):.1f} |")
            # A 4096^2 frame at step 1/1024 (minutes of work) in flight, then a preview.
            slow = threading.Thread(target=v.request, args=("/api/frame?w=4096&h=4096&step=0.0009765625", tf, True,
                                                             "text/plain", 900))
            slow.start()
            while not json.loads(v.request("/api/status")[2])["rendering"]:
                time.sleep(0.01)
            t0 = time.perf_counter()
            v.request(f"/api/frame?w={size // 2}&h={size // 2}&step={min(64, step * 2)}&format=jpeg", body=tf)
            print(f"\n{info['name']}: a preview sent while a 4096² frame at step 1/1024 renders came back after "
                  f"{(time.perf_counter() - t0) * 1e3:.1f} ms")
            slow.join()


if __name__ == "__main__":
    main()
