"""docs/PYTHON.md: its worked example runs as written, and its reference covers the API."""
import inspect
import os
import pathlib
import re
import subprocess
import sys

import rameno
from conftest import ROOT

DOC = (ROOT / "docs" / "PYTHON.md").read_text()


def python_blocks():
    return re.findall(r"```python\n(.*?)```", DOC, flags=re.S)


def test_the_worked_example_runs_and_draws_its_figure(tmp_path):
    example = python_blocks()[0]
    assert "savefig" in example
    # As a user runs it: a script of its own, in a fresh folder.
    script = tmp_path / "example.py"
    script.write_text(example)
    p = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "MPLBACKEND": "Agg"})
    assert p.returncode == 0, p.stderr
    png = tmp_path / "out" / "python-example" / "abd.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20_000  # two panels of curves, not an empty canvas
    assert re.search(r"1400 of 1400 frames converged, marker RMS \d+\.\d mm", p.stdout), p.stdout


def test_the_reference_lists_every_public_name_and_each_has_a_docstring():
    for name in rameno.__all__:
        if name == "__version__":
            continue
        obj = getattr(rameno, name)
        assert inspect.getdoc(obj), name
        assert f"rameno.{name}" in DOC or f"**`{name}`**" in DOC, f"docs/PYTHON.md does not describe {name}"


def test_help_shows_the_docstrings():
    text = subprocess.run([sys.executable, "-c", "import rameno; help(rameno.solve)"], capture_output=True,
                          text=True, env={**os.environ, "PAGER": "cat"}).stdout
    assert "Solves joint angles from a trial" in text
