"""Runs every shell (```sh) and CMake (```cmake) block of README.md, and its Python blocks, as
written, so none can go stale (issue 28). A block runs with bash -euo pipefail in a scratch
checkout: every top-level entry of the source tree linked in, `build` linked to the suite's build
tree, ../shared/data to the datasets, and HOME a scratch directory (so ~/.venvs, ~/.local and the
files a block writes stay in the scratch). The HTML comment right above a block says how it runs
when it needs more than that:

  <!-- readme-test: checkout -->       it configures ./build: run in the checkout itself, when the
                                       suite's build tree is ./build (else skipped); files it adds
                                       to the checkout are removed afterwards
  <!-- readme-test: server -->         it starts hso-view: started, its URL fetched, stopped (SIGINT)
  <!-- readme-test: output below -->   run as written; each line of the next plain ``` block must be
                                       a line of its output
  <!-- readme-test: cmake-project -->  a CMake snippet: the CMakeLists.txt of a project building the
                                       C quick start against the prefix the Installing block fills
  <!-- readme-test: venv -->           the Python package installed into a venv (the Python kind)
  <!-- readme-test: python -->         Python run by that venv, beside a small CT NIfTI scan.nii.gz
  <!-- readme-test: skip: REASON -->   not run, for REASON
  <!-- readme-test: when: COMMAND -- REASON -->  run as written if COMMAND succeeds, else skipped
  <!-- test-command -->                README's test command: it is what runs this test

Blocks that call apt-get need root (or sudo without a password) and the network; blocks that
call mpirun need a build configured with -DHSO_BUILD_MPI=ON (running them would otherwise turn
it on in the suite's build tree). Without those they are skipped, with the reason printed.

usage: readme_blocks_test.py SOURCE_DIR BUILD_DIR DATA_DIR [--kind shell|python]
  --kind shell (default): the shell and CMake blocks; python: the venv and Python blocks (they
  need libhso.so: a build with -DHSO_BUILD_SHARED=ON, whose libraries setup.py then takes as
  they are, HSO_BUILT_TREE, instead of building them again)."""

import gzip
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request

TIMEOUT = 900  # seconds one block may take (the slowest, the MPI block, takes well under a minute)


def blocks(readme):
    """(line, language, directive, text) of each fenced block, directive from the comment above
    (a plain ``` block has the language "")."""
    lines = open(readme, encoding="utf-8").read().split("\n")
    out, i = [], 0
    while i < len(lines):
        m = re.match(r"^```(\w*)\s*$", lines[i])
        if not m:
            i += 1
            continue
        start = i
        j = i + 1
        while j < len(lines) and lines[j] != "```":
            j += 1
        above = next((lines[k] for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        d = re.match(r"^<!-- (readme-test: (.*)|test-command) -->$", above.strip())
        directive = (d.group(2) if d.group(2) is not None else "test-command") if d else ""
        out.append((start + 1, m.group(1), directive, "\n".join(lines[start + 1:j])))
        i = j + 1
    return out


def can_be_root():
    return os.geteuid() == 0 or subprocess.run(["sudo", "-n", "true"], capture_output=True).returncode == 0


def have_network():
    try:
        socket.getaddrinfo("deb.debian.org", 80)
        return True
    except OSError:
        return False


def cache_value(build, name):
    try:
        with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8") as f:
            for line in f:
                if line.startswith(name + ":"):
                    return line.split("=", 1)[1].strip()
    except OSError:
        pass
    return ""


def write_scan(path):
    """A 24 x 20 x 16 CT-like NIfTI-1 (int16 HU, sform: x to the left, y to the back, z up,
    0.9 x 0.8 x 1.5 mm) for the Python blocks' scan.nii.gz."""
    dims = (24, 20, 16)
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, *dims, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 4, 16)
    struct.pack_into("<8f", h, 76, 1, 0.9, 0.8, 1.5, 1, 1, 1, 1)
    struct.pack_into("<fff", h, 108, 352, 1, 0)
    struct.pack_into("<hh", h, 252, 0, 1)
    struct.pack_into("<12f", h, 280, -0.9, 0, 0, 10, 0, -0.8, 0, 8, 0, 0, 1.5, -12)
    h[344:348] = b"n+1\0"
    values = []
    for z in range(dims[2]):
        for y in range(dims[1]):
            for x in range(dims[0]):
                r2 = (x - 11.5) ** 2 + (y - 9.5) ** 2 + ((z - 7.5) * 1.6) ** 2
                values.append(800 if 40 < r2 < 70 else (40 if r2 <= 40 else -1000))
    with gzip.open(path, "wb") as f:
        f.write(bytes(h) + struct.pack(f"<{len(values)}h", *values))


class Runner:
    def __init__(self, source, build, data):
        self.source, self.build, self.data = source, build, data
        self.scratch = tempfile.mkdtemp(prefix="hso-readme-")
        self.home = os.path.join(self.scratch, "home")
        self.checkout = os.path.join(self.scratch, "checkout")
        os.makedirs(self.home)
        os.makedirs(self.checkout)
        for name in os.listdir(source):
            if name not in ("build", ".git"):
                os.symlink(os.path.join(source, name), os.path.join(self.checkout, name))
        os.symlink(build, os.path.join(self.checkout, "build"))
        os.makedirs(os.path.join(self.scratch, "shared"))
        os.symlink(data, os.path.join(self.scratch, "shared", "data"))
        self.env = dict(os.environ, HOME=self.home, DEBIAN_FRONTEND="noninteractive")
        self.env.pop("PYTHONPATH", None)
        self.venv_ready = False

    def close(self):
        shutil.rmtree(self.scratch, ignore_errors=True)

    def bash(self, text, cwd, env=None):
        return subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=cwd, env=env or self.env,
                              capture_output=True, text=True, timeout=TIMEOUT)

    def needs(self, text):
        """Why a block cannot run here, or ""."""
        if "apt-get" in text and not can_be_root():
            return "it runs apt-get, which needs root or sudo without a password"
        if "apt-get" in text and not have_network():
            return "it runs apt-get, and deb.debian.org cannot be resolved (no network)"
        if "mpirun" in text and cache_value(self.build, "HSO_BUILD_MPI") not in ("ON", "TRUE", "1"):
            return ("it builds and runs hso-render-mpi, and this build tree is configured without "
                    "-DHSO_BUILD_MPI=ON (the block would turn it on here; CI builds with it and runs the block)")
        return ""

    def run(self, line, language, directive, text, expected_output=""):
        """None if the block ran and passed, else (skipped?, message). expected_output: the plain
        block after an "output below" one."""
        if directive == "test-command":
            return True, "README's test command: it is the command that runs this test"
        if directive.startswith("skip:"):
            return True, directive[len("skip:"):].strip()
        if directive.startswith("when:"):
            condition, _, reason = directive[len("when:"):].partition(" -- ")
            if self.bash(condition, self.checkout).returncode != 0:
                return True, reason.strip()
            directive = ""
        why = self.needs(text)
        if why:
            return True, why
        if directive == "checkout":
            return self.run_in_checkout(text)
        if directive == "server":
            return self.run_server(text)
        if directive == "cmake-project":
            return self.run_cmake_project(text)
        if directive == "venv":
            return self.run_venv(text)
        if directive == "python":
            return self.run_python(text)
        if language != "sh":
            return False, f"a ```{language} block without a readme-test directive: say how it runs"
        r = self.bash(text, self.checkout)
        if r.returncode != 0:
            return False, f"exit {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-4000:]}"
        if directive == "output below":
            printed = set(r.stdout.split("\n"))
            missing = [l for l in expected_output.split("\n") if l.strip() and l not in printed]
            if missing:
                return False, "README shows lines the command does not print:\n  " + "\n  ".join(missing)
        return None

    def run_in_checkout(self, text):
        if os.path.realpath(self.build) != os.path.realpath(os.path.join(self.source, "build")):
            return True, f"it configures ./build of the checkout, and this suite's build tree is {self.build}"
        before = set(os.listdir(self.source))
        try:
            r = self.bash(text, self.source)
        finally:
            for name in set(os.listdir(self.source)) - before:
                path = os.path.join(self.source, name)
                if name.startswith("build"):
                    continue  # build-icet (IceT unpacked) stays, as the README leaves it
                if os.path.isdir(path) and not os.path.islink(path):
                    shutil.rmtree(path)
                else:
                    os.unlink(path)
        return None if r.returncode == 0 else (False, f"exit {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-4000:]}")

    def run_server(self, text):
        p = subprocess.Popen(["bash", "-euo", "pipefail", "-c", "exec " + text.strip()], cwd=self.checkout,
                             env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
        try:
            url, deadline = None, time.time() + 120
            while time.time() < deadline and url is None:
                out = p.stdout.readline()
                if not out:
                    break
                m = re.search(r"(http://\S+/\?token=\S+)", out)
                url = m.group(1) if m else None
            if url is None:
                p.kill()
                err = p.stderr.read()
                if "in use" in err:
                    return True, "hso-view's port (8080) is in use on this machine"
                return False, "hso-view printed no URL: " + err[-2000:]
            with urllib.request.urlopen(url, timeout=30) as page:
                body = page.read().decode(errors="replace")
            if page.status != 200 or "<html" not in body.lower():
                return False, f"{url}: status {page.status}, no page"
            os.killpg(p.pid, signal.SIGINT)
            code = p.wait(timeout=30)
            return None if code == 0 else (False, f"hso-view exited {code} on SIGINT: {p.stderr.read()[-2000:]}")
        finally:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()

    def prefix(self):
        """The prefix the Installing block installs into (~/.local), filled from the build tree if
        that block could not run here."""
        prefix = os.path.join(self.home, ".local")
        if not os.path.isdir(os.path.join(prefix, "lib", "cmake", "hso")):
            subprocess.run(["cmake", "--install", self.build, "--prefix", prefix], check=True, capture_output=True)
        return prefix

    def run_cmake_project(self, text):
        readme = open(os.path.join(self.source, "README.md"), encoding="utf-8").read()
        quick_start = re.search(r"<!-- c-quick-start -->\s*```c\n(.*?)\n```", readme, re.S).group(1)
        project = os.path.join(self.scratch, "app")
        os.makedirs(project, exist_ok=True)
        with open(os.path.join(project, "app.c"), "w") as f:
            f.write(quick_start + "\n")
        with open(os.path.join(project, "CMakeLists.txt"), "w") as f:
            f.write("cmake_minimum_required(VERSION 3.16)\nproject(app C)\nadd_executable(app app.c)\n" + text + "\n")
        steps = (["cmake", "-S", project, "-B", os.path.join(project, "build"), f"-DCMAKE_PREFIX_PATH={self.prefix()}"],
                 ["cmake", "--build", os.path.join(project, "build")], [os.path.join(project, "build", "app")])
        for step in steps:
            r = subprocess.run(step, env=self.env, capture_output=True, text=True, timeout=TIMEOUT)
            if r.returncode != 0:
                return False, f"{' '.join(step)}: exit {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-2000:]}"
        return None if r.stdout.startswith("rendered 256x256:") else (False, "the app printed " + r.stdout)

    def run_venv(self, text):
        if not os.path.exists(os.path.join(self.build, "engine", "libhso.so")):
            return True, ("it installs the Python package, whose libhso.so this build tree does not have "
                          "(configure with -DHSO_BUILD_SHARED=ON; CI's Python step builds and tests the wheel)")
        env = dict(self.env, HSO_BUILT_TREE=self.build)
        r = self.bash(text, self.checkout, env)
        self.venv_ready = r.returncode == 0
        return None if self.venv_ready else (False, f"exit {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-4000:]}")

    def run_python(self, text):
        python = os.path.join(self.home, ".venvs", "hso", "bin", "python")
        if not self.venv_ready:
            return True, "the venv block above did not run here"
        for module in re.findall(r"^import ([\w, ]+)", text, re.M):
            for name in (m.strip().split(" as ")[0] for m in module.split(",")):
                if subprocess.run([python, "-c", "import " + name], capture_output=True).returncode != 0:
                    return True, f"the venv's Python cannot import {name} (Debian: apt-get install python3-{name})"
        write_scan(os.path.join(self.checkout, "scan.nii.gz"))
        r = subprocess.run([python, "-c", text], cwd=self.checkout, env=self.env, capture_output=True, text=True,
                           timeout=TIMEOUT)
        return None if r.returncode == 0 else (False, f"exit {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-4000:]}")


def main():
    args = sys.argv[1:]
    kind = "shell"
    if "--kind" in args:
        kind = args[args.index("--kind") + 1]
        del args[args.index("--kind"):args.index("--kind") + 2]
    source, build, data = (os.path.abspath(a) for a in args)
    runner = Runner(source, build, data)
    failures = ran = skipped = 0
    try:
        found = blocks(os.path.join(source, "README.md"))
        for n, (line, language, directive, text) in enumerate(found):
            if language not in ("sh", "cmake", "python"):
                continue
            python_kind = directive in ("venv", "python")
            if python_kind != (kind == "python"):
                continue
            start = time.time()
            after = found[n + 1] if n + 1 < len(found) and found[n + 1][1] == "" else None
            result = runner.run(line, language, directive, text, after[3] if after else "")
            where = f"README.md:{line} ({language})"
            if result is None:
                ran += 1
                print(f"{where}: ok ({time.time() - start:.1f} s)", flush=True)
            elif result[0]:
                skipped += 1
                print(f"{where}: skipped: {result[1]}", flush=True)
            else:
                failures += 1
                print(f"{where}: FAILED: {result[1]}", flush=True)
    finally:
        runner.close()
    print(f"readme blocks ({kind}): {ran} ran, {skipped} skipped, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
