"""Shared fixtures: the repository, the `ppfc` program (the CLI results the bindings must
reproduce) and a runner for it. ctest sets PPFC_CLI and PPFC_SOURCE_DIR
(python/CMakeLists.txt); by hand: PYTHONPATH=build/python python3 -m pytest python/tests."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("PPFC_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
CLI = pathlib.Path(os.environ.get("PPFC_CLI", SOURCE_DIR / "build" / "apps" / "ppfc"))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def run_cli():
    """Runs `ppfc <args>`; returns stdout (fails the test on a non-zero status unless
    `ok` lists it)."""
    def run(*args, ok=(0,)):
        p = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
        assert p.returncode in ok, "ppfc %s: status %d\n%s" % (args, p.returncode, p.stderr)
        return p.stdout
    return run


@pytest.fixture
def run_cli_json(run_cli):
    return lambda *args: json.loads(run_cli(*args))
