#!/usr/bin/env bash
# The Python package as users get it (issue 12, item 1): build the wheel from tools/python
# (setuptools driving CMake, offline: --no-build-isolation), install it into a fresh venv and run
# the Python tests with that venv's python against the installed package (HSO_TEST_INSTALLED=1:
# the tests do not add tools/python to sys.path, and HSO_LIBRARY is unset, so libhso.so must come
# from inside the package), from a directory outside the source tree.
#   test_installed.sh PYTHON_REFERENCE_EXECUTABLE [WORK_DIR]   (WORK_DIR: default a fresh mktemp -d)
# HSO_PYTHON picks the interpreter (default /usr/bin/python3, Debian's, which has NumPy: the venv
# sees it through --system-site-packages). HSO_CMAKE_ARGS passes on to setup.py.
set -euo pipefail
if [ $# -lt 1 ]; then sed -n '2,10p' "$0" >&2; exit 2; fi
src=$(cd "$(dirname "$0")/../.." && pwd)
reference=$(realpath "$1")
python=${HSO_PYTHON:-/usr/bin/python3}
work=${2:-$(mktemp -d /tmp/hso-installed.XXXXXX)}
work=$(mkdir -p "$work" && cd "$work" && pwd)
case "$work/" in "$src"/*) echo "test_installed.sh: WORK_DIR must lie outside $src" >&2; exit 2 ;; esac
rm -rf "$work/wheel" "$work/venv" "$work/cmake"

# A fresh CMake build (nothing reused), only the shared libraries, Release, no tests.
HSO_CMAKE_BUILD_DIR="$work/cmake" "$python" -m pip wheel --no-build-isolation --no-deps -q -w "$work/wheel" "$src/tools/python"
wheel=$(ls "$work"/wheel/hso-*.whl)
echo "test_installed.sh: built $(basename "$wheel")"
case "$wheel" in *-none-any.whl) echo "test_installed.sh: the wheel is tagged pure, it holds libhso.so" >&2; exit 1 ;; esac
# The listing is read whole before it is searched: `zipfile -l | grep -q` under pipefail fails
# whenever grep stops at its match while zipfile still writes (BrokenPipeError, in a clean-clone
# CI run of 2026-12-24).
listing=$("$python" -m zipfile -l "$wheel")
in_wheel() { grep -q "$1" <<< "$listing"; }
in_wheel ' *hso/libhso\.so ' || { echo "test_installed.sh: no hso/libhso.so in the wheel" >&2; exit 1; }

"$python" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/python" -m pip install -q --no-index --no-deps "$wheel"

cd "$work"  # nothing of the checkout is importable from here
export HSO_TEST_INSTALLED=1
unset HSO_LIBRARY PYTHONPATH
"$work/venv/bin/python" - "$work/venv" <<'PY'
import os, sys
import hso
venv = os.path.realpath(sys.argv[1])
where = os.path.realpath(hso.__file__)
assert where.startswith(venv + os.sep), f"hso imported from {where}, not from the venv {venv}"
library = os.path.realpath(hso.load_library()._name)
assert library == os.path.join(os.path.dirname(where), "libhso.so"), f"libhso.so loaded from {library}"
io = hso._ffi.package_library("libhso_io.so")  # in the wheel when the tree has hso_io_shared
if io:
    import ctypes
    ctypes.CDLL(io)  # after load_library(): its libhso.so.0.3 is the package's libhso.so
    print(f"test_installed.sh: {io} loads")
print(f"test_installed.sh: hso {'.'.join(map(str, hso.version()))} from {where}, library {library}")
PY
"$work/venv/bin/python" "$src/tests/python/test_binding.py" "$reference"
"$work/venv/bin/python" "$src/tests/python/test_numpy.py" "$reference"
# hso.io, when the wheel has libhso_io.so and its C reference program was built beside this one.
io_reference=$(dirname "$reference")/hso_io_reference
# DICOM goes through the package's own hso-dicom-reader (unset: nothing else may be found); the
# C reference program, built in the tree, is told the tree's.
unset HSO_DICOM_READER
tools=$(dirname "$(dirname "$reference")")/tools  # the build tree's tools, beside its tests
[ -x "$tools/hso-dicom-reader" ] && export HSO_REFERENCE_DICOM_READER="$tools/hso-dicom-reader"
if in_wheel ' *hso/libhso_io\.so ' && [ -x "$io_reference" ]; then
  if [ -x "$tools/hso-dicom-reader" ] && ! in_wheel ' *hso/hso-dicom-reader '; then
    echo "test_installed.sh: no hso/hso-dicom-reader beside hso/libhso_io.so in the wheel" >&2; exit 1
  fi
  # 77: every test passed, the shared datasets' ones skipped (tests/python/data_skip.py).
  skips_ok() { "$@" || [ $? -eq 77 ]; }
  skips_ok "$work/venv/bin/python" "$src/tests/python/test_io.py" "$io_reference" "$src/../shared/data"
  "$work/venv/bin/python" "$src/tests/python/test_bricks.py"
  # hso.render against the tools of the same build tree (their PNGs, compared by hso-diff).
  if [ -x "$tools/hso-render" ] && [ -x "$tools/hso-diff" ]; then
    skips_ok "$work/venv/bin/python" "$src/tests/python/test_render.py" "$tools/hso-render" "$tools/hso-diff" "$src/../shared/data"
  fi
fi
if [ $# -lt 2 ]; then rm -rf "$work"; fi
echo "test_installed.sh: passed"
