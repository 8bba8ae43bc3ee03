"""The tpsmooth Python package: the module is built by this project's CMake."""
import os
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    """Builds tpsmooth._tpsmooth with CMake (the library, then the module) where setuptools wants it."""

    def build_extension(self, ext):
        out = os.path.abspath(os.path.dirname(self.get_ext_fullpath(ext.name)))
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        subprocess.check_call(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                               "-DTPSMOOTH_BUILD_TESTS=OFF", "-DTPSMOOTH_BUILD_BENCH=OFF", "-DTPSMOOTH_PYTHON=ON",
                               "-DPython3_EXECUTABLE=" + sys.executable, "-DTPSMOOTH_PYTHON_OUTPUT=" + out])
        subprocess.check_call(["cmake", "--build", build, "--target", "tpsmooth_python", "-j", str(os.cpu_count() or 1)])


setup(
    name="tpsmooth",
    version="0.1.0",
    description="Smoothing CNC tool paths inside a tolerance band, with a proof that they stay inside",
    package_dir={"": "python"},
    packages=["tpsmooth"],
    package_data={"tpsmooth": ["__init__.pyi", "py.typed"]},
    ext_modules=[Extension("tpsmooth._tpsmooth", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
)
