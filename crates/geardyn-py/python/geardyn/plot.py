"""Standard figures of geardyn results with matplotlib (imported when used).

Each function draws on ``ax`` (a new figure when None) and returns the
``Axes``. Inputs are ``geardyn.Result`` objects (or plain arrays where
stated); axes are labelled with units. Headless use: ``matplotlib.use("Agg")``
before the first figure.
"""
from __future__ import annotations

from typing import Any, Iterable, Optional, Sequence


def _plt():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised without matplotlib only
        raise ImportError(
            "geardyn.plot needs matplotlib, an optional dependency of geardyn: "
            "pip install matplotlib (or pip install 'geardyn[plot]')"
        ) from e
    return plt


def _axes(ax):
    if ax is None:
        _, ax = _plt().subplots()
    return ax


def _table(result: Any, name: Optional[str]) -> dict:
    tables = result.tables if hasattr(result, "tables") else result
    if name is None:
        name = next(iter(tables))
    if name not in tables:
        raise KeyError(f"no table {name!r} (tables: {', '.join(tables)})")
    return tables[name]


def time_series(
    result: Any,
    columns: Optional[Sequence[str]] = None,
    table: str = "time",
    scale: float = 1.0,
    unit: str = "",
    ax=None,
):
    """Columns of a time table against ``t`` [ms] (default: every column but ``t``).

    ``scale`` multiplies the values (e.g. 1e6 to show metres as µm) and
    ``unit`` labels the axis."""
    ax = _axes(ax)
    t = _table(result, table)
    cols = list(columns) if columns is not None else [c for c in t if c != "t"]
    for c in cols:
        ax.plot(t["t"] * 1e3, t[c] * scale, label=c, lw=0.8)
    ax.set_xlabel("t [ms]")
    ax.set_ylabel(f"[{unit}]" if unit else ", ".join(cols))
    if len(cols) > 1:
        ax.legend()
    ax.grid(True, alpha=0.3)
    return ax


def spectrum(
    result: Any = None,
    mesh_hz: Optional[float] = None,
    orders: int = 5,
    frequencies_hz: Any = None,
    amplitude: Any = None,
    scale: float = 1.0,
    unit: str = "",
    f_max_hz: Optional[float] = None,
    ax=None,
):
    """An amplitude spectrum with markers at the mesh orders k·f_m, k = 1..``orders``.

    From a result with a ``spectrum`` table (``geardyn.spectrum``,
    ``spur_pair.spectrum``; ``mesh_hz`` defaults to the result's
    ``mesh_frequency_hz`` or ``reference_hz``) or from ``frequencies_hz`` [Hz]
    and ``amplitude`` arrays."""
    import numpy as np

    ax = _axes(ax)
    if result is not None:
        t = _table(result, "spectrum")
        f = t["frequency_hz"]
        a = t[next(c for c in t if c != "frequency_hz")]  # `amplitude` or `<signal>_amplitude`
        if mesh_hz is None:
            mesh_hz = result.get("mesh_frequency_hz") or result.get("reference_hz")
    else:
        f, a = np.asarray(frequencies_hz), np.asarray(amplitude)
    if f_max_hz is None and mesh_hz:
        f_max_hz = (orders + 1) * mesh_hz
    keep = f <= f_max_hz if f_max_hz else slice(None)
    ax.plot(f[keep], a[keep] * scale, lw=0.8)
    if mesh_hz:
        for k in range(1, orders + 1):
            ax.axvline(k * mesh_hz, color="tab:red", lw=0.6, ls="--", alpha=0.7)
            ax.annotate(f"{k}×f_m", (k * mesh_hz, 1.0), xycoords=("data", "axes fraction"), fontsize=7, ha="center", va="bottom")
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel(f"amplitude [{unit}]" if unit else "amplitude")
    ax.grid(True, alpha=0.3)
    return ax


def frequency_response(
    result: Any,
    x: Optional[str] = None,
    y: Optional[str] = None,
    scale: float = 1.0,
    unit: str = "",
    ax=None,
):
    """Both branches of a frequency sweep (``spur_pair.sweep``,
    ``mechanism.sweep``): the response ``y`` (default: the half peak-to-peak
    ``*amplitude`` column) against ``x`` (default: ``frequency_ratio``, or the
    swept value), sweep up and sweep down (column ``direction_up1_down-1``)."""
    import numpy as np

    ax = _axes(ax)
    t = _table(result, "sweep")
    names = list(t)
    if x is None:
        x = "frequency_ratio" if "frequency_ratio" in t else names[1]
    if y is None:
        y = next(c for c in names if c.endswith("amplitude"))
    xs, ys = np.asarray(t[x]), np.asarray(t[y]) * scale
    b = np.asarray(t["direction_up1_down-1"])
    ax.plot(xs[b > 0], ys[b > 0], "o-", ms=3, label="sweep up")
    ax.plot(xs[b < 0], ys[b < 0], "s--", ms=3, label="sweep down")
    ax.legend()
    ax.set_xlabel(x)
    ax.set_ylabel(f"{y} [{unit}]" if unit else y)
    ax.grid(True, alpha=0.3)
    return ax


_NOT_SHAPE = {"order", "mode", "hz", "frequency_hz", "multiplicity", "kind_code"}


def mode_shapes(result: Any, modes: Iterable[int] = (0, 1, 2), table: str = "modes", ax=None):
    """Mode shapes as bars over the coordinates, one group per mode (0-based
    indices into the ``modes`` table of ``planetary.modes`` or
    ``mechanism.modes``), each normalised to its largest component."""
    import numpy as np

    ax = _axes(ax)
    t = _table(result, table)
    hz = t["hz"] if "hz" in t else t["frequency_hz"]
    coords = [c for c in t if c not in _NOT_SHAPE]
    modes = [m for m in modes if m < len(hz)]
    width = 0.8 / max(len(modes), 1)
    idx = np.arange(len(coords))
    for j, m in enumerate(modes):
        shape = np.array([t[c][m] for c in coords])
        peak = np.max(np.abs(shape)) or 1.0
        ax.bar(idx + j * width, shape / peak, width, label=f"{hz[m]:.1f} Hz")
    ax.set_xticks(idx + width * (len(modes) - 1) / 2)
    ax.set_xticklabels(coords, rotation=90, fontsize=7)
    ax.set_ylabel("shape (normalised to its peak) [-]")
    ax.legend()
    return ax


def campbell(result: Any, ax=None):
    """Campbell diagram of ``planetary.campbell``: natural frequencies [Hz]
    (horizontal lines) against input speed [rpm], the mesh-frequency orders
    h·f_m(rpm) of each stage (dashed) and their crossings (dots)."""
    import numpy as np

    ax = _axes(ax)
    top = result.max_speed_rpm
    rpm = np.array([0.0, top])
    f_top = 0.0
    for line in result.natural:
        ax.axhline(line["hz"], color="tab:blue", lw=0.7)
        f_top = max(f_top, line["hz"])
    for stage, slope in enumerate(result.mesh_orders_hz_per_rpm, start=1):
        for h in range(1, result.harmonics + 1):
            ax.plot(rpm, h * slope * rpm, "--", lw=0.7, color="tab:red")
            ax.annotate(f"{h}×f_m{stage}", (top, h * slope * top), fontsize=7)
    for cr in result.crossings:
        ax.plot(cr["speed_rpm"], cr["mode_hz"], "ko", ms=3)
    ax.set_xlim(0, top)
    ax.set_ylim(0, 1.1 * f_top if f_top else None)
    ax.set_xlabel("input speed [rpm]")
    ax.set_ylabel("f [Hz]")
    ax.grid(True, alpha=0.3)
    return ax


__all__ = ["time_series", "spectrum", "frequency_response", "mode_shapes", "campbell"]
