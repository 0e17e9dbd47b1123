"""geardyn: nonlinear dynamics of gear-driven mechanisms, from Python.

The package wraps the Rust library (the same calls as the ``geardyn`` command
line, through the library's registry): scenarios in, results with numpy
arrays out.

    >>> import geardyn
    >>> s = geardyn.example("spur-pair").with_overrides({"mesh.half_backlash_um": 5.0})
    >>> r = geardyn.spur_pair.time(s)
    >>> r.dynamic_factor                      # a scalar of the result
    >>> r.tables["time"]["dte"]               # float64 array [m]

Units are SI unless a name says otherwise (``_um``, ``_mm``, ``_deg``,
``_rpm``, ``_hz``): in scenario fields, result scalars and table columns.

* ``models()``, ``example(name)``, ``load(model, path)``, ``loads(model, text)``,
  ``Scenario(model, dict)``: scenarios (a model's defaults with a file, a TOML
  string or a dict merged on, then dotted-path overrides).
* ``spur_pair``, ``apvsa``, ``planetary``, ``roller_screw``, ``mechanism``:
  one module per model with one function per analysis (``spur_pair.time``,
  ``planetary.modes``, ``roller_screw.clearance_sweep``, ...); also
  ``scenario.run("time")``.
* ``spectrum(x, sample_rate_hz)``, ``modes_compare(reference, model)``,
  ``reproduce(target)``.
* ``InputError`` (a ``ValueError``) for bad input, ``RunError`` (a
  ``RuntimeError``) for a run that failed, ``InternalError`` for a bug.
* ``geardyn.plot`` (matplotlib, imported when used): the standard figures.

Runs release the GIL (threads run in parallel) and stop on Ctrl-C with
``KeyboardInterrupt``.
"""
from __future__ import annotations

import os as _os
from typing import Any, Dict, Mapping, Optional, Sequence, Union

from . import _geardyn
from ._geardyn import InputError, InternalError, RunError, Scenario
from ._result import Comparison, Result, Section

_geardyn._register_result_class(Result)

from . import apvsa, mechanism, planetary, roller_screw, spur_pair

__version__: str = _geardyn.__version__

__all__ = [
    "InputError",
    "InternalError",
    "RunError",
    "Scenario",
    "Result",
    "Section",
    "Comparison",
    "models",
    "example",
    "load",
    "loads",
    "spectrum",
    "modes_compare",
    "reproduce",
    "spur_pair",
    "apvsa",
    "planetary",
    "roller_screw",
    "mechanism",
]


def models() -> Dict[str, Dict[str, Any]]:
    """The models and their analyses, by model name.

    Each entry has ``description``, ``analyses`` (names as ``scenario.run``
    takes them), ``merge_defaults`` (``False`` for mechanism files, which are
    whole descriptions) and ``defaults`` (the built-in scenario, TOML text).
    """
    return {m["name"]: {k: v for k, v in m.items() if k != "name"} for m in _geardyn.models()}


def example(name: str) -> Scenario:
    """The built-in scenario ``name`` (what ``geardyn example`` prints).

    ``name`` is a model (``"spur-pair"``, ``"apvsa"``, ``"planetary"`` or
    ``"reducer"``, ``"roller-screw"``, ``"mechanism"``) or a mechanism
    example (``"mechanism-gearbox"``, ``"mechanism-rack-pinion"``,
    ``"mechanism-planetary"``). Every analysis of the model accepts it as it is.
    """
    return Scenario.example(name)


def loads(model: str, text: str, label: str = "string") -> Scenario:
    """The defaults of ``model`` with the TOML ``text`` (a whole or partial
    scenario file) merged on; messages call it ``label``. For
    ``model="mechanism"`` the text is the whole mechanism."""
    return Scenario.loads(model, text, label)


def load(model: str, path: Union[str, "_os.PathLike[str]"]) -> Scenario:
    """The defaults of ``model`` with the scenario file at ``path`` merged on
    (``geardyn <model> <analysis> --params path``). Messages name the file."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return Scenario.loads(model, text, _os.fspath(path))


def spectrum(
    x: Any,
    sample_rate_hz: float,
    window: str = "hann",
    mesh_hz: Optional[float] = None,
) -> Result:
    """Amplitude spectrum, largest lines and features of a signal (``geardyn spectrum``).

    Args:
        x: the samples (any 1-D array-like of numbers, in the signal's unit).
        sample_rate_hz: sample rate [Hz], finite and > 0.
        window: ``"rectangular"``, ``"hann"``, ``"hamming"``, ``"blackman"`` or ``"flat-top"``.
        mesh_hz: reference frequency of the ``order`` column of the peaks [Hz]
            (default: the dominant line).

    Returns:
        A ``Result``: ``tables["spectrum"]`` has ``frequency_hz`` [Hz] and
        ``amplitude`` (one-sided, window gain corrected: a sinusoid of
        amplitude A reads A, in the signal's unit); scalars ``samples``,
        ``resolution_hz``, ``dominant``, ``peaks``, ``features`` (rms, crest
        factor, kurtosis, ...), ``psd_total_power`` [unit²].
    """
    import numpy as np

    arr = np.ascontiguousarray(np.asarray(x, dtype=np.float64).ravel())
    return _geardyn.spectrum(arr, float(sample_rate_hz), window, mesh_hz)


def _mode_csv(modes: Any, what: str) -> tuple:
    """A mode set as (CSV text, label) for the library's mode-table parser."""
    if isinstance(modes, Result):
        for name in ("modes", "frequencies"):
            if name in modes.tables:
                return _table_csv(modes.tables[name]), f"{what} ({modes.model} {modes.analysis})"
        raise InputError(f"{what}: the result has no `modes` table (tables: {', '.join(modes.tables)})")
    if isinstance(modes, Mapping):
        return _table_csv(modes), what
    if isinstance(modes, (str, _os.PathLike)):
        path = _os.fspath(modes)
        with open(path, encoding="utf-8") as f:
            return f.read(), path
    # a plain sequence of frequencies [Hz]
    return _table_csv({"hz": list(modes)}), what


def _table_csv(columns: Mapping[str, Any]) -> str:
    import numpy as np

    names = list(columns)
    cols = [np.asarray(columns[n], dtype=np.float64).ravel() for n in names]
    lines = [",".join(names)]
    for row in zip(*cols):
        lines.append(",".join(repr(float(v)) for v in row))
    return "\n".join(lines) + "\n"


def modes_compare(reference: Any, model: Any, relative_to: str = "model") -> Result:
    """Seed 001 Tables 1–2 for two mode sets (``geardyn modes-compare``).

    Each mode set is a mode CSV file path (header with ``hz``, optionally
    ``order``, and one column per shape coordinate), a dict of such columns,
    a ``Result`` with a ``modes`` table (e.g. ``planetary.modes``), or a plain
    sequence of frequencies [Hz].

    ``relative_to="model"`` divides the frequency error by the model frequency
    (as seed 001 Table 1 prints it), ``"reference"`` by the reference.
    Returns a ``Result`` with ``rows`` (order, reference_hz, model_hz,
    rel_error as a fraction) and, with shapes on both sides, the ``mac`` table.
    """
    a, la = _mode_csv(reference, "reference")
    b, lb = _mode_csv(model, "model")
    return _geardyn.modes_compare_csv(a, b, relative_to, la, lb)


def reproduce(target: str = "all") -> list:
    """The seed reproductions on the built-in scenarios (``geardyn reproduce``).

    ``target``: ``"all"``, ``"spur-pair"``, ``"apvsa"``, ``"reducer"`` or
    ``"roller-screw"``. Returns a list of ``Section`` (``id``, ``title``,
    ``markdown``, ``comparisons``: rows with ``quantity``, ``seed``,
    ``ours``, ``difference``, ``seed_value``, ``ours_value``, ``unit``,
    ``relative_difference``; ``results``: the analyses behind them by name).
    No files are written (the CLI writes them; here you get the data).
    """
    return [Section(d) for d in _geardyn.reproduce(target)]
