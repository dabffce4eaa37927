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
    with view.tf holding tf_text; returns the bytes of the view.png it writes."""
    import shlex
    argv = shlex.split(command)
    assert argv[0] == "hso-render", command
    with open(os.path.join(workdir, "view.tf"), "w") as f:
        f.write(tf_text)
    subprocess.run([hso_render, *argv[1:], "--quiet"], cwd=workdir, check=True, timeout=300)
    with open(os.path.join(workdir, "view.png"), "rb") as f:
        return f.read()
