#!/usr/bin/env python3
"""hso-view under hostile load (issue 27), measured: IDLE connections that send nothing, SLOW
ones that send a header byte every second, and a chunked POST of BODY_MB megabytes (with and
without the token), all at once; meanwhile a normal request (GET /api/status with the token) is
timed every 0.25 s, and the server's resident memory (VmRSS) is sampled. Prints the latencies
and the RSS growth over the idle server; exits 1 if a normal request took 1 s or more (or got
no answer) or the RSS grew by 20 MB or more. A measurement, not a CTest test: it takes
DURATION seconds and times things.

With --headers-mb N, one more connection sends N megabytes of header fields (1 KB each).

usage: view_load.py HSO_VIEW VOLUME [--idle 64] [--slow 64] [--body-mb 300] [--headers-mb 0]
       [--duration 20] [--extra-args "..."]"""
import argparse
import os
import re
import shlex
import socket
import statistics
import subprocess
import sys
import threading
import time


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))


def request_status(port, token, timeout):
    """Seconds a GET /api/status took, or None if it got no 200 within timeout."""
    t0 = time.monotonic()
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
            s.sendall(f"GET /api/status HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nX-HSO-Token: {token}\r\n"
                      "Connection: close\r\n\r\n".encode())
            data = b""
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    break
                data += chunk
    except OSError:
        return None
    return time.monotonic() - t0 if data.startswith(b"HTTP/1.1 200") else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("hso_view")
    ap.add_argument("volume")
    ap.add_argument("--idle", type=int, default=64)
    ap.add_argument("--slow", type=int, default=64)
    ap.add_argument("--body-mb", type=int, default=300)
    ap.add_argument("--headers-mb", type=int, default=0)
    ap.add_argument("--duration", type=float, default=20)
    ap.add_argument("--extra-args", default="")
    a = ap.parse_args()

    proc = subprocess.Popen([a.hso_view, a.volume, "--no-browser", "--port", "0", *shlex.split(a.extra_args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    m = re.search(r":(\d+)/\?token=([0-9a-f]{32})", proc.stdout.readline())
    if not m:
        proc.kill()
        sys.exit("hso-view printed no URL")
    port, token = int(m.group(1)), m.group(2)
    time.sleep(0.5)
    base = max(rss_kb(proc.pid) for _ in range(3))
    stop = threading.Event()
    sockets = []

    def idle():
        try:
            sockets.append(socket.create_connection(("127.0.0.1", port)))
        except OSError:
            pass

    def slow(n):
        line = f"GET /api/status HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nX-Slow-{n}: ".encode() + b"a" * 10000
        try:
            s = socket.create_connection(("127.0.0.1", port))
        except OSError:
            return
        for b in line:
            if stop.is_set():
                break
            try:
                s.send(bytes([b]))
            except OSError:  # the server gave up on it: come back, as an attacker would
                try:
                    s = socket.create_connection(("127.0.0.1", port))
                except OSError:
                    pass
            stop.wait(1.0)
        s.close()

    def chunked(with_token):
        sent = 0
        try:
            s = socket.create_connection(("127.0.0.1", port))
            head = (f"POST /api/frame HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: text/plain\r\n"
                    "Transfer-Encoding: chunked\r\n")
            if with_token:
                head += f"X-HSO-Token: {token}\r\n"
            s.sendall((head + "\r\n").encode())
            piece = b"%x\r\n" % (1 << 20) + b"0" * (1 << 20) + b"\r\n"
            while sent < a.body_mb << 20 and not stop.is_set():
                s.sendall(piece)
                sent += 1 << 20
        except OSError:
            pass
        results[f"chunked body sent ({'with' if with_token else 'without'} the token)"] = f"{sent >> 20} MiB"

    def many_headers():
        sent = 0
        try:
            s = socket.create_connection(("127.0.0.1", port))
            s.sendall(f"GET /api/status HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n".encode())
            while sent < a.headers_mb << 20 and not stop.is_set():
                s.sendall(b"X-Many-%d: %s\r\n" % (sent, b"b" * 1000))
                sent += 1024
        except OSError:
            pass
        results["header fields sent"] = f"{sent / (1 << 20):.2f} MiB"

    results = {}
    threads = [threading.Thread(target=idle) for _ in range(a.idle)]
    threads += [threading.Thread(target=slow, args=(n,)) for n in range(a.slow)]
    threads += [threading.Thread(target=chunked, args=(t,)) for t in ((False, True) if a.body_mb else ())]
    threads += [threading.Thread(target=many_headers)] if a.headers_mb else []
    for t in threads:
        t.daemon = True
        t.start()
    latencies, missed, peak = [], 0, base
    end = time.monotonic() + a.duration
    while time.monotonic() < end:
        took = request_status(port, token, timeout=5)
        if took is None:
            missed += 1
        else:
            latencies.append(took)
        peak = max(peak, rss_kb(proc.pid))
        time.sleep(0.25)
    stop.set()
    peak = max(peak, rss_kb(proc.pid))
    proc.terminate()
    proc.communicate(timeout=60)

    growth_mb = (peak - base) / 1024
    worst = max(latencies) if latencies else float("inf")
    print(f"view_load: {a.idle} idle + {a.slow} slow connections, {a.body_mb} MB chunked bodies, "
          f"{a.headers_mb} MB of headers, {a.duration:.0f} s")
    for k, v in results.items():
        print(f"view_load: {k}: {v}")
    print(f"view_load: normal requests: {len(latencies)} answered, {missed} not answered within 5 s")
    if latencies:
        print(f"view_load: latency median {statistics.median(latencies) * 1e3:.1f} ms, max {worst * 1e3:.1f} ms")
    print(f"view_load: server RSS {base / 1024:.1f} MB idle, peak {peak / 1024:.1f} MB: growth {growth_mb:.1f} MB")
    ok = missed == 0 and worst < 1.0 and growth_mb < 20
    print("view_load: " + ("PASS" if ok else "FAIL") + " (every normal request under 1 s, RSS growth under 20 MB)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
