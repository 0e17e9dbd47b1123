"""The Python blocks of README.md ("From Python") and docs/python.md run as written."""
from __future__ import annotations

import re

import pytest

from conftest import ROOT


def python_blocks(path, after=None):
    text = (ROOT / path).read_text(encoding="utf-8")
    if after is not None:
        text = text.split(after, 1)[1]
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_readme_from_python_example(capsys):
    blocks = python_blocks("README.md", after="## From Python")
    assert blocks, "README.md has no python block after '## From Python'"
    exec(compile(blocks[0], "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "mesh.damping_ratio" in out  # the InputError line it prints


def test_docs_mechanism_builder_block():
    blocks = [b for b in python_blocks("docs/python.md") if "Mechanism(" in b]
    assert blocks
    ns = {}
    exec(compile(blocks[0], "docs/python.md", "exec"), ns)
    assert len(ns["modes"].modes) == 2  # two torsional gears on a motor coupling: two modes
