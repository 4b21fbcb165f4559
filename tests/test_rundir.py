import csv
import hashlib
import json

import pytest

import cleansweep
from cleansweep.rundir import RunDirError
from cleansweep.verify import load_run_dir, recompute, verify_run_dir

GOLDEN_SEED0 = "bedae1ac1747f8a6b98929ce15b29bb0bf44d0ee547297b75922e67f0ceef3cc"  # as in crates/cleansweep-sim/tests/determinism.rs


@pytest.fixture(scope="module")
def seed0_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "seed0"
    cleansweep.run(seed=0).save(out)
    return out


def test_files_and_fields_follow_the_contract(seed0_dir):
    assert sorted(p.name for p in seed0_dir.iterdir()) == ["cleaning.json", "figure.png", "summary.json", "trace.csv", "world.json"]
    w = json.loads((seed0_dir / "world.json").read_text())
    for k in ("width", "height", "cell_size", "robot_radius", "swath_width", "max_speed", "obstacles", "start", "cleanable"):
        assert k in w
    assert (w["width"], w["height"], w["cell_size"], w["robot_radius"], w["swath_width"], w["max_speed"]) == (64, 64, 1, 0.5, 1, 1)
    assert set(w["obstacles"][0]) == {"x", "y", "r"}
    assert len(w["start"]) == 1 and len(w["start"][0]) == 2
    assert len(w["cleanable"]) == 64 and all(len(row) == 64 and set(row) <= {"0", "1"} for row in w["cleanable"])
    with (seed0_dir / "trace.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "agent", "x", "y", "heading", "state", "vacuum"]
    assert rows[1][0] == "0" and rows[1][6] == "0"
    s = json.loads((seed0_dir / "summary.json").read_text())
    assert s == cleansweep.run(seed=0).summary
    assert len(rows) - 1 == s["steps"] + 1
    # obstacles cover 15% of the room, +-0.5 points (they do not overlap, so the areas add up)
    import math

    area = sum(math.pi * o["r"] ** 2 for o in w["obstacles"]) / (64 * 64)
    assert abs(area - 0.15) <= 0.005
    png = (seed0_dir / "figure.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


def test_golden_digest_matches_the_engine(seed0_dir):
    assert hashlib.sha256((seed0_dir / "trace.csv").read_bytes()).hexdigest() == GOLDEN_SEED0


def test_recomputed_figures_agree_with_the_summary(seed0_dir):
    rec, bad = verify_run_dir(seed0_dir)
    assert bad == []
    assert rec["completed"] and rec["overlaps"] == 0 and rec["max_step"] <= 1.0 + 1e-9


def test_cleaning_json_is_what_the_trace_gives_and_verify_catches_a_change(seed0_dir, tmp_path):
    import shutil

    c = json.loads((seed0_dir / "cleaning.json").read_text())
    s = json.loads((seed0_dir / "summary.json").read_text())
    assert len(c["clean_counts"]) == s["steps"] + 1 and c["clean_counts"][-1] == s["cleanable_cells"]
    assert len(c["clean_time"]) == 64 * 64 and sum(1 for x in c["clean_time"] if x != -1) == s["cleanable_cells"]
    assert max(x for x in c["clean_time"] if x is not None) == s["time_to_clean"]
    d = tmp_path / "tampered"
    shutil.copytree(seed0_dir, d)
    k = next(i for i, x in enumerate(c["clean_time"]) if x not in (-1, None))
    c["clean_time"][k] += 1
    (d / "cleaning.json").write_text(json.dumps(c))
    _, bad = verify_run_dir(d)
    assert bad == [f"cleaning.json: clean_time differs from the trace's (first at cell {k})"]


@pytest.mark.parametrize("seed", [21, 22, 23, 24])
def test_recomputation_agrees_on_unfinished_runs(tmp_path, seed):
    out = cleansweep.run(seed=seed, max_steps=2500).save(tmp_path / "r", figure=False)
    _, bad = verify_run_dir(out)
    assert bad == []


def test_tampering_is_detected(tmp_path, seed0_dir):
    import shutil

    d = tmp_path / "tampered"
    shutil.copytree(seed0_dir, d)
    s = json.loads((d / "summary.json").read_text())
    s["time_to_clean"] += 1
    s["time_by_state"]["vacuum"] -= 3
    (d / "summary.json").write_text(json.dumps(s))
    _, bad = verify_run_dir(d)
    assert any("time_to_clean" in b for b in bad) and any("time_by_state" in b for b in bad)
    # move one position into an obstacle
    w = json.loads((d / "world.json").read_text())
    o = w["obstacles"][0]
    lines = (d / "trace.csv").read_text().splitlines()
    f = lines[500].split(",")
    f[2], f[3] = str(o["x"]), str(o["y"])
    lines[500] = ",".join(f)
    (d / "trace.csv").write_text("\n".join(lines) + "\n")
    rd = load_run_dir(d)
    rec = recompute(rd.world, rd.trace, rd.state_names)
    assert rec["overlaps"] >= 1
    # the message says where: the agent, the time unit, what it overlaps and how deep
    assert "the first: agent 0 at t 499 overlaps obstacle 0 at" in rec["first_overlap"], rec["first_overlap"]
    assert f"by {o['r'] + rd.world['robot_radius']:.3g} units" in rec["first_overlap"]


def test_existing_directory_is_not_overwritten(tmp_path):
    out = tmp_path / "run"
    r = cleansweep.run(seed=1, max_steps=50)
    r.save(out, figure=False)
    before = (out / "summary.json").read_text()
    with pytest.raises(RunDirError, match="already exists"):
        cleansweep.run(seed=2, max_steps=50).save(out, figure=False)
    assert (out / "summary.json").read_text() == before
    cleansweep.run(seed=2, max_steps=50).save(out, figure=False, force=True)
    assert json.loads((out / "summary.json").read_text())["seed"] == 2
    assert [p.name for p in tmp_path.iterdir()] == ["run"], "no partial or old folders left behind"


def test_unwritable_target_leaves_nothing(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(RunDirError, match="cannot write"):
        cleansweep.run(seed=1, max_steps=20).save(blocker / "run")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_malformed_trace_is_reported_with_file_and_line(tmp_path, seed0_dir):
    import shutil

    d = tmp_path / "bad"
    shutil.copytree(seed0_dir, d)
    lines = (d / "trace.csv").read_text().splitlines()
    lines[10] = "9,0,1.5"
    (d / "trace.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(RunDirError, match=r"trace.csv:11: expected 7 fields, got 3"):
        load_run_dir(d)
    (d / "world.json").write_text("{ nope")
    with pytest.raises(RunDirError, match=r"world.json:1:3: malformed JSON"):
        load_run_dir(d)
    (d / "world.json").write_text('{"width": ' + "[" * 100_000 + "]" * 100_000 + "}")
    with pytest.raises(RunDirError, match=r"world.json: malformed JSON: nested too deep to read"):
        load_run_dir(d)
    with pytest.raises(RunDirError, match="missing"):
        load_run_dir(tmp_path)


def test_a_run_streamed_into_its_directory_writes_the_same_files(tmp_path):
    from cleansweep.api import run_args, run_into_dir
    from cleansweep.rundir import RECORD_FILES

    streamed = run_into_dir(run_args(seed=3, agents=2), tmp_path / "streamed", figure=False)
    cleansweep.run(seed=3, agents=2).save(tmp_path / "kept", figure=False)
    for name in RECORD_FILES:
        assert (tmp_path / "streamed" / name).read_bytes() == (tmp_path / "kept" / name).read_bytes(), name
    # the streamed run's trace is its file
    assert len(streamed.trace) == 2 * (streamed.summary["steps"] + 1)
    assert streamed.trace_file == tmp_path / "streamed" / "trace.csv"


def test_verify_checks_walls_and_polygons_of_world_json(seed0_dir, tmp_path):
    import shutil

    d = tmp_path / "walled"
    shutil.copytree(seed0_dir, d)
    w = json.loads((d / "world.json").read_text())
    assert w["walls"] == [] and w["polygons"] == [], "present, empty, in the paper's room (WORLDS.md)"
    x0, y0 = json.loads((d / "world.json").read_text())["start"][0]
    # a wall and a polygon over the start: every position there overlaps them
    w["walls"] = [{"points": [[x0 - 1, y0], [x0 + 1, y0]], "thickness": 0.3}]
    w["polygons"] = [{"points": [[x0 - 0.2, y0 - 0.2], [x0 + 0.2, y0 - 0.2], [x0, y0 + 0.2]], "kind": "box", "fragile": False}]
    (d / "world.json").write_text(json.dumps(w))
    rec, bad = verify_run_dir(d)
    assert rec["overlaps"] >= 2 and any("overlap" in b for b in bad)
