"""`pip install .` as docs/python.md writes it, offline, into a fresh virtual environment:
python3 -m venv --system-site-packages v && v/bin/pip install --no-build-isolation
--no-index . (setup.py runs CMake). The CMake tree is ctest's own (PPFC_CMAKE_BUILD_DIR),
so only the packaging is new work here; the venv's interpreter then imports ppfc from its
site-packages (no PYTHONPATH) and runs fk and a small Opti solve."""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ppfc

CODE = """
import numpy as np, ppfc
p, R = ppfc.embedded_panda().fk(np.zeros(7))
opti = ppfc.Opti()
x = opti.variable(2, init=0.0)
opti.minimize(ppfc.sumsqr(x - np.array([1.0, 2.0])))
opti.subject_to(x[0] + x[1] <= 1)
r = opti.solve("gpsqp", tolerance=1e-10)
print(ppfc.__file__)
print(repr(float(p[2])), r.status, repr(float(r.x[0])), repr(float(r.x[1])))
"""


def test_pip_install_into_a_venv(source_dir, tmp_path):
    build = os.environ.get("PPFC_BUILD_DIR")
    if not build:
        pytest.skip("PPFC_BUILD_DIR not set (ctest sets it)")
    # The user's pip configuration (find-links, caches) and the build tree's PYTHONPATH
    # stay out: the venv must find ppfc in its own site-packages.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PIP_", "PYTHON"))}
    env.update(PIP_CONFIG_FILE=os.devnull, PPFC_CMAKE_BUILD_DIR=build)
    venv = tmp_path / "v"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                   check=True, capture_output=True, env=env)
    pip = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation",
                          "--no-index", "--no-cache-dir", str(source_dir)],
                         capture_output=True, text=True, env=env, cwd=tmp_path)
    assert pip.returncode == 0, pip.stdout + pip.stderr
    assert "Successfully installed ppfc" in pip.stdout
    out = subprocess.run([str(venv / "bin" / "python"), "-c", CODE], env=env, check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout.split("\n")
    assert pathlib.Path(out[0]).is_relative_to(venv / "lib")
    z, status, x0, x1 = out[1].split()
    assert float(z) == ppfc.embedded_panda().fk(np.zeros(7))[0][2]  # the build tree's
    assert status == "converged"
    np.testing.assert_allclose([float(x0), float(x1)], [0.0, 1.0], atol=1e-8)  # binding
