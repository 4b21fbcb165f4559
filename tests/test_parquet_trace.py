"""trace.parquet (issue 14): `cleansweep run --trace parquet` streams the trace as Parquet; pandas, polars and
DuckDB read it; it holds the same rows as trace.csv, bit for bit; verify, the figure and the viewer's data read
it; `--trace none` writes no trace, and what needs one says so."""

import hashlib
import json

import numpy as np
import pytest

from conftest import assert_clean_error


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    """The same run (three agents, seed 4) with trace.csv and with trace.parquet."""
    from cleansweep.cli import main

    d = tmp_path_factory.mktemp("pq")
    for fmt in ("csv", "parquet"):
        assert main(["run", "--agents", "3", "--seed", "4", "--max-steps", "1500", "--trace", fmt, "--out", str(d / fmt), "--quiet"]) == 0
    return d / "csv", d / "parquet"


def test_parquet_holds_the_csv_rows_bit_for_bit(both):
    from cleansweep.records import load_trace

    csv_dir, pq_dir = both
    assert not (pq_dir / "trace.csv").exists() and (pq_dir / "trace.parquet").exists()
    assert (csv_dir / "summary.json").read_text() == (pq_dir / "summary.json").read_text()
    a, names_a = load_trace(csv_dir / "trace.csv")
    b, names_b = load_trace(pq_dir / "trace.parquet")
    assert names_a == names_b
    for col in ("t", "agent", "state", "vacuum"):
        assert np.array_equal(getattr(a, col), getattr(b, col)), col
    for col in ("x", "y", "heading"):
        assert getattr(a, col).tobytes() == getattr(b, col).tobytes(), col


def test_pandas_polars_and_duckdb_read_it(both):
    import duckdb
    import pandas as pd
    import polars as pl

    csv_dir, pq_dir = both
    path = pq_dir / "trace.parquet"
    ref = pd.read_csv(csv_dir / "trace.csv")
    df = pd.read_parquet(path)
    assert list(df.columns) == ["t", "agent", "x", "y", "heading", "state", "vacuum"]
    assert len(df) == len(ref)
    assert (df.state.astype(str).to_numpy() == ref.state.astype(str).to_numpy()).all()
    assert (df.vacuum.to_numpy() == ref.vacuum.astype(bool).to_numpy()).all()
    assert pl.read_parquet(path).shape == (len(ref), 7)
    ((n, last, agents),) = duckdb.sql(f"select count(*), max(t), count(distinct agent) from '{path}'").fetchall()
    assert (n, last, agents) == (len(ref), int(ref.t.max()), 3)


def test_verify_the_figure_and_the_viewer_read_it(both, run_cli):
    from cleansweep.viewer import build_data

    _, pq_dir = both
    assert (pq_dir / "figure.png").stat().st_size > 10_000
    code, out, err = run_cli("verify", pq_dir)
    assert code == 0 and "ok" in out, err
    data = build_data(pq_dir)
    assert len(data["trace"]["t"]) == (json.loads((pq_dir / "summary.json").read_text())["steps"] + 1) * 3


def test_no_trace_writes_none_and_verify_says_why(run_cli, tmp_path):
    out = tmp_path / "none"
    code, _, err = run_cli("run", "--trace", "none", "--max-steps", "300", "--out", out, "--quiet")
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == ["cleaning.json", "summary.json", "world.json"]
    code, _, err = run_cli("verify", out)
    assert code != 0 and "no trace.csv or trace.parquet" in err and "Traceback" not in err
    assert_clean_error(*run_cli("run", "--trace", "none", "--snapshot", "10", "--no-save"), "--snapshot")
    assert_clean_error(*run_cli("run", "--trace", "xml", "--no-save"), "--trace")


def test_a_damaged_parquet_trace_is_named(both, tmp_path, run_cli):
    import shutil

    _, pq_dir = both
    bad = tmp_path / "bad"
    shutil.copytree(pq_dir, bad)
    data = (bad / "trace.parquet").read_bytes()
    (bad / "trace.parquet").write_bytes(data[: len(data) // 2])
    code, _, err = run_cli("verify", bad)
    assert code != 0 and "trace.parquet" in err and "Traceback" not in err and "panicked" not in err
    assert hashlib.sha256(data).hexdigest() != hashlib.sha256((bad / "trace.parquet").read_bytes()).hexdigest()
