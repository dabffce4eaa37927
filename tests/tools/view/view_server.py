"""Starting hso-view for a test and talking to it: the URL it prints, its token, requests."""
import os
import re
import subprocess
import time
import urllib.error
import urllib.request


class View:
    """hso-view VOLUME --no-browser --port 0, stopped (SIGTERM) when the test leaves."""

    def __init__(self, hso_view, volume, *args):
        self.proc = subprocess.Popen([hso_view, volume, "--no-browser", "--port", "0", *args],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()  # printed once the socket listens
        m = re.search(r"http://(?:[^/\s]+):(\d+)/\?token=([0-9a-f]{32})", line)
        if not m:
            self.proc.kill()
            raise AssertionError(f"hso-view printed no URL: {line!r} {self.proc.stderr.read()!r}")
        # Requests go to the loopback address whatever address hso-view listens on.
        self.url, self.port, self.token = m.group(0), int(m.group(1)), m.group(2)
        self.base = f"http://127.0.0.1:{self.port}"

    def request(self, path, body=None, token=True, content_type="text/plain", timeout=120):
        """(status, headers, bytes) of GET path, or POST body when body is given."""
        headers = {"X-HSO-Token": self.token} if token else {}
        if body is not None:
            headers["Content-Type"] = content_type
        req = urllib.request.Request(self.base + path, data=body, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return r.status, r.headers, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.headers, e.read()

    def stop(self, timeout=30):
        """SIGTERM; returns (exit code, seconds it took, stdout, stderr)."""
        t0 = time.monotonic()
        self.proc.terminate()
        out, err = self.proc.communicate(timeout=timeout)
        return self.proc.returncode, time.monotonic() - t0, out, err

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()


def render_with_hso_render(hso_render, command, tf_text, workdir):
    """Runs the page's hso-render command (its first word replaced by the binary) in workdir,
    with the file its --tf (or --labels) names holding tf_text; returns the bytes of the PNG
    its -o names."""
    import shlex
    argv = shlex.split(command)
    assert argv[0] == "hso-render", command
    table = argv[argv.index("--labels" if "--labels" in argv else "--tf") + 1]
    with open(os.path.join(workdir, table), "w") as f:
        f.write(tf_text)
    subprocess.run([hso_render, *argv[1:], "--quiet"], cwd=workdir, check=True, timeout=300,
                   stderr=subprocess.PIPE)
    with open(os.path.join(workdir, argv[argv.index("-o") + 1]), "rb") as f:
        return f.read()


def png_pixels(data):
    """(width, height, channels, rows) of an 8-bit greyscale, RGB or RGBA PNG, rows as bytes:
    enough of a decoder to look at the pictures the tests get (no PIL needed)."""
    import struct
    import zlib
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, idat, width = 8, b"", None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (0, 2, 6), (depth, colour)
            channels = {0: 1, 2: 3, 6: 4}[colour]
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw, stride, rows, previous = zlib.decompress(idat), width * channels, [], bytearray(width * channels)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = previous[i], previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows
