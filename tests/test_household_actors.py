"""People, pets and clutter (WORLDS.md "Actors"), as a user meets them: world files, runs, the run
directory's records, `cleansweep verify`, the figure and the viewer."""

import json

import numpy as np
import pytest

import cleansweep
from cleansweep.records import load_actors, load_battery
from cleansweep.verify import verify_run_dir

HOUSE = """format = 1
width = 24
height = 14
[[wall]]
points = [[12, 0], [12, 5]]
[[wall]]
points = [[12, 8], [12, 14]]
[[obstacle]]
box = [16, 9, 19, 11]
kind = "table"
fragile = true
[[region]]
name = "hall"
kind = "hallway"
box = [0, 0, 12, 14]
[[region]]
name = "dining"
kind = "dining_room"
box = [12, 0, 24, 14]
[[start]]
x = 2
y = 2
[dock]
x = 1
y = 1
[[person]]
name = "ann"
route = [[3, 7], [10, 6.5], [14, 6.5], [21, 4], [14, 6.5], [10, 6.5]]
pause = [0, 10]
[[pet]]
name = "rex"
kind = "dog"
[[clutter]]
kind = "shoe"
count = 3
radius = 0.4
appear = [0, 300]
stay = [50, 200]
region = "hall"
[[clutter]]
kind = "toy"
count = 1
appear = [0, 50]
"""


@pytest.fixture(scope="module")
def house(tmp_path_factory):
    p = tmp_path_factory.mktemp("house") / "house.toml"
    p.write_text(HOUSE)
    return p


@pytest.fixture(scope="module")
def house_run(house, tmp_path_factory):
    d = tmp_path_factory.mktemp("house-run") / "run"
    r = cleansweep.run(world=house, behavior="household", seed=4, battery=900, max_steps=6000)
    r.save(d)
    return r, d


def test_the_run_directory_records_the_household(house_run):
    r, d = house_run
    world = json.loads((d / "world.json").read_text())
    assert [a["name"] for a in world["actors"]] == ["ann", "rex"]
    assert world["actors"][0] == {"name": "ann", "kind": "person", "radius": 0.75, "max_speed": 3.8}
    assert world["actors"][1]["kind"] == "pet" and world["actors"][1]["species"] == "dog"
    assert world["dock"] == {"x": 1.0, "y": 1.0}
    kinds = [c["kind"] for c in world["clutter"]]
    assert "toy" in kinds and all(set(c) == {"x", "y", "r", "kind", "appear", "remove"} for c in world["clutter"])
    # actors.csv: t,actor,x,y, one row per actor per time unit from 0
    lines = (d / "actors.csv").read_text().splitlines()
    assert lines[0] == "t,actor,x,y"
    assert len(lines) - 1 == 2 * (r.summary["steps"] + 1)
    assert lines[1].startswith("0,0,") and lines[2].startswith("0,1,")
    track = load_actors(d, world)
    assert track.shape == (r.summary["steps"] + 1, 2, 2)
    # summary.json's new keys
    s = r.summary
    assert set(s["actors"]) == {"contacts", "min_clearance", "time_intimate", "time_personal"}
    assert s["actors"]["time_intimate"] <= s["actors"]["time_personal"] <= s["steps"]
    assert isinstance(s["occluded_at_end"], int)
    bat = load_battery(d, 1)
    assert bat.shape == (s["steps"] + 1, 1) and bat[0, 0] == 1.0 and (bat >= 0).all() and (bat <= 1).all()


def test_verify_replays_the_household_and_catches_a_tampered_record(house_run, tmp_path, run_cli):
    r, d = house_run
    rec, bad = verify_run_dir(d)
    assert bad == [], bad
    code, out, err = run_cli("verify", str(d))
    assert code == 0 and "people, pets and clutter" in out, (out, err)
    import shutil

    t = tmp_path / "tampered"
    shutil.copytree(d, t)
    s = json.loads((t / "summary.json").read_text())
    s["actors"]["contacts"] += 3
    (t / "summary.json").write_text(json.dumps(s))
    lines = (t / "actors.csv").read_text().splitlines()
    parts = lines[10].split(",")
    parts[2] = str(float(parts[2]) + 6.0)  # a teleport: faster than anyone walks
    lines[10] = ",".join(parts)
    (t / "actors.csv").write_text("\n".join(lines) + "\n")
    code, out, err = run_cli("verify", str(t))
    assert code == 1
    assert "actors.contacts" in err and "above its max_speed" in err, err


def test_a_robot_on_clutter_is_caught(house_run, tmp_path):
    r, d = house_run
    import shutil

    t = tmp_path / "on-clutter"
    shutil.copytree(d, t)
    world = json.loads((t / "world.json").read_text())
    # move a piece under the robot's start, present from the start
    x0, y0 = world["start"][0]
    world["clutter"].append({"x": x0, "y": y0, "r": 0.4, "kind": "toy", "appear": 0, "remove": None})
    (t / "world.json").write_text(json.dumps(world))
    rec, bad = verify_run_dir(t)
    assert any("clutter: a robot overlaps the toy" in b for b in bad), bad


def test_same_seed_same_household_and_a_different_one_for_another(house):
    a = cleansweep.run(world=house, behavior="household", seed=9, max_steps=800)
    b = cleansweep.run(world=house, behavior="household", seed=9, max_steps=800)
    c = cleansweep.run(world=house, behavior="household", seed=10, max_steps=800)
    assert a.world["clutter"] == b.world["clutter"] and a.summary == b.summary
    assert a.world["clutter"] != c.world["clutter"]


def test_the_figure_and_the_viewer_draw_people_pets_and_clutter(house_run, tmp_path):
    r, d = house_run
    from cleansweep.viewer import build_data

    data = build_data(d)
    assert [a["name"] for a in data["actors"]["list"]] == ["ann", "rex"]
    assert len(data["actors"]["x"]) == 2 * (r.summary["steps"] + 1)
    assert data["clutter"] == r.world["clutter"]
    assert len(data["battery"]) == r.summary["steps"] + 1
    assert (d / "figure.png").stat().st_size > 10_000


def test_bad_casts_in_a_world_file_say_where(tmp_path, run_cli):
    head = "format = 1\nwidth = 20\nheight = 10\n[[wall]]\npoints = [[10, 0], [10, 10]]\n"
    p = tmp_path / "bad.toml"
    p.write_text(head + "[[person]]\nroute = [[2, 2], [18, 2]]\n")
    code, out, err = run_cli("world", "check", str(p))
    assert code == 1, (out, err)
    assert "Traceback" not in err
    assert f"{p}:7:" in err and "W005" in err and "crosses or brushes the wall" in err, err
    # a dock outside the room is reported with the rest, not in place of it
    d = tmp_path / "dock.toml"
    d.write_text(head + "[[person]]\nroute = [[2, 2], [18, 2]]\n[dock]\nx = 30\ny = 1\n")
    code, out, err = run_cli("world", "check", str(d))
    assert code == 1 and "3 errors" in err, err
    assert f"{d}:9:" in err and "the dock at (30, 1) is outside the room" in err, err
    assert f"{d}:7:" in err and "crosses or brushes the wall" in err, err
    q = tmp_path / "pet.toml"
    q.write_text(head + '[[pet]]\nkind = "parrot"\n[[clutter]]\nregion = "attic"\n')
    code, out, err = run_cli("world", "check", str(q))
    assert code == 1 and f"{q}:7:8" in err and '"dog" or "cat"' in err, err
    q.write_text(head + '[[clutter]]\nregion = "attic"\n')
    code, out, err = run_cli("world", "check", str(q))
    assert code == 1 and f"{q}:6:" in err and "no region is named `attic`" in err, err


def test_the_busy_flat_preset_runs_and_verifies(tmp_path, run_cli):
    d = tmp_path / "busy"
    code, out, err = run_cli("run", "--world", "flat_busy", "--behavior", "household", "--seed", "3", "--out", str(d))
    assert code == 0, err
    assert "actor contacts" in out and "under clutter" in out
    code, out, err = run_cli("verify", str(d))
    assert code == 0, err
    world = json.loads((d / "world.json").read_text())
    assert [a["kind"] for a in world["actors"]] == ["person", "person", "person", "pet"]
    assert len(world["clutter"]) <= 8
    track = load_actors(d, world)
    # people walk, and never faster than they can
    step = np.hypot(*np.diff(track, axis=0).transpose(2, 0, 1))
    assert step[:, 0].sum() > 20 and step.max() <= 3.8 + 1e-9


def test_the_household_report_writes_its_tables_and_plots(tmp_path, run_cli):
    out = tmp_path / "hh.md"
    code, o, err = run_cli("household-report", "--seeds", "2", "--out", str(out), "--quiet")
    assert code == 0, err
    text = out.read_text()
    for heading in ("## Operating modes on and off", "## People and pets on and off", "## Battery sizes"):
        assert heading in text
    assert "`flat_busy` | `household`" in text and "(one lower bound)" in text
    for png in ("household-modes.png", "household-people.png", "household-battery.png"):
        assert (tmp_path / "img" / png).stat().st_size > 5_000
    code, o, err = run_cli("household-report", "--seeds", "2", "--out", str(out), "--quiet")
    assert code != 0 and "--force" in err and "Traceback" not in err


def test_a_sweep_takes_batteries(tmp_path, run_cli):
    e = tmp_path / "bat.toml"
    e.write_text('[experiment]\nname = "b"\nseeds = 2\nmax_steps = 5000\n[grid]\nbehavior = ["household"]\nworld = ["flat"]\nbattery = ["none", 400]\n')
    code, o, err = run_cli("sweep", str(e), "--out", str(tmp_path / "s"))
    assert code == 0, err
    code, o, err = run_cli("report", str(tmp_path / "s"))
    assert code == 0, err
    assert "battery" in o, o
    e.write_text('[experiment]\nname = "b"\nseeds = 2\n[grid]\nbattery = [-3]\n')
    code, o, err = run_cli("sweep", str(e), "--out", str(tmp_path / "s2"))
    assert code == 2 and "bat.toml:5:" in err and "`battery` entries" in err, err
