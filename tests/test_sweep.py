import os
import random
import signal
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import cleansweep
import cleansweep.bundled
from cleansweep import sweep
from conftest import ROOT, assert_clean_error, wait_until

VAC = ROOT / "behaviors" / "vacuum.sweep"


def write_exp(tmp_path, body: str, name="exp.toml") -> Path:
    p = tmp_path / name
    p.write_text(body.replace("VAC", str(VAC)))
    return p


SMALL = """
[experiment]
name = "small"
seeds = 3
max_steps = 100000

[grid]
behavior = ["VAC"]
agents = [1]

[grid.overrides]
"b1.gain" = [0.5, 1.0]
"""


def test_sweep_results_match_single_runs_and_report_is_hand_checked(tmp_path, run_cli):
    exp = write_exp(tmp_path, SMALL)
    r = sweep.run(exp, tmp_path / "out")
    assert r["ran"] == 6 and r["skipped"] == 0
    df = sweep.load(tmp_path / "out")
    assert len(df) == 6 and set(df["b1.gain"]) == {0.5, 1.0}
    for gain in (0.5, 1.0):
        b = cleansweep.parse_behavior(VAC.read_text().replace("b1 = avoid_static_obstacle(fo, gain: 0.65", f"b1 = avoid_static_obstacle(fo, gain: {gain}"))
        singles = [cleansweep.run(seed=s, behavior=b).summary for s in range(3)]
        got = df[df["b1.gain"] == gain].sort_values("seed")
        assert list(got["time_to_clean"]) == [s["time_to_clean"] for s in singles]
    # the report's numbers, by hand
    code, out, err = run_cli("report", tmp_path / "out", "--compare", "0", "1")
    assert code == 0, err
    from cleansweep.sweep.report import cliffs_delta as cd

    t0 = df[df["b1.gain"] == 0.5]["time_to_clean"].to_numpy()
    t1 = df[df["b1.gain"] == 1.0]["time_to_clean"].to_numpy()
    by_hand = (sum(a > b for a in t0 for b in t1) - sum(a < b for a in t0 for b in t1)) / 9
    assert f"Cliff's delta {by_hand:+.2f}" in out and cd(t0, t1) == pytest.approx(by_hand)
    import csv

    rows = list(csv.DictReader((tmp_path / "out" / "report.csv").open()))
    assert [int(r["runs"]) for r in rows] == [3, 3]
    for r, gain in zip(rows, (0.5, 1.0)):
        g = df[df["b1.gain"] == gain]
        assert float(r["median_time"]) == np.median(g["time_to_clean"])
        assert float(r["mean_time"]) == pytest.approx(np.mean(g["time_to_clean"]))
        assert float(r["vacuum_share"]) == pytest.approx(np.median(g["vacuum_fraction"]))
        assert int(r["completed"]) == int(g["completed"].sum())
    from cleansweep.sweep.report import cliffs_delta

    assert cliffs_delta([1, 2, 3], [1, 2, 3]) == 0.0
    assert cliffs_delta([5, 6], [1, 2]) == 1.0
    assert cliffs_delta([1, 4], [2, 3]) == 0.0
    assert (tmp_path / "out" / "report.md").read_text().count("|") > 20
    assert (tmp_path / "out" / "plots" / "coverage.png").exists()
    # nothing left to do: a second run skips everything
    r2 = sweep.run(exp, tmp_path / "out")
    assert r2["ran"] == 0 and r2["skipped"] == 6


def test_parallel_and_sequential_agree(tmp_path):
    exp = write_exp(tmp_path, SMALL.replace("seeds = 3", "seeds = 6"))
    sweep.run(exp, tmp_path / "one", workers=1)
    sweep.run(exp, tmp_path / "two", workers=2)
    a = sweep.load(tmp_path / "one").drop(columns=["seconds"])
    b = sweep.load(tmp_path / "two").drop(columns=["seconds"])
    assert a.to_json() == b.to_json()


def test_ray_executor_equals_embedded(tmp_path):
    exp = write_exp(tmp_path, SMALL)
    sweep.run(exp, tmp_path / "embedded")
    sweep.run(exp, tmp_path / "ray", executor="ray", workers=2)
    a = sweep.load(tmp_path / "embedded").drop(columns=["seconds"])
    b = sweep.load(tmp_path / "ray").drop(columns=["seconds"])
    assert a.to_json() == b.to_json()


KILLABLE = """
[experiment]
name = "killable"
seeds = 200
max_steps = 100000

[grid]
behavior = ["VAC"]
agents = [1]

[grid.overrides]
"b1.gain" = [0.5, 0.65, 0.8, 1.0, 1.2]
"""


def _rows(db: Path):
    con = sqlite3.connect(db)
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    rows = con.execute("SELECT combo, seed, summary FROM runs").fetchall()
    con.close()
    assert len(rows) == len({(c, s) for c, s, _ in rows}), "a run is duplicated"
    return rows


def _count(db: Path) -> int:
    """Finished runs in a sweep's database while the sweep writes it (0 before it exists)."""
    if not db.exists():
        return 0
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)
        try:
            return con.execute("SELECT count(*) FROM runs").fetchone()[0]
        finally:
            con.close()
    except sqlite3.OperationalError:  # the schema is not written yet
        return 0


def _resident_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        return next(int(x.split()[1]) for x in f if x.startswith("VmRSS:")) / 1024


def test_a_sweep_of_a_hundred_million_runs_starts_at_once_in_little_memory(tmp_path):
    # ten behaviors x ten team sizes x a million seeds: the runs are made as the workers take them, never
    # listed (listed, they held 7 GB before the first run began); the sweep is killed once it has run some
    exp = write_exp(
        tmp_path,
        "[experiment]\nseeds = 1000000\nmax_steps = 5\n[grid]\n"
        'behavior = ["vacuum", "spiral", "random_bounce", "roomba", "boustrophedon", "wall_follow", "tuned", '
        '"household", "mop_floor", "careful_everywhere"]\nagents = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n',
    )
    out = tmp_path / "huge"
    log = tmp_path / "huge.txt"
    with log.open("w") as sink:
        p = subprocess.Popen(
            [sys.executable, "-m", "cleansweep", "sweep", str(exp), "--out", str(out)],
            stdout=sink,
            stderr=subprocess.DEVNULL,
            env={**os.environ, "PYTHONUNBUFFERED": "1"},
        )
        try:
            reached = wait_until(lambda: _count(out / "results.sqlite") >= 50 or p.poll() is not None, timeout=240)
            assert reached and p.poll() is None, "the sweep ended (or stalled) before it held 50 runs"
            assert _resident_mb(p.pid) < 1000, f"{_resident_mb(p.pid):.0f} MB resident"
        finally:
            p.send_signal(signal.SIGKILL)
            p.wait()
    out_text = log.read_text()
    assert "100 combinations x 1000000 seeds = 100000000 runs" in out_text


def test_resume_after_kill_at_random_points(tmp_path):
    exp = write_exp(tmp_path, KILLABLE)
    out = tmp_path / "killed"
    db = out / "results.sqlite"
    rng = random.Random(5)
    counts = []
    for _ in range(3):
        # kill once the database holds a random number of new runs: the kill lands wherever the sweep is
        # then (mid-run, mid-transaction), on an idle machine and on a loaded one alike
        target = _count(db) + rng.randint(20, 150)
        p = subprocess.Popen(
            [sys.executable, "-m", "cleansweep", "sweep", str(exp), "--out", str(out), "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        try:
            reached = wait_until(lambda t=target, p=p: _count(db) >= t or p.poll() is not None, timeout=240)
            assert reached and p.poll() is None, f"the sweep ended (or stalled) before it held {target} runs"
        finally:
            p.send_signal(signal.SIGKILL)
            p.wait()
        counts.append(len(_rows(db)))
    assert counts == sorted(counts) and counts[0] >= 20, counts
    assert counts[-1] < 1000, counts
    code = subprocess.run([sys.executable, "-m", "cleansweep", "sweep", str(exp), "--out", str(out), "--quiet"]).returncode
    assert code == 0
    resumed = _rows(out / "results.sqlite")
    assert len(resumed) == 1000
    sweep.run(exp, tmp_path / "clean")
    whole = _rows(tmp_path / "clean" / "results.sqlite")
    assert sorted(resumed) == sorted(whole), "a resumed sweep differs from an uninterrupted one"


def test_a_second_sweep_into_a_folder_being_written_is_refused(tmp_path, run_cli):
    exp = write_exp(tmp_path, KILLABLE)
    out = tmp_path / "busy"
    db = out / "results.sqlite"
    p = subprocess.Popen(
        [sys.executable, "-m", "cleansweep", "sweep", str(exp), "--out", str(out), "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        assert wait_until(lambda: _count(db) >= 5 or p.poll() is not None, timeout=240) and p.poll() is None
        # the same sweep again, and one that would move the results aside: both refused, nothing touched, and
        # nothing said but the error (no plan line of runs it will not run)
        for extra in ([], ["--new"]):
            code, out_text, err = run_cli("sweep", exp, "--out", out, *extra)
            assert_clean_error(code, out_text, err, f"another sweep is writing into this folder (pid {p.pid} on ")
            assert out_text == "", out_text
        assert p.poll() is None and not list(out.glob("results-*.sqlite"))
    finally:
        p.send_signal(signal.SIGKILL)
        p.wait()
    # the lock went with the killed process: the next sweep takes the folder and finishes the runs
    code, out_text, err = run_cli("sweep", exp, "--out", out, "--quiet")
    assert code == 0, err
    assert _count(db) == 1000


def test_a_sweep_on_a_filesystem_without_locks_runs_unlocked(tmp_path, monkeypatch):
    import errno
    import fcntl

    def no_locks(f, op):
        raise OSError(errno.ENOLCK, "No locks available")

    monkeypatch.setattr(fcntl, "flock", no_locks)
    exp = write_exp(tmp_path, SMALL)
    r = sweep.run(exp, tmp_path / "nfs")
    assert r["ran"] == r["total"] > 0
    assert len(_rows(tmp_path / "nfs" / "results.sqlite")) == r["total"]


@pytest.mark.parametrize(
    "body, needles",
    [
        ("[experiment\nseeds = 3\n", ["exp.toml:1:", "not valid TOML"]),
        ("[experiment]\nseeds = " + "[" * 50_000 + "]" * 50_000 + "\n", ["exp.toml", "nested too deep to read"]),
        ("[experiment]\nseeds = 3\nseedz = 4\n", ["exp.toml:3:", "unknown key `seedz`"]),
        ("[experiment]\nseeds = -3\n", ["exp.toml:2:", "`seeds` must be"]),
        (
            '[grid]\nbehavior = ["VAC"]\n[grid.overrides]\n"b1.gian" = [1]\n',
            ["exp.toml:4:", "override path `b1.gian` matches nothing", "did you mean `b1.gain`?"],
        ),
        ('[grid]\nbehavior = ["nope.sweep"]\n', ["exp.toml:2:", "behavior file `nope.sweep` not found"]),
        ("[grid]\nagents = [0]\n", ["exp.toml:2:", "`agents` must be"]),
        ("[grid.comm]\nlag = [1]\n", ["exp.toml:2:", "unknown communication parameter `lag`"]),
        ('[search]\ntrials = 5\n[search.params]\n"b1.gain" = [2, 1]\n', ["exp.toml:4:", "search range for `b1.gain`"]),
    ],
)
def test_bad_experiment_files_name_file_and_line(tmp_path, run_cli, body, needles):
    exp = write_exp(tmp_path, body)
    code, out, err = run_cli("sweep", exp, "--out", tmp_path / "o")
    assert_clean_error(code, out, err, *needles)
    assert not (tmp_path / "o").exists(), "nothing runs, nothing is written, before the file is sound"


def test_every_mistake_in_an_experiment_file_is_reported_at_once(tmp_path, run_cli):
    exp = write_exp(
        tmp_path,
        '[experiment]\nseeds = 0\n[grid]\nbehavior = ["nope.sweep", "vacuum"]\nagents = [1, "x"]\nworld = ["nowhere"]\n'
        '[grid.comm]\nlag = [1]\n[grid.overrides]\n"b1.gian" = [1]\n',
    )
    code, out, err = run_cli("sweep", exp, "--out", tmp_path / "o")
    assert code == 2 and "Traceback" not in err, err
    said = [line.removeprefix("cleansweep: error: ").removeprefix(str(exp)) for line in err.strip().splitlines()]
    assert said == [
        ":2: `seeds` must be a whole number in 1..=1000000, got 0",
        f":4: behavior file `nope.sweep` not found (looked for {tmp_path / 'nope.sweep'}), nor a bundled behavior (bundled: "
        + ", ".join(sorted(cleansweep.bundled.bundled_behaviors()))
        + ")",
        ":5: `agents` must be whole numbers in 1..=10000, got 'x'",
        f":6: unknown world `nowhere`: no such world file (looked for {tmp_path / 'nowhere'}), nor a bundled world (worlds: paper, "
        + ", ".join(cleansweep.bundled.bundled_worlds())
        + ")",
        ":8: unknown communication parameter `lag` (the medium has range, delay, loss)",
        ":10: override path `b1.gian` matches nothing in vacuum (did you mean `b1.gain`?) (paths are STATEMENT.param or ASSEMBLAGE.MEMBER.gain)",
        ": 6 errors",
    ], err
    assert not (tmp_path / "o").exists(), "nothing runs, nothing is written, before the file is sound"


def test_foreign_corrupt_and_changed_databases_are_refused(tmp_path, run_cli):
    exp = write_exp(tmp_path, SMALL)
    d = tmp_path / "d"
    d.mkdir()
    (d / "results.sqlite").write_text("my thesis notes")
    code, out, err = run_cli("sweep", exp, "--out", d)
    assert_clean_error(code, out, err, "not a SQLite database")
    assert (d / "results.sqlite").read_text() == "my thesis notes"
    con = sqlite3.connect(d / "other.sqlite")
    con.execute("CREATE TABLE t (x)")
    con.commit()
    con.close()
    os.replace(d / "other.sqlite", d / "results.sqlite")
    code, out, err = run_cli("sweep", exp, "--out", d)
    assert_clean_error(code, out, err, "not a cleansweep sweep")
    # a sweep's database, then damaged in the middle
    good = tmp_path / "good"
    sweep.run(exp, good)
    raw = bytearray((good / "results.sqlite").read_bytes())
    raw[100:4000] = b"\x00\xff" * 1950
    (good / "results.sqlite").write_bytes(bytes(raw))
    code, out, err = run_cli("sweep", exp, "--out", good)
    assert code == 2 and "refusing" in err and "Traceback" not in err and out == ""
    # a changed experiment
    ch = tmp_path / "changed"
    sweep.run(exp, ch)
    exp2 = write_exp(tmp_path, SMALL.replace("[0.5, 1.0]", "[0.5, 1.5]"), "exp2.toml")
    code, out, err = run_cli("sweep", exp2, "--out", ch)
    assert_clean_error(code, out, err, "different experiment", "--new")
    assert out == "", "a refused sweep prints no plan of runs it will not run"
    code, out, err = run_cli("sweep", exp2, "--out", ch, "--new", "--quiet")
    assert code == 0, err
    assert len(list(ch.glob("results-*.sqlite"))) == 1, "the older results are kept aside"


def test_report_on_a_folder_that_is_not_a_sweep(tmp_path, run_cli):
    code, out, err = run_cli("report", tmp_path)
    assert_clean_error(code, out, err, "no results.sqlite")
    (tmp_path / "results.sqlite").write_bytes(b"")  # a path to the store itself names the folder to give
    code, out, err = run_cli("report", tmp_path / "results.sqlite")
    assert_clean_error(code, out, err, "is the store itself: give the sweep's folder")


def test_the_tuned_preset_beats_the_targets_on_fresh_rooms():
    b = cleansweep.load_behavior(ROOT / "behaviors" / "tuned.sweep")
    out = cleansweep.run_batch(range(10), behavior=b)
    assert all(o["completed"] for o in out)
    assert np.median([o["ratio_to_lower_bound"] for o in out]) < 2.0
    assert np.median([o["milestones"]["0.99"] / o["lower_bound"] for o in out]) < 1.55


def test_task_names_are_aliases_in_experiment_files(tmp_path):
    from cleansweep.sweep.jobs import behavior_for

    by_name = write_exp(tmp_path, '[experiment]\nseeds = 1\n[grid]\nbehavior = ["vacuum"]\n[grid.overrides]\n"avoid.gain" = [0.9]\n')
    e1 = sweep.load_experiment(by_name)
    (tmp_path / "exp.toml").write_text('[experiment]\nseeds = 1\n[grid]\nbehavior = ["vacuum"]\n[grid.overrides]\n"b1.gain" = [0.9]\n')
    e2 = sweep.load_experiment(tmp_path / "exp.toml")
    t1, t2 = behavior_for(e1.combos[0]).tree(), behavior_for(e2.combos[0]).tree()
    assert t1 == t2 and "gain: 0.9" in t1


def test_experiments_sweep_over_world_files(tmp_path):
    (tmp_path / "rooms").mkdir()
    (tmp_path / "rooms" / "two.toml").write_text(
        "format = 1\nwidth = 20\nheight = 10\n[[wall]]\npoints = [[10, 0], [10, 4]]\n[[wall]]\npoints = [[10, 6], [10, 10]]\n[[start]]\nx = 2\ny = 2\n"
    )
    exp = write_exp(tmp_path, '[experiment]\nseeds = 2\nmax_steps = 20000\n[grid]\nbehavior = ["vacuum_planned"]\nworld = ["flat", "rooms/two.toml"]\n')
    e = sweep.load_experiment(exp)
    assert [c.world for c in e.combos] == ["flat", "rooms/two.toml"]
    r = sweep.run(exp, tmp_path / "out")
    assert r["ran"] == 4
    con = sqlite3.connect(tmp_path / "out" / "results.sqlite")
    rows = con.execute("SELECT combo, seed, summary FROM runs").fetchall()
    con.close()
    import json

    by_world = {}
    for combo, _seed, summary in rows:
        world = next(c.world for c in e.combos if c.id == combo)
        by_world.setdefault(world, []).append(json.loads(summary))
    assert by_world["flat"][0]["cleanable_cells"] != by_world["rooms/two.toml"][0]["cleanable_cells"]
    # the same as single runs in those worlds
    s = cleansweep.run(world=tmp_path / "rooms" / "two.toml", behavior="vacuum_planned", seed=0, max_steps=20000).summary
    assert s in by_world["rooms/two.toml"]
    # a paper-room combination keeps its id (no world text in its settings)
    assert "world_sha" not in sweep.parse_experiment('[grid]\nbehavior = ["vacuum"]\n').combos[0].settings()


@pytest.mark.parametrize(
    "body, needles",
    [
        ('[grid]\nworld = ["flta"]\n', ["exp.toml:2:", "unknown world `flta`", "did you mean `flat`?"]),
        ('[grid]\nworld = ["bad.toml"]\n', ["exp.toml:2:", "world `bad.toml` has", "W002"]),
    ],
)
def test_bad_worlds_in_experiment_files(tmp_path, run_cli, body, needles):
    (tmp_path / "bad.toml").write_text("format = 1\nwidth = 10\nheight = 10\nwalls = 3\n")
    exp = write_exp(tmp_path, body)
    code, out, err = run_cli("sweep", exp, "--out", tmp_path / "o")
    assert_clean_error(code, out, err, *needles)
