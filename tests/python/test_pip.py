"""pip install of the module (pyproject.toml, setup.py's CMake step) in a venv, and a wheel
with python3-build. The module is built by the CMake build folder the tests run from
(SILO_CMAKE_BUILD_DIR), so the test builds nothing new; a clean build is the same code path
with a fresh CMake configuration."""

import importlib.util
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import silo

from conftest import SOURCE_DIR

BUILD_DIR = Path(os.environ.get("SILO_BUILD_DIR", SOURCE_DIR / "build"))


def need(module, package):
    if importlib.util.find_spec(module) is None:
        pytest.skip(f"Debian package {package} is not installed (apt-get install {package}); "
                    f"scripts/install-deps.sh installs it")


def packaging_env():
    env = dict(os.environ, SILO_CMAKE_BUILD_DIR=str(BUILD_DIR), PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
    env.pop("PYTHONPATH", None)  # the installed package, not build/python
    return env


def test_pip_installs_an_importable_silo_with_metadata(tmp_path):
    need("venv", "python3-venv")
    need("ensurepip", "python3-venv")
    need("setuptools", "python3-setuptools")
    need("wheel", "python3-wheel")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    r = subprocess.run([str(python), "-m", "pip", "install", "--no-build-isolation", "--no-index", str(SOURCE_DIR)],
                       capture_output=True, text=True, env=packaging_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    code = ("import importlib.metadata as m, inspect, silo;"
            "print(silo.__file__); print(m.version('silo')); print(m.metadata('silo')['Name']);"
            "print(silo.deposit(30, 5.0, seed=2) == silo.deposit(30, 5.0, seed=2));"
            "print(sorted(f.name for f in m.files('silo') if f.name.startswith(('_silo', 'py.typed', '__init__.pyi'))))")
    r = subprocess.run([str(python), "-c", code], capture_output=True, text=True, env=packaging_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    file, version, name, equal, files = r.stdout.splitlines()
    assert file.startswith(str(venv)) and name == "silo" and equal == "True"
    assert version == silo.__version__  # pyproject's version is CMake's
    assert "_silo." in files and "py.typed" in files and "__init__.pyi" in files
    # The sources stay clean: setuptools' files live under the build folder.
    assert not list((SOURCE_DIR / "python").glob("*.egg-info"))
    cmake = (SOURCE_DIR / "CMakeLists.txt").read_text()
    pyproject = (SOURCE_DIR / "pyproject.toml").read_text()
    assert re.search(r"project\(silo VERSION ([0-9.]+)", cmake).group(1) == \
        re.search(r'^version = "([0-9.]+)"', pyproject, re.M).group(1)


def test_python_build_makes_a_wheel(tmp_path):
    need("build", "python3-build")
    need("setuptools", "python3-setuptools")
    need("wheel", "python3-wheel")
    r = subprocess.run([sys.executable, "-m", "build", "--no-isolation", "--wheel", "--outdir", str(tmp_path),
                        str(SOURCE_DIR)], capture_output=True, text=True, env=packaging_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    (wheel,) = tmp_path.glob("silo-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert any(re.fullmatch(r"silo/_silo\.cpython-.*\.so", n) for n in names)
    assert {"silo/__init__.py", "silo/_gsd.py", "silo/_scene.py", "silo/py.typed"} <= set(names)
    assert any(n.endswith(".dist-info/METADATA") for n in names)
