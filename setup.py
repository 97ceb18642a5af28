"""`pip install .`: setuptools packages python/ppfc/ with the extension module _ppfc, which
CMake builds (target ppfc_python and the libraries it links). docs/python.md, "Installing".

The CMake tree: $PPFC_CMAKE_BUILD_DIR if set (an existing configured tree of this source,
e.g. build/, is reused as it is: only ppfc_python is brought up to date), else build-pip/
here, configured on first use (Release, no tests) for the interpreter running pip; extra
configure options in $CMAKE_ARGS (e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)."""
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = pathlib.Path(__file__).resolve().parent
BUILD = pathlib.Path(os.environ.get("PPFC_CMAKE_BUILD_DIR") or SOURCE / "build-pip").resolve()


def project_version():
    text = (SOURCE / "CMakeLists.txt").read_text()
    return re.search(r"project\(ppfc VERSION ([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        cmake = os.environ.get("CMAKE", "cmake")
        if not (BUILD / "CMakeCache.txt").exists():
            generator = ["-G", "Ninja"] if shutil.which("ninja") else []
            subprocess.run([cmake, "-S", str(SOURCE), "-B", str(BUILD), *generator,
                            "-DCMAKE_BUILD_TYPE=Release", "-DPPFC_BUILD_TESTS=OFF",
                            "-DPPFC_BUILD_BENCH=OFF", "-DPPFC_BUILD_PYTHON=ON",
                            "-DPython_EXECUTABLE=" + sys.executable,
                            *shlex.split(os.environ.get("CMAKE_ARGS", ""))], check=True)
        subprocess.run([cmake, "--build", str(BUILD), "--target", "ppfc_python"], check=True)
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = BUILD / "python" / "ppfc" / ("_ppfc" + suffix)
        if not built.exists():
            found = sorted(p.name for p in (BUILD / "python" / "ppfc").glob("_ppfc*"))
            sys.exit("setup.py: %s has no %s (found: %s): the CMake tree %s was configured "
                     "for another Python than %s" % (built.parent, built.name,
                                                     ", ".join(found) or "nothing", BUILD,
                                                     sys.executable))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


# setuptools' own folders (build/lib..., the egg-info) go into the CMake tree, not into
# the source tree (build/ is the developers' CMake tree).
(BUILD / "setuptools").mkdir(parents=True, exist_ok=True)
setup(
    version=project_version(),
    packages=["ppfc"],
    package_dir={"": "python"},
    ext_modules=[Extension("ppfc._ppfc", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(BUILD / "setuptools")},
             "egg_info": {"egg_base": str(BUILD / "setuptools")}},
    zip_safe=False,
)
