"""Builds pcdist's extension module with CMake (setuptools has only the metadata, in pyproject.toml).

The repository's top-level CMake project is configured with -DPCDIST_BUILD_PYTHON=ON (tests and benchmarks
off) in build/python-ext, kept between installs so rebuilds are incremental, or in $PCDIST_PYTHON_BUILD_DIR
(scripts/test_python.sh points it at scripts/build.sh's folder, which already holds the extension);
only the target _pcdist (python/CMakeLists.txt) is built, with ccache when it is installed, and its shared
object is copied into the package. The interpreter running the build (the venv's python) is the one the
extension is built for.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


class CMakeTarget(Extension):
    """An extension module that a CMake target builds."""

    def __init__(self, name, target):
        super().__init__(name, sources=[])
        self.target = target


class BuildWithCMake(build_ext):
    def build_extension(self, ext):
        build_dir = Path(os.environ.get("PCDIST_PYTHON_BUILD_DIR", ROOT / "build" / "python-ext")).resolve()
        env = dict(os.environ)
        if shutil.which("ccache"):
            env.setdefault("CMAKE_CXX_COMPILER_LAUNCHER", "ccache")
        python = os.path.realpath(sys.executable)  # the venv's python is a link to Debian's
        configure = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DPCDIST_BUILD_PYTHON=ON", f"-DPython_EXECUTABLE={python}"]
        if not (build_dir / "CMakeCache.txt").exists():
            # a build folder of its own: only what the extension needs. An existing one (scripts/build.sh's,
            # which already builds _pcdist) keeps its settings, so nothing else is rebuilt.
            configure += ["-DCMAKE_BUILD_TYPE=Release", "-DPCDIST_BUILD_TESTS=OFF", "-DPCDIST_BUILD_BENCH=OFF"]
        jobs = env.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        subprocess.run(configure, check=True, env=env)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", ext.target, "-j", jobs], check=True, env=env)
        built = sorted((build_dir / "python").glob(f"{ext.target}*.so"))
        if len(built) != 1:
            raise RuntimeError(f"setup.py: expected one {ext.target}*.so in {build_dir / 'python'}, found {built}")
        destination = Path(self.get_ext_fullpath(ext.name))
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], destination)


setup(ext_modules=[CMakeTarget("pcdist._pcdist", "_pcdist")], cmdclass={"build_ext": BuildWithCMake})
