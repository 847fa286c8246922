"""The README's Python example runs, and finds the friction it hides."""

import ast
import contextlib
import io
import os
import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_finds_its_hidden_friction(tmp_path):
    text = README.read_text()
    block = re.search(r"<!-- example -->\n```python\n(.*?)```\n<!-- /example -->",
                      text, re.S)
    assert block, "README has no marked Python example"
    printed = io.StringIO()
    here = os.getcwd()
    os.chdir(tmp_path)  # it writes out/example/ where it runs
    try:
        with contextlib.redirect_stdout(printed):
            exec(compile(block.group(1), str(README), "exec"), {})
    finally:
        os.chdir(here)
    lines = printed.getvalue().splitlines()
    assert lines[0] == "result: viscous_friction@stand_joint", printed.getvalue()
    name, target, values = lines[-1].split(" ", 2)
    assert (name, target) == ("viscous_friction", "stand_joint")
    assert ast.literal_eval(values)["coefficient"] == pytest.approx(0.6, rel=0.05)
    assert (tmp_path / "out" / "example" / "log.yaml").is_file()
