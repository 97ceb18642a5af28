"""The first ```python block of docs/python.md runs as written (in a temporary folder)."""
import os
import re


def test_docs_example_runs(source_dir, tmp_path, capsys):
    text = (source_dir / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has no ```python block"
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(blocks[0], "docs/python.md", "exec"), {})
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "refused:" in out and "ocp.hp" in out
    assert (tmp_path / "run" / "summary.json").exists()
