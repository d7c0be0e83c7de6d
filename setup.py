"""Builds the extension `eaae` by running the project's CMake (target eaae_python) and installing
the module it makes; the C++ library's dependencies come from Debian (scripts/install-deps.sh)."""
import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


def cmake_version():
    """The one version of the project: project(eaae VERSION ...) in CMakeLists.txt."""
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "CMakeLists.txt")) as f:
        return re.search(r"project\(eaae VERSION ([0-9.]+)", f.read()).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        source = os.path.dirname(os.path.abspath(__file__))
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        os.makedirs(build, exist_ok=True)
        subprocess.run(["cmake", "-S", source, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                        "-DEAAE_BUILD_TESTS=OFF", "-DEAAE_BUILD_BENCHMARKS=OFF",
                        f"-DPython3_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", build, "--target", "eaae_python", "-j",
                        str(os.cpu_count() or 2)], check=True)
        built = [f for f in os.listdir(os.path.join(build, "python")) if f.startswith("eaae.")]
        if not built:
            raise RuntimeError("the CMake build made no eaae module")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(build, "python", built[0]), target)


setup(version=cmake_version(), ext_modules=[Extension("eaae", sources=[])],
      cmdclass={"build_ext": CMakeBuild})
