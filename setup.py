"""The CMake step of pyproject.toml's setuptools backend: builds silo._silo with the
project's CMakeLists.txt (target silo_python) and puts it into the package.

SILO_CMAKE_BUILD_DIR=DIR reuses a configured build folder (the README's build/): only the
module's target is built there. Otherwise a Release build without tests and benchmarks is
configured under setuptools' build folder, for the interpreter running pip.
"""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent
# setuptools' own files (build/, *.egg-info) under the CMake build folder, out of the sources.
BUILD_BASE = os.path.join("build", "python-packaging")


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        reuse = os.environ.get("SILO_CMAKE_BUILD_DIR")
        if reuse:
            build = pathlib.Path(reuse).resolve()
        else:
            build = pathlib.Path(self.build_temp).resolve() / "cmake"
            build.mkdir(parents=True, exist_ok=True)
            subprocess.run(
                ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                 "-DSILO_BUILD_TESTS=OFF", "-DSILO_BUILD_BENCHMARKS=OFF",
                 f"-DSILO_PYTHON_EXECUTABLE={os.path.realpath(sys.executable)}"],
                check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build), "--target", "silo_python", "-j", jobs], check=True)
        built = sorted((build / "python" / "silo").glob("_silo*.so"))
        if not built:
            raise RuntimeError(f"{build}: the CMake build made no python/silo/_silo*.so")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    ext_modules=[CMakeExtension("silo._silo")],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": BUILD_BASE}, "egg_info": {"egg_base": BUILD_BASE}},
)
