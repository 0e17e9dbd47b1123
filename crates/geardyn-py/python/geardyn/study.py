"""Parameter studies from Python: the study files of ``geardyn study run``.

A study runs one analysis of any model many times with some fields varied
and collects scalars of each result into one table, one row per run
(``docs/studies.md``: the study file, the table's schema, determinism).
Everything here calls the library (``geardyn::study``): the plan, the shard
runner and the merge; nothing runs the command line.

    >>> import geardyn.study as gs
    >>> st = gs.load("scenarios/study.toml")          # or gs.loads(text), gs.Study(dict)
    >>> res = gs.run(st, out="out/study", threads=2)   # local: rayon threads
    >>> res = gs.run(st, backend="ray", shards=4, out="out/ray")   # Ray tasks, merged
    >>> res.table()                                     # pyarrow.Table (same bytes either way)

``run(..., backend="ray")`` runs shard ``i/K`` as Ray task ``i`` (each task
calls the library's shard runner through this binding into
``out/shards/shard-I-of-K``; the folders must be on a file system the driver
sees: a local cluster, or a shared one) and merges the shard folders with the
library's merge into ``out``. The merged ``results.parquet`` is the same
file, byte for byte, as a local run's, at any thread count and any ``K``.

Units are those of the scenario fields (SI unless a name says ``_um``,
``_rpm``, ...) and of the metrics' ``unit``.
"""
from __future__ import annotations

import os
import tempfile
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from ._geardyn import Study, merge_shards

__all__ = ["Study", "StudyResult", "load", "loads", "run", "run_shard", "merge", "read_table"]

PathLike = Union[str, "os.PathLike[str]"]


def load(path: PathLike) -> Study:
    """The study file at ``path`` (its ``study.scenario`` is read relative to
    the file's folder). Bad input raises ``geardyn.InputError`` naming the
    file, the dotted field, the value and the valid range."""
    return Study.load(os.fspath(path))


def loads(text: str, label: str = "string", base_dir: Optional[PathLike] = None) -> Study:
    """A study file's TOML ``text`` (``label`` in messages; a
    ``study.scenario`` is read relative to ``base_dir``)."""
    return Study.loads(text, label, None if base_dir is None else os.fspath(base_dir))


def _study(study: Union[Study, PathLike, Mapping[str, Any]]) -> Study:
    if isinstance(study, Study):
        return study
    if isinstance(study, Mapping):
        return Study(dict(study))
    return load(study)


class StudyResult:
    """The folder a study was written to and its summary.

    Attributes:
        out: the folder (``results.parquet``, ``results.csv``,
            ``schema.json``, ``summary.json``, ``study.json``, ``study.toml``,
            ``series/`` with ``[series]``; with shards also ``shards/``).
        summary: ``summary.json`` as a dict (``runs``, ``status`` counts by
            status, ``table``; a local run also ``reused_runs``,
            ``computed_runs``, ``elapsed_s`` [s]).
        shards: the shard summaries (one per shard; empty for an unsharded
            local run; on Ray each also has the worker process's ``pid``).
        backend: ``"local"`` or ``"ray"``.
        elapsed_s: wall time of the whole call [s] (not part of the table).
    """

    def __init__(self, out: str, summary: Dict[str, Any], shards: List[Dict[str, Any]], backend: str, elapsed_s: float):
        self.out = out
        self.summary = summary
        self.shards = shards
        self.backend = backend
        self.elapsed_s = elapsed_s

    @property
    def table_path(self) -> str:
        """``out/results.parquet``."""
        return os.path.join(self.out, "results.parquet")

    @property
    def csv_path(self) -> str:
        """``out/results.csv``."""
        return os.path.join(self.out, "results.csv")

    def table(self) -> Any:
        """The result table as a ``pyarrow.Table`` (needs pyarrow)."""
        return read_table(self.table_path)

    def to_pandas(self) -> Any:
        """The result table as a pandas DataFrame (needs pyarrow and pandas)."""
        return self.table().to_pandas()

    def __repr__(self) -> str:
        return f"StudyResult(out={self.out!r}, backend={self.backend!r}, runs={self.summary.get('runs')}, status={self.summary.get('status')})"


def read_table(path: PathLike) -> Any:
    """A study table (``results.parquet``, or a study folder holding one) as
    a ``pyarrow.Table``. Columns: ``run`` (uint64), the varied fields, the
    metrics (float64, null when the run failed), ``status``, ``message``,
    ``steps``, ``rhs_evaluations`` (``docs/studies.md``)."""
    import pyarrow.parquet as pq

    p = os.fspath(path)
    if os.path.isdir(p):
        p = os.path.join(p, "results.parquet")
    return pq.read_table(p)


def run_shard(study: Union[Study, PathLike, Mapping[str, Any]], shard: str, out: PathLike, threads: int = 0) -> Dict[str, Any]:
    """Runs shard ``"i/K"`` of ``study`` into the folder ``out`` on
    ``threads`` threads (0: all cores), resuming a folder interrupted before
    (``geardyn study run --shard i/K``). Releases the GIL. Returns the
    shard's summary."""
    return _study(study).run(os.fspath(out), shard, threads)


def merge(dirs: Sequence[PathLike], out: PathLike) -> Dict[str, Any]:
    """Merges finished shard folders (every shard of one ``K``) into
    ``out`` (``geardyn study merge``): the unsharded run's table, byte for
    byte. Returns the merge summary."""
    return merge_shards([os.fspath(d) for d in dirs], os.fspath(out))


def _shard_dirs(out: str, shards: int) -> List[str]:
    return [os.path.join(out, "shards", f"shard-{i}-of-{shards}") for i in range(shards)]


def _ray_shard(study: Study, shard: str, folder: str, threads: int) -> Dict[str, Any]:
    """The body of one Ray task: the library's shard runner via the binding
    (the summary gets the worker's ``pid``)."""
    summary = study.run(folder, shard, threads)
    summary["pid"] = os.getpid()
    return summary


def run(
    study: Union[Study, PathLike, Mapping[str, Any]],
    backend: str = "local",
    shards: int = 1,
    out: Optional[PathLike] = None,
    threads: int = 0,
) -> StudyResult:
    """Runs a study and writes its table into ``out``.

    Args:
        study: a ``Study``, a study file path, or a dict shaped like the file.
        backend: ``"local"`` (this process, rayon threads) or ``"ray"`` (one
            Ray task per shard; uses the running Ray instance, or starts a
            local one with ``ray.init()`` and shuts it down afterwards).
        shards: ``K ≥ 1``. Locally, ``K > 1`` runs the shards one after the
            other (for checking); on Ray they run in parallel.
        out: the output folder (default: a new temporary folder).
        threads: threads per run of a shard (0: all cores locally; on Ray,
            0 means 1 thread per task and each task asks Ray for that many CPUs).

    Returns:
        A ``StudyResult``; its ``table()`` is the same Parquet file, byte for
        byte, whichever backend, thread count and ``shards``. A failed run is
        a row with its status (``failed``, ``invalid``, ...), not an exception;
        bad input raises ``InputError``, Ctrl-C ``KeyboardInterrupt``.
    """
    import time

    if backend not in ("local", "ray"):
        raise ValueError(f"backend = {backend!r} is not supported: \"local\" or \"ray\"")
    if not isinstance(shards, int) or isinstance(shards, bool) or shards < 1:
        raise ValueError(f"shards = {shards!r} is out of range: an integer >= 1")
    if not isinstance(threads, int) or isinstance(threads, bool) or threads < 0:
        raise ValueError(f"threads = {threads!r} is out of range: an integer >= 0 (0: default)")
    st = _study(study)
    out = os.fspath(out) if out is not None else tempfile.mkdtemp(prefix="geardyn-study-")
    start = time.perf_counter()
    if backend == "local" and shards == 1:
        summary = st.run(out, "0/1", threads)
        return StudyResult(out, summary, [], backend, time.perf_counter() - start)
    dirs = _shard_dirs(out, shards)
    if backend == "local":
        parts = [st.run(d, f"{i}/{shards}", threads) for i, d in enumerate(dirs)]
    else:
        parts = _run_on_ray(st, dirs, max(threads, 1))
    summary = merge(dirs, out)
    return StudyResult(out, summary, parts, backend, time.perf_counter() - start)


def _run_on_ray(st: Study, dirs: List[str], threads: int) -> List[Dict[str, Any]]:
    import ray

    started = not ray.is_initialized()
    if started:
        ray.init()
    try:
        task = ray.remote(num_cpus=threads)(_ray_shard)
        k = len(dirs)
        study_ref = ray.put(st)
        refs = [task.remote(study_ref, f"{i}/{k}", d, threads) for i, d in enumerate(dirs)]
        return list(ray.get(refs))
    finally:
        if started:
            ray.shutdown()
