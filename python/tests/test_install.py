"""`cmake --install` puts the package into a site-packages folder under the prefix, from
where the interpreter imports it (without the build tree on its path)."""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ppfc


def test_installed_package_imports(tmp_path):
    build = os.environ.get("PPFC_BUILD_DIR")
    if not build:
        pytest.skip("PPFC_BUILD_DIR not set (ctest sets it)")
    subprocess.run([os.environ.get("PPFC_CMAKE", "cmake"), "--install", build, "--prefix",
                    str(tmp_path), "--component", "python"], check=True, capture_output=True)
    site = tmp_path / os.environ["PPFC_PYTHON_INSTALL_DIR"]
    assert (site / "ppfc" / "__init__.py").exists()
    env = dict(os.environ, PYTHONPATH=str(site))
    code = ("import ppfc, numpy as np; p, R = ppfc.embedded_panda().fk(np.zeros(7)); "
            "print(ppfc.__file__); print(repr(float(p[2])))")
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout.split()
    assert pathlib.Path(out[0]).is_relative_to(site)
    assert float(out[1]) == ppfc.embedded_panda().fk(np.zeros(7))[0][2]  # the build tree's
