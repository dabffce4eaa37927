#!/usr/bin/env python3
"""hso-view's HTTP side without a browser (issue 13): the token, the page's assets, frames equal
to hso-render's files byte for byte, bad requests refused with a message, a newer frame
cancelling the one in flight, clean shutdown with a frame in flight, a port in use.

usage: view_api_test.py HSO_VIEW HSO_RENDER DATA_DIR"""
import json
import os
import re
import sys
import subprocess
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_server import View, render_with_hso_render  # noqa: E402

TF = b"0 1 1 1 0\n90 1 0.8 0.6 0\n160 1 0.8 0.6 0.2\n255 1 1 1 0.6\n"
# Faint everywhere: nothing is skipped or terminated, so a big frame at a tiny step takes minutes.
SLOW_TF = b"0 1 1 1 0.0001\n255 1 1 1 0.0001\n"
SLOW_FRAME = "w=4096&h=4096&step=0.0009765625"

failures = []


def check(what, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + what + (f": {detail}" if detail and not ok else ""))
    if not ok:
        failures.append(what)


def wait_until(predicate, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.02)
    return False


def main():
    hso_view, hso_render, data = (os.path.abspath(a) for a in sys.argv[1:4])
    volume = os.path.join(data, "tooth_103x94x161_uint8.raw.gz")
    if not os.path.exists(volume):
        print(f"SKIP: {volume} is missing")
        return 77
    with View(hso_view, volume) as v, tempfile.TemporaryDirectory() as tmp:
        for path in ["/api/info", "/api/status", "/api/command?az=1"]:
            status, _, body = v.request(path, token=False)
            check(f"{path} without the token is refused", status == 403 and b"token" in body, f"{status} {body!r}")
        status, _, _ = v.request("/api/frame", body=TF, token=False)
        check("/api/frame without the token is refused", status == 403)

        status, headers, page = v.request("/", token=False)
        check("the page is served without the token", status == 200 and b"<script src=\"viewer.js\">" in page)
        csp = headers.get("Content-Security-Policy", "")
        check("the page forbids scripts from elsewhere", "script-src 'self'" in csp, csp)
        for asset in ["/", "/viewer.js", "/tf_editor.js", "/viewer.css"]:
            status, _, body = v.request(asset, token=False)
            refs = re.findall(rb"(?:src|href)=\"([^\"]*)\"", body)
            external = [r for r in refs if b":" in r or r.startswith(b"//")] + re.findall(rb"https?://", body)
            check(f"{asset} is served and loads nothing from elsewhere", status == 200 and not external,
                  f"{status} {external}")
        check("an unknown path is 404", v.request("/nothing.js", token=False)[0] == 404)

        status, _, body = v.request("/api/info")
        info = json.loads(body)
        check("/api/info describes the volume", status == 200 and info["dims"] == [103, 94, 161]
              and info["type"] == "uint8" and sum(b[2] for b in info["histogram"]) == 103 * 94 * 161,
              str(info.get("dims")))
        check("/api/info starts with the dataset's preset", info["initial"]["name"] == "tooth"
              and len(info["initial"]["points"]) >= 2, str(info["initial"]))

        # Frames are hso-render's files: the command the page shows writes the same bytes.
        for query in ["az=30&el=10&w=256&h=256",
                      "az=-47.25&el=33.5&dist=1.2&panx=0.1&pany=-0.05&w=300&h=200&step=0.25&shade=1"]:
            status, headers, png = v.request("/api/frame?" + query, body=TF)
            ok = status == 200 and headers["Content-Type"] == "image/png" and png[:8] == b"\x89PNG\r\n\x1a\n"
            check(f"frame {query} is a PNG", ok, f"{status} {png[:80]!r}")
            samples = int(headers.get("X-HSO-Samples", "0"))
            check(f"frame {query} reports its samples and time",
                  samples > 0 and float(headers.get("X-HSO-Render-Ms", "-1")) >= 0)
            status, _, command = v.request("/api/command?" + query)
            command = command.decode().strip()
            reference = render_with_hso_render(hso_render, command, TF.decode(), tmp)
            check(f"frame {query} equals `{command}` byte for byte", ok and png == reference,
                  f"{len(png)} vs {len(reference)} bytes")
        status, headers, jpeg = v.request("/api/frame?az=10&w=128&h=96&format=jpeg", body=TF)
        check("a JPEG frame", status == 200 and headers["Content-Type"] == "image/jpeg" and jpeg[:2] == b"\xff\xd8",
              f"{status} {jpeg[:40]!r}")

        for query, body, code, fragment in [
                ("zoom=2", TF, 400, "unknown parameter 'zoom'"),
                ("az=1&az=2", TF, 400, "more than once"),
                ("w=5000", TF, 400, "parameter 'w': 5000 is outside"),
                ("step=0", TF, 400, "parameter 'step'"),
                ("az=nan", TF, 400, "is not a number"),
                ("format=gif", TF, 400, "is not png or jpeg"),
                ("shade=yes", TF, 400, "parameter 'shade'"),
                ("", b"0 1 1 1 0\n10 1 1 1 2\n", 400, "transfer function"),
                ("", b"", 400, "transfer function")]:
            status, _, text = v.request("/api/frame?" + query, body=body)
            check(f"frame {query or 'with a bad function'} {body[:24]!r} is refused",
                  status == code and fragment.encode() in text, f"{status} {text!r}")
        status, _, text = v.request("/api/frame?az=1", body=b"az=2", content_type="application/x-www-form-urlencoded")
        check("a form body is refused", status == 415, f"{status} {text!r}")
        status, _, _ = v.request("/api/frame", body=b"x" * (2 << 20))
        check("a body over the 1 MiB cap is refused", status == 413, str(status))

        # A newer frame cancels the one in flight (its render stops at the next ray).
        slow = {}
        worker = threading.Thread(target=lambda: slow.update(
            r=v.request("/api/frame?" + SLOW_FRAME, body=SLOW_TF, timeout=600)))
        worker.start()
        rendering = wait_until(lambda: json.loads(v.request("/api/status")[2])["rendering"], 60)
        check("the slow frame is rendering", rendering)
        t0 = time.monotonic()
        status, _, _ = v.request("/api/frame?w=64&h=64", body=TF)
        worker.join(120)
        took = time.monotonic() - t0
        check("the newer frame is rendered", status == 200, str(status))
        check("the frame in flight was superseded", not worker.is_alive() and slow["r"][0] == 204
              and slow["r"][1].get("X-HSO-Superseded") == "1",
              str(slow.get("r", ("still running",))[0]))
        stat = json.loads(v.request("/api/status")[2])
        check("the status counts it", stat["superseded"] >= 1 and not stat["rendering"], str(stat))
        print(f"     (the newer frame came back {took:.2f} s after it was sent)")

        # Shutting down with a frame in flight: the render is cancelled, the exit is clean.
        worker = threading.Thread(target=lambda: slow.update(
            r=v.request("/api/frame?" + SLOW_FRAME, body=SLOW_TF, timeout=600)))
        worker.start()
        wait_until(lambda: json.loads(v.request("/api/status")[2])["rendering"], 60)
        code, seconds, out, err = v.stop(timeout=60)
        worker.join(60)
        check("SIGTERM during a frame stops hso-view cleanly", code == 0 and "stopped" in out and err == "",
              f"exit {code} after {seconds:.1f} s, {out!r} {err!r}")

    # A port in use, a second instance: a message, exit 1.
    with View(hso_view, volume) as first:
        r = subprocess.run([hso_view, volume, "--no-browser", "--port", str(first.port)],
                           capture_output=True, text=True, timeout=60)
        check("a port in use is refused with a message", r.returncode == 1
              and f"cannot listen on 127.0.0.1:{first.port} (in use?" in r.stderr, f"{r.returncode} {r.stderr!r}")
    with View(hso_view, volume, "--bind", "0.0.0.0") as wide:
        status, _, _ = wide.request("/api/status")
        code, _, out, err = wide.stop()
        check("--bind 0.0.0.0 warns", status == 200 and "warning: listening on 0.0.0.0" in err, err)
    for args, fragment in [([os.path.join(data, "missing_8x8x8_uint8.raw")], "cannot open"),
                           ([volume, "--port", "70000"], "--port"),
                           ([volume, "--tf", "no-such-preset"], "no-such-preset"),
                           ([volume, "--bind", "203.0.113.1", "--port", "0"], "cannot listen on 203.0.113.1")]:
        r = subprocess.run([hso_view, *args, "--no-browser"], capture_output=True, text=True, timeout=60)
        check(f"hso-view {' '.join(args[1:]) or args[0]} fails with a message",
              r.returncode != 0 and fragment in r.stderr, f"{r.returncode} {r.stderr!r}")

    print(f"{len(failures)} failures" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
