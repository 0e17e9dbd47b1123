"""Result objects: scalars as attributes, tables as dicts of numpy arrays."""
from __future__ import annotations

from typing import Any, Dict, Iterator, List, Mapping


def _wrap(value: Any) -> Any:
    """Nested summary values: dicts become ``Record``s, lists are wrapped element-wise."""
    if isinstance(value, dict):
        return Record(value)
    if isinstance(value, list):
        return [_wrap(v) for v in value]
    return value


class Record(Mapping):
    """A nested part of a result's summary: keys as attributes (``r.stats.steps``)
    and as items (``r.stats["steps"]``). Numbers are SI unless the key names a unit."""

    __slots__ = ("_data",)

    def __init__(self, data: Dict[str, Any]):
        object.__setattr__(self, "_data", data)

    def __getattr__(self, name: str) -> Any:
        data = object.__getattribute__(self, "_data")
        if name in data:
            return _wrap(data[name])
        raise AttributeError(f"no field {name!r} (fields: {', '.join(data)})")

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("results are read-only")

    def __getitem__(self, key: str) -> Any:
        return _wrap(self._data[key])

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __dir__(self) -> List[str]:
        return list(self._data)

    def to_dict(self) -> Dict[str, Any]:
        """The plain dict (JSON-like: dicts, lists, numbers, strings, None)."""
        return self._data

    def __repr__(self) -> str:
        return f"Record({', '.join(self._data)})"


class Result(Record):
    """The typed result of one analysis, as the library returns it.

    * scalars as attributes: ``r.dynamic_factor``, nested ones as ``Record``s
      (``r.stats.steps``) — the same numbers as the CLI's ``--json``, bit for
      bit (non-finite values are ``None``, as JSON ``null``);
    * ``r.summary``: that document as a plain dict;
    * ``r.tables``: ``{table name: {column name: float64 numpy array}}``
      (e.g. ``r.tables["time"]["dte"]``; the CLI writes them as CSV files);
    * ``r.to_dict()``, ``r.to_pandas()``.
    """

    __slots__ = ("model", "analysis", "summary", "tables")

    def __init__(self, model: str, analysis: str, summary: Any, tables: Dict[str, Dict[str, Any]]):
        super().__init__(summary if isinstance(summary, dict) else {"value": summary})
        object.__setattr__(self, "model", model)
        object.__setattr__(self, "analysis", analysis)
        object.__setattr__(self, "summary", summary)
        object.__setattr__(self, "tables", tables)

    def __getattr__(self, name: str) -> Any:
        if name in ("model", "analysis", "summary", "tables"):
            return object.__getattribute__(self, name)
        return super().__getattr__(name)

    def __dir__(self) -> List[str]:
        return ["model", "analysis", "summary", "tables", "to_dict", "to_pandas"] + list(self._data)

    def to_dict(self) -> Dict[str, Any]:
        """``{"model", "analysis", "summary", "tables"}`` with the tables as
        dicts of lists (JSON-serialisable)."""
        return {
            "model": self.model,
            "analysis": self.analysis,
            "summary": self.summary,
            "tables": {
                name: {col: arr.tolist() for col, arr in table.items()}
                for name, table in self.tables.items()
            },
        }

    def to_pandas(self) -> Dict[str, Any]:
        """One ``pandas.DataFrame`` per table, by table name (columns as named,
        float64). Needs pandas (``pip install pandas``)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - exercised without pandas only
            raise ImportError(
                "Result.to_pandas() needs pandas, an optional dependency of geardyn: "
                "pip install pandas (or pip install 'geardyn[pandas]')"
            ) from e
        return {name: pd.DataFrame(dict(table)) for name, table in self.tables.items()}

    def __repr__(self) -> str:
        tables = ", ".join(
            f"{n}[{len(next(iter(t.values()))) if t else 0}×{len(t)}]" for n, t in self.tables.items()
        )
        return f"Result({self.model} {self.analysis}: {', '.join(self._data)}; tables: {tables or 'none'})"


class Comparison(Record):
    """One row of a reproduction: ``quantity``, ``seed`` and ``ours`` (text),
    ``difference``, ``seed_value`` and ``ours_value`` (numbers in ``unit``, or
    None), ``relative_difference`` ((ours − seed)/|seed|, or None), ``reading``."""


class Section(Record):
    """One model's reproduction: ``id``, ``title``, ``markdown`` (the
    narrative), ``comparisons`` (``Comparison`` rows) and ``results`` (the
    ``Result`` of each analysis behind them, by analysis name)."""

    def __init__(self, data: Dict[str, Any]):
        super().__init__(data)

    def __getattr__(self, name: str) -> Any:
        if name == "comparisons":
            return [Comparison(c) for c in self._data["comparisons"]]
        if name == "results":
            return self._data["results"]
        return super().__getattr__(name)

    def __getitem__(self, key: str) -> Any:
        if key in ("comparisons", "results"):
            return self.__getattr__(key)
        return super().__getitem__(key)

    def __repr__(self) -> str:
        return f"Section({self._data['id']}: {len(self._data['comparisons'])} comparisons)"
