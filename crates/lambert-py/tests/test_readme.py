"""The README's Python examples run as written, one after the other (their output files
redirected to a temporary folder)."""

import pathlib
import re

import pytest

import lambert

REPO = pathlib.Path(__file__).resolve().parents[3]


def test_the_readme_example_runs(tmp_path, monkeypatch):
    text = (REPO / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 2, "expected two Python examples in the README"
    code = "\n".join(blocks)
    for name in ["out.exr", "orbit.gif"]:
        code = code.replace(f'"{name}"', repr(str(tmp_path / name)))
    monkeypatch.chdir(REPO)
    env = {}
    pytest.importorskip("ray", reason="the second example renders on Ray (pip install 'ray>=2.9')")
    pytest.importorskip("imageio", reason="the second example writes a GIF through imageio")
    import ray

    try:
        exec(compile(code, "README.md", "exec"), env)
    finally:
        ray.shutdown()
    assert (tmp_path / "out.exr").exists() and (tmp_path / "orbit.gif").exists()
    assert env["r"].color.shape == (240, 320, 3)
    assert isinstance(env["s"], lambert.Scene) and env["s"].object_count == 1
    local = lambert.render(env["scene"], width=320, height=240)
    assert env["image"].color.tobytes() == local.color.tobytes()
    assert len(env["frames"]) == 12 and len(env["views"]) == 3 * len(env["scene"].cameras)
