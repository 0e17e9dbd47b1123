"""Shared helpers: the CLI to compare with, and bit-exact comparisons."""
from __future__ import annotations

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def cli_path():
    """The geardyn CLI to compare with: $GEARDYN_CLI, else target/release/geardyn."""
    env = os.environ.get("GEARDYN_CLI")
    if env:
        return pathlib.Path(env) if pathlib.Path(env).exists() else None
    p = ROOT / "target" / "release" / "geardyn"
    return p if p.exists() else None


@pytest.fixture(scope="session")
def cli():
    p = cli_path()
    if p is None:
        pytest.skip(
            "no geardyn CLI binary to compare with: build it (cargo build --release -p geardyn-cli) "
            "or set GEARDYN_CLI (tools/test-all sets it to target/debug/geardyn)"
        )
    return p


# The CLI's command for each (model, analysis) of the registry.
CLI_COMMAND = {
    ("roller-screw", "mesh-stiffness"): ["mesh-stiffness"],
}


def cli_json(cli, scenario, analysis, tmp_path, out_dir=None):
    """The CLI's --json document for `analysis` on the same scenario (written
    out with scenario.to_toml() and passed as --params)."""
    params = tmp_path / f"{scenario.model}-{analysis}.toml"
    params.write_text(scenario.to_toml(), encoding="utf-8")
    cmd = CLI_COMMAND.get((scenario.model, analysis), [scenario.model, analysis])
    args = [str(cli), *cmd, "--params", str(params), "--json"]
    if out_dir is not None:
        args += ["-o", str(out_dir)]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"{' '.join(args)} failed ({p.returncode}): {p.stderr}"
    return json.loads(p.stdout)


def same(a, b, path="summary"):
    """Recursive equality, floats to the last bit (NaN equal to NaN)."""
    if isinstance(a, dict):
        assert isinstance(b, dict), f"{path}: {type(b)}"
        assert set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in a:
            same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths"
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        if math.isnan(a):
            assert math.isnan(b), f"{path}: NaN != {b!r}"
        else:
            assert a == b and math.copysign(1.0, a) == math.copysign(1.0, b), f"{path}: {a!r} != {b!r}"
    else:
        assert a == b and type(a) is type(b), f"{path}: {a!r} ({type(a).__name__}) != {b!r} ({type(b).__name__})"


def read_csv(path):
    """A CLI CSV table as {column: float64 array} (Rust's shortest round-trip
    decimal, so parsing gives back the same doubles)."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    cols = list(zip(*rows)) if rows else [[] for _ in header]
    return {h: np.array([float(v) for v in c], dtype=np.float64) for h, c in zip(header, cols)}


def check_tables(result):
    """Tables are {name: {column: 1-D float64 array}} with equal-length columns."""
    assert isinstance(result.tables, dict)
    for name, table in result.tables.items():
        assert isinstance(table, dict) and table, name
        lengths = {len(a) for a in table.values()}
        assert len(lengths) == 1, f"{name}: column lengths {lengths}"
        for col, arr in table.items():
            assert isinstance(arr, np.ndarray), (name, col)
            assert arr.dtype == np.float64 and arr.ndim == 1, (name, col, arr.dtype, arr.ndim)
