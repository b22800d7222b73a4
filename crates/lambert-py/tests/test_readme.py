"""The README's Python example runs as written (its output file redirected to a temporary
folder)."""

import pathlib
import re

import lambert

REPO = pathlib.Path(__file__).resolve().parents[3]


def test_the_readme_example_runs(tmp_path, monkeypatch):
    text = (REPO / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 1, "expected one Python example in the README"
    code = blocks[0].replace('"out.exr"', repr(str(tmp_path / "out.exr")))
    monkeypatch.chdir(REPO)
    env = {}
    exec(compile(code, "README.md", "exec"), env)
    assert (tmp_path / "out.exr").exists()
    assert env["r"].color.shape == (240, 320, 3)
    assert isinstance(env["s"], lambert.Scene) and env["s"].object_count == 1
