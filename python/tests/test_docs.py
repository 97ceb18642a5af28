"""The ```python blocks of docs/python.md run as written (each in a temporary folder):
"A first session" and "Modelling: ppfc.Opti"."""
import os
import re

import pytest


def python_blocks(source_dir):
    text = (source_dir / "docs" / "python.md").read_text()
    return re.findall(r"```python\n(.*?)```", text, re.S)


def run_block(code, tmp_path):
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(code, "docs/python.md", "exec"), {})
    finally:
        os.chdir(cwd)


def test_docs_has_the_examples(source_dir):
    assert len(python_blocks(source_dir)) == 2, "docs/python.md: expected two ```python blocks"


def test_first_session_runs(source_dir, tmp_path, capsys):
    run_block(python_blocks(source_dir)[0], tmp_path)
    out = capsys.readouterr().out
    assert "refused:" in out and "ocp.hp" in out
    assert (tmp_path / "run" / "summary.json").exists()


def test_modelling_example_runs(source_dir, tmp_path, capsys):
    blocks = python_blocks(source_dir)
    if len(blocks) < 2:
        pytest.fail("docs/python.md has no modelling example")
    run_block(blocks[1], tmp_path)
    lines = capsys.readouterr().out.splitlines()
    # What the comments of the example claim.
    assert lines[0].startswith("gpsqp converged 17.0140173 [1.        4.74299")
    assert lines[1].startswith("ipopt converged 17.0140173 [1.        4.74299")
    assert "FAILED" not in "\n".join(lines) and any(li.startswith("hessian:exact") for li in lines)
    assert lines[-2] == "[ 2. -1.]"
    assert lines[-1] == "[3.  0.5] 3.5"
