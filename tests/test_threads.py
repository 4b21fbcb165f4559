"""A run's bytes do not depend on its threads (issue 14): a team shared out over threads (150 robots or more,
with 1,000 square units of room each) gives the same trace.csv and summary.json on 1, 2 and 8 threads, from the
command line and the API."""

import hashlib
import json

from conftest import assert_clean_error


def test_the_same_trace_on_any_number_of_threads(run_cli, tmp_path):
    digests, summaries = set(), set()
    for threads in ("1", "2", "8"):
        out = tmp_path / f"t{threads}"
        code, _, err = run_cli(
            "run",
            "--agents",
            "160",
            "--world",
            "paper_room_1024",
            "--max-steps",
            "120",
            "--seed",
            "3",
            "--threads",
            threads,
            "--out",
            out,
            "--no-figure",
            "--quiet",
        )
        assert code == 0, err
        digests.add(hashlib.sha256((out / "trace.csv").read_bytes()).hexdigest())
        s = json.loads((out / "summary.json").read_text())
        summaries.add(json.dumps(s, sort_keys=True))
    assert len(digests) == 1 and len(summaries) == 1


def test_the_api_takes_threads_and_checks_them():
    import pytest

    import cleansweep as cs

    one = cs.run(agents=160, world="paper_room_1024", max_steps=60, seed=1, threads=1)
    two = cs.run(agents=160, world="paper_room_1024", max_steps=60, seed=1, threads=2)
    assert one.summary == two.summary
    assert (one.trace.x == two.trace.x).all() and (one.trace.y == two.trace.y).all()
    with pytest.raises(cs.ConfigError, match="threads must be a whole number"):
        cs.run(threads=1.5)


def test_bad_threads_on_the_command_line(run_cli):
    assert_clean_error(*run_cli("run", "--threads", "-2", "--no-save"), "--threads must not be negative")
    assert_clean_error(*run_cli("run", "--threads", "99999", "--no-save"), "threads must be in 0..=1024")
