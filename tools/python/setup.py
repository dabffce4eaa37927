"""Builds the hso wheel: runs CMake on the repository root (../..), builds libhso.so (target
hso_shared) and, when the tree has them, libhso_io.so (hso_io_shared) and hso-dicom-reader (its
DICOM helper), and puts them inside the hso package next to the .py files, where
hso._ffi.load_library looks first. The wheel is
platform-specific (py3-none-<platform>): no CPython extension, so any Python 3 on that
platform can load it, but it carries native code. Why setuptools: see pyproject.toml.

Environment: HSO_CMAKE_BUILD_DIR (default tools/python/build/cmake, kept between builds),
HSO_CMAKE_ARGS (more -D options, e.g. -DHSO_WERROR=ON), CMAKE_BUILD_PARALLEL_LEVEL (jobs).
HSO_BUILT_TREE=DIR: take the files from DIR, a build tree of this checkout configured with
-DHSO_BUILD_SHARED=ON, after bringing its targets up to date there, instead of configuring a
build of their own (not reconfigured; its libraries keep their build-tree RUNPATH): how the
README test installs the package in seconds. Wheels to hand out come from the default.
The build needs the whole checkout: a source distribution of tools/python alone cannot build."""

import os
import re
import shlex
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution
try:
    from setuptools.command.bdist_wheel import bdist_wheel  # setuptools >= 70.1
except ImportError:
    from wheel.bdist_wheel import bdist_wheel  # Debian 12: setuptools 66 + python3-wheel

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
# CMake target -> the file in the package. hso_io_shared is optional (not every tree has it), and
# so is hso-dicom-reader (GDCM found): libhso_io.so reads DICOM through that helper process, which
# it finds beside itself.
LIBRARIES = {"hso_shared": "libhso.so", "hso_io_shared": "libhso_io.so"}
PROGRAMS = {"hso-dicom-reader": os.path.join("tools", "hso-dicom-reader")}


def project_version():
    cmake_lists = os.path.join(ROOT, "CMakeLists.txt")
    if not os.path.exists(os.path.join(ROOT, "engine", "include", "hso", "hso.h")):
        raise SystemExit(f"setup.py: {ROOT} is not an hso checkout; build from tools/python inside one")
    with open(cmake_lists, encoding="utf-8") as f:
        match = re.search(r"project\(hso VERSION ([0-9.]+)", f.read())
    if not match:
        raise SystemExit(f"setup.py: no project(hso VERSION ...) in {cmake_lists}")
    return match.group(1)


def run(command):
    print("setup.py: " + " ".join(shlex.quote(c) for c in command), flush=True)
    subprocess.run(command, check=True)


class BuildWithCMake(build_py):
    """build_py, then the native libraries into build_lib/hso."""

    def run(self):
        # Start from an empty package directory: a module deleted from hso/ must not linger.
        shutil.rmtree(os.path.join(self.build_lib, "hso"), ignore_errors=True)
        super().run()
        built_tree = os.environ.get("HSO_BUILT_TREE")
        build_dir = os.path.abspath(built_tree or os.environ.get("HSO_CMAKE_BUILD_DIR") or
                                    os.path.join(HERE, "build", "cmake"))
        lib_dir = os.path.join(build_dir, "wheel-lib")
        if built_tree:
            self.copy_built(build_dir)
            return
        configure = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     "-DHSO_BUILD_SHARED=ON", "-DHSO_BUILD_TESTS=OFF", "-DHSO_BUILD_BENCH=OFF",
                     # Every .so in one known place, and no RUNPATH into this build tree: the
                     # wheel's libraries must not find their way back here (libhso_io.so gets
                     # its $ORIGIN, so it finds libhso.so beside it in the package).
                     f"-DCMAKE_LIBRARY_OUTPUT_DIRECTORY={lib_dir}", "-DCMAKE_BUILD_WITH_INSTALL_RPATH=ON"]
        if shutil.which("ninja") and not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            configure += ["-G", "Ninja"]  # the generator can only be chosen at the first configure
        run(configure + shlex.split(os.environ.get("HSO_CMAKE_ARGS", "")))
        targets = ["hso_shared"]
        listing = subprocess.run(["cmake", "--build", build_dir, "--target", "help"], check=True,
                                 capture_output=True, text=True).stdout
        if re.search(r"\bhso_io_shared\b", listing):
            targets.append("hso_io_shared")
        if re.search(r"(^|\s)hso-dicom-reader(:|\s|$)", listing, re.M):
            targets.append("hso-dicom-reader")
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        run(["cmake", "--build", build_dir, "-j", jobs, "--target"] + targets)
        for target in targets:
            if target in PROGRAMS:  # copied with its mode: it is executed
                source = os.path.join(build_dir, PROGRAMS[target])
                shutil.copy(source, os.path.join(self.build_lib, "hso", os.path.basename(source)))
                print(f"setup.py: {target} -> {os.path.join(self.build_lib, 'hso')}", flush=True)
                continue
            name = LIBRARIES[target]
            # lib_dir/libhso.so is the symlink chain's front; copyfile follows it to the file.
            shutil.copyfile(os.path.join(lib_dir, name), os.path.join(self.build_lib, "hso", name))
            print(f"setup.py: {name} -> {os.path.join(self.build_lib, 'hso')}", flush=True)


    def copy_built(self, build_dir):
        """The files of an existing build tree (HSO_BUILT_TREE), its targets built first."""
        where = {"hso_shared": os.path.join("engine", "libhso.so"),
                 "hso_io_shared": os.path.join("tools", "io", "libhso_io.so"),
                 "hso-dicom-reader": PROGRAMS["hso-dicom-reader"]}
        targets = [t for t, path in where.items() if os.path.exists(os.path.join(build_dir, path))]
        if "hso_shared" not in targets:
            raise SystemExit(f"setup.py: HSO_BUILT_TREE={build_dir} has no engine/libhso.so "
                             "(configure it with -DHSO_BUILD_SHARED=ON and build it)")
        run(["cmake", "--build", build_dir, "--target"] + targets)
        for target in targets:
            shutil.copy(os.path.join(build_dir, where[target]), os.path.join(self.build_lib, "hso"))
            print(f"setup.py: {where[target]} -> {os.path.join(self.build_lib, 'hso')}", flush=True)


class NativeDistribution(Distribution):
    """Holds native code: installed into platlib, and the wheel is not pure (py3-none-any)."""

    def has_ext_modules(self):
        return True


class PlatformWheel(bdist_wheel):
    """Tags the wheel py3-none-<platform>: native code, but no CPython extension, so any
    Python 3 on the platform can load it (not cp311-cp311)."""

    def get_tag(self):
        return ("py3", "none", super().get_tag()[2])


setup(version=project_version(), packages=["hso"], distclass=NativeDistribution,
      cmdclass={"build_py": BuildWithCMake, "bdist_wheel": PlatformWheel})
