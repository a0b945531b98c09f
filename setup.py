"""Builds pushgn's Python module with the repository's CMake build (target pushgn_python)."""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    """Configures the repository without its tests and tools (no MuJoCo), builds the module and copies it in place."""

    def build_extension(self, ext):
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DPUSHGN_BUILD_TESTS=OFF", "-DPUSHGN_BUILD_TOOLS=OFF", f"-DPython_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "pushgn_python", "-j", str(os.cpu_count() or 1)],
                       check=True)
        built = next((build / "python" / "pushgn").glob("_pushgn*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(packages=["pushgn"], package_dir={"": "python"}, package_data={"pushgn": ["__init__.pyi", "py.typed"]},
      ext_modules=[Extension("pushgn._pushgn", sources=[])], cmdclass={"build_ext": CMakeBuild})
