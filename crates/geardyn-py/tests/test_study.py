"""geardyn.study: the study table is the same file, byte for byte, on 1 and 2
threads, as 3 merged shards, through the CLI, and as shards run on a real
local Ray cluster; a diverging run is a row with its status; the table reads
back with pyarrow with the schema of docs/studies.md."""
from __future__ import annotations

import os
import pickle
import subprocess
import threading

import pytest

import geardyn
import geardyn.study as gs

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")

# The study of crates/geardyn/tests/it/study.rs with 4 Latin-hypercube
# samples: 2 steps × 2 backlashes × 4 stiffnesses = 16 short spur-pair runs
# with fixed-step RK4. RK4 is stable for ω_n h < 2.8 (its stability limit on
# the imaginary axis, Hairer–Wanner I §IV.2); the pair has ω_n ≈ 3.9e4 rad/s,
# so h = 1e-4 s (ω_n h ≈ 3.9) diverges and h = 2e-6 s does not.
STUDY = """
[study]
name = "python determinism check"
model = "spur-pair"
analysis = "time"
seed = 99
chunk_runs = 2
[base]
run.duration = 0.004
run.steady_state_from = 0.002
run.sample_rate_hz = 50000.0
solver.method = "rk4"
[[vary]]
fields = [{ path = "solver.step", values = [2e-6, 1e-4] }]
[[vary]]
fields = [{ path = "mesh.half_backlash_um", values = [0.0, 10.0] }]
[[vary]]
sampling = "latin-hypercube"
samples = 4
fields = [{ path = "mesh.stiffness_mean", name = "k_m", uniform = [2.7e8, 3.3e8] }]
[[metric]]
path = "dynamic_factor"
[[metric]]
path = "dte_rms_ac"
unit = "m"
"""
RUNS = 2 * 2 * 4

# docs/studies.md, "The result table": the columns and their Arrow types.
SCHEMA = [
    ("run", pa.uint64()),
    ("solver.step", pa.float64()),
    ("mesh.half_backlash_um", pa.float64()),
    ("k_m", pa.float64()),
    ("dynamic_factor", pa.float64()),
    ("dte_rms_ac", pa.float64()),
    ("status", pa.string()),
    ("message", pa.string()),
    ("steps", pa.uint64()),
    ("rhs_evaluations", pa.uint64()),
]


def read_bytes(p):
    with open(p, "rb") as f:
        return f.read()


@pytest.fixture(scope="module")
def study():
    return gs.loads(STUDY, "test_study.toml")


@pytest.fixture(scope="module")
def local(study, tmp_path_factory):
    """The reference: the whole study in this process on 2 threads."""
    out = tmp_path_factory.mktemp("local")
    res = gs.run(study, out=out, threads=2)
    return res, read_bytes(res.table_path)


def test_a_study_loads_from_text_file_and_dict_with_the_same_plan(study, tmp_path):
    assert study.runs == RUNS
    assert (study.model, study.analysis) == ("spur-pair", "time")
    p = tmp_path / "s.toml"
    p.write_text(STUDY, encoding="utf-8")
    assert gs.load(p).fingerprint == study.fingerprint
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
    assert gs.Study(tomllib.loads(STUDY)).fingerprint == study.fingerprint
    # Pickling (how a Ray task receives it) rebuilds the same plan.
    again = pickle.loads(pickle.dumps(study))
    assert again.fingerprint == study.fingerprint and again.runs == RUNS
    # The plan's values of a run: mixed radix, the last group fastest.
    assert study.values(RUNS - 1)[:2] == [1e-4, 10.0]
    assert [c["name"] for c in study.schema] == [n for n, _ in SCHEMA]


def test_bad_study_input_is_an_input_error_naming_the_field(study, tmp_path):
    with pytest.raises(geardyn.InputError, match=r"vary\[0\]\.fields\[0\]\.points"):
        gs.loads(STUDY.replace('values = [2e-6, 1e-4]', "linear = [2e-6, 1e-4], points = 1"), "bad.toml")
    with pytest.raises(geardyn.InputError, match="--shard"):
        study.run(str(tmp_path / "x"), "3/3")
    with pytest.raises(geardyn.InputError, match="no readable study.json"):
        gs.merge([tmp_path / "nothing-here"], tmp_path / "m")
    with pytest.raises(ValueError, match="backend"):
        gs.run(study, backend="dask", out=tmp_path / "y")


def test_one_and_two_threads_and_three_merged_shards_give_the_same_bytes(study, local, tmp_path):
    res, reference = local
    one = gs.run(study, out=tmp_path / "one", threads=1)
    assert read_bytes(one.table_path) == reference
    assert read_bytes(one.csv_path) == read_bytes(res.csv_path)
    three = gs.run(study, shards=3, out=tmp_path / "three", threads=1)
    assert len(three.shards) == 3 and sum(s["runs"] for s in three.shards) == RUNS
    assert read_bytes(three.table_path) == reference
    # The pure function of (study, run) gives the same file without a folder.
    assert study.table_bytes(list(range(RUNS)), threads=2) == reference
    # A rerun on the finished folder recomputes nothing and keeps the bytes.
    again = gs.run(study, out=res.out, threads=1)
    assert again.summary["reused_runs"] == RUNS and again.summary["computed_runs"] == 0
    assert read_bytes(res.table_path) == reference


def test_the_table_reads_back_with_pyarrow_and_the_diverging_runs_are_rows(study, local):
    res, _ = local
    t = res.table()
    assert [(f.name, f.type) for f in t.schema] == SCHEMA
    assert t.num_rows == RUNS
    rows = t.to_pylist()
    assert [r["run"] for r in rows] == list(range(RUNS))
    failed = 0
    for r in rows:
        if r["solver.step"] > 1e-5:
            # The diverging point (see STUDY): status, a message with the
            # time, null metrics.
            failed += 1
            assert r["status"] == "failed", r
            assert "diverged" in r["message"] and "t = " in r["message"], r["message"]
            assert r["dynamic_factor"] is None and r["dte_rms_ac"] is None
        else:
            assert r["status"] == "ok" and r["message"] == "", r
            assert 1.0 < r["dynamic_factor"] < 3.0, r
            # h = 2e-6 s over 4 ms, fixed-step RK4: 2000 steps (closed form).
            assert r["steps"] == 2000
    assert failed == RUNS // 2
    assert res.summary["status"]["failed"] == RUNS // 2 and res.summary["status"]["ok"] == RUNS // 2
    # Each float column carries its unit in the Arrow field metadata.
    assert t.schema.field("dte_rms_ac").metadata[b"unit"] == b"m"
    # pandas reads the same file.
    pd = pytest.importorskip("pandas")
    df = pd.read_parquet(res.table_path)
    assert list(df.columns) == [n for n, _ in SCHEMA] and len(df) == RUNS


def test_the_cli_writes_the_same_table(study, local, cli, tmp_path):
    _, reference = local
    p = tmp_path / "study.toml"
    p.write_text(STUDY, encoding="utf-8")
    out = tmp_path / "cli"
    r = subprocess.run([str(cli), "study", "run", str(p), "-o", str(out), "--threads", "1", "--json"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert read_bytes(out / "results.parquet") == reference


def test_a_study_run_releases_the_gil(study, tmp_path):
    # Another Python thread makes progress while the study runs (no wall-time assertion).
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    th = threading.Thread(target=ticker)
    th.start()
    try:
        study.run(str(tmp_path / "gil"), "0/1", 1)
    finally:
        done.set()
        th.join()
    assert len(ticks) > 1


@pytest.fixture(scope="module")
def ray_cluster():
    ray = pytest.importorskip("ray")
    # A real local cluster: a head node with 2 CPUs and its worker processes.
    ray.init(num_cpus=2, include_dashboard=False)
    try:
        yield ray
    finally:
        ray.shutdown()


def test_ray_shards_merge_to_the_local_table_byte_for_byte(study, local, ray_cluster, tmp_path):
    res, reference = local
    out = tmp_path / "ray"
    r = gs.run(study, backend="ray", shards=3, out=out)
    assert r.backend == "ray" and len(r.shards) == 3
    # The shards ran in Ray's worker processes, not in this one.
    assert all(s["pid"] != os.getpid() for s in r.shards)
    assert read_bytes(r.table_path) == reference
    assert read_bytes(r.csv_path) == read_bytes(res.csv_path)
    assert r.table().equals(res.table())
    assert r.summary["runs"] == RUNS and r.summary["status"]["failed"] == RUNS // 2
    for i, s in enumerate(r.shards):
        assert s["shard"] == f"{i}/3" and s["computed_runs"] == len(range(i, RUNS, 3))
        assert os.path.isfile(os.path.join(out, "shards", f"shard-{i}-of-3", "results.parquet"))


def test_ray_tasks_run_in_other_processes(ray_cluster):
    @ray_cluster.remote
    def pid():
        import geardyn  # noqa: F401  (the package imports in a Ray worker)

        return os.getpid()

    assert ray_cluster.get(pid.remote()) != os.getpid()
