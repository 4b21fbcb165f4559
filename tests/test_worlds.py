"""World files: read with every problem at once, run in, recorded and replayed."""

import json
import math
import re

import numpy as np
import pytest

import cleansweep
from conftest import assert_clean_error

HOUSE = """format = 1
name = "two rooms"
width = 24
height = 12

[[wall]]                    # a door from y = 4 to 7 into the second room
points = [[12, 0], [12, 4]]
[[wall]]
points = [[12, 7], [12, 12]]
[[wall]]                    # a cupboard corner the robot cannot enter: a 0.8-wide gap
points = [[18, 12], [18, 9.5], [24, 9.5]]
[[wall]]
points = [[19.1, 12], [19.1, 10.3]]

[[obstacle]]
circle = [5, 9, 0.4]
kind = "chair_leg"
fragile = true
[[obstacle]]
box = [15, 2, 18, 5]
kind = "table"

[[start]]
x = 2
y = 2
"""


@pytest.fixture
def house(tmp_path):
    p = tmp_path / "house.toml"
    p.write_text(HOUSE)
    return p


def test_a_world_file_checks_runs_and_replays(run_cli, house, tmp_path):
    code, out, err = run_cli("world", "check", house)
    assert code == 0 and "ok (24 x 12 units, 4 walls, 1 circles, 1 polygons" in out, err
    d = tmp_path / "run"
    code, out, err = run_cli("run", "--world", house, "--max-steps", "6000", "--out", d, "--quiet")
    assert code == 0, err
    w = json.loads((d / "world.json").read_text())
    assert len(w["walls"]) == 4 and w["walls"][0] == {"points": [[12.0, 0.0], [12.0, 4.0]], "thickness": 0.3}
    assert w["polygons"][0]["kind"] == "table" and w["start"] == [[2.0, 2.0]]
    code, out, err = run_cli("verify", d)
    assert code == 0 and "ok" in out, err
    s = json.loads((d / "summary.json").read_text())
    assert s["coverage"] > 0.5
    # no cell behind the narrow gap is cleanable, the cells under the table are not either
    rows = w["cleanable"]
    assert rows[11][18] == "0" and rows[3][16] == "0" and rows[0][0] == "1" and rows[5][20] == "1"


def test_the_python_api_takes_a_world_file(house):
    w = cleansweep.load_world(house)
    assert w.describe()["walls"] == 4
    a = cleansweep.run(world=house, max_steps=2000, seed=3)
    b = cleansweep.run(world=w, max_steps=2000, seed=3)
    assert a.summary == b.summary, "a path and a loaded world are the same world"
    assert len(a.world["walls"]) == 4
    # beside the wall x = 12 (below the door), the robot's centre keeps radius + half the thickness away
    tr = a.trace
    low = tr.y < 4.0 - 0.5
    assert low.any() and (abs(tr.x[low] - 12.0) >= 0.65 - 1e-9).all()
    # the file's one start places the first agent; the second is drawn from the seed (WORLDS.md: "drawn where absent")
    two = cleansweep.run(world=house, agents=2, max_steps=10, seed=3)
    assert two.world["start"][0] == w.describe()["starts"][0] and two.world["start"][1] != two.world["start"][0]
    with pytest.raises(cleansweep.ConfigError, match="start"):
        cleansweep.run(world=house, agents=2, max_steps=10, starts=[(2, 2)])


def test_every_mistake_in_a_world_file_is_reported_with_file_line_and_column(run_cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("format = 1\nwidth = 24\nheigth = 16\n[[wall]]\npoints = [[12, 0]]\n[[obstacle]]\ncircle = [5, 12]\n")
    code, out, err = run_cli("world", "check", bad)
    assert code == 1 and "Traceback" not in err
    for needle in ("W004", "needs `height`", "W002", f"{bad}:3:1", "did you mean `height`?", "W005", f"{bad}:5:10", "W003", f"{bad}:7:10", "4 errors"):
        assert needle in err, needle
    # each span underlined under its line, labelled with its code's meaning
    assert re.search(r"3 │ heigth = 16\n +│ ─+┬─+ *\n +│ +╰─+ unknown key or table\n", err), err
    diags = cleansweep.check_world(bad.read_text(), str(bad))
    assert [d.code for d in diags] == ["W004", "W002", "W005", "W003"]
    assert (diags[1].line, diags[1].column) == (3, 1)
    code, out, err = run_cli("run", "--world", bad, "--no-save")
    assert code == 2 and "W002" in err and "Traceback" not in err


@pytest.mark.parametrize(
    "args, needles",
    [
        (["run", "--world", "nowhere.toml", "--no-save"], ["no such world file"]),
        (["run", "--world", "house", "--no-save"], ["unknown world `house`"]),
        (["world", "check", "nowhere.toml"], ["no such world file"]),
    ],
)
def test_bad_world_arguments_are_one_clear_line(run_cli, args, needles):
    code, out, err = run_cli(*args)
    assert_clean_error(code, out, err, *needles)


def test_a_start_inside_a_solid_is_refused(tmp_path):
    src = "format = 1\nwidth = 10\nheight = 10\n[[obstacle]]\nbox = [2, 2, 5, 5]\n[[start]]\nx = 3\ny = 3\n"
    with pytest.raises(cleansweep.WorldFileError) as e:
        cleansweep.parse_world(src, "w.toml")
    assert "inside a solid" in str(e.value) and e.value.diagnostics[0].line == 7


def test_starts_that_overlap_are_refused_at_the_later_one(tmp_path, run_cli):
    src = "format = 1\nwidth = 10\nheight = 10\n[[start]]\nx = 3\ny = 3\n[[start]]\nx = 3.5\ny = 3.5\n"
    with pytest.raises(cleansweep.WorldFileError) as e:
        cleansweep.parse_world(src, "w.toml")
    d = e.value.diagnostics
    assert [x.code for x in d] == ["W005"] and d[0].line == 8, d
    assert "start 2 at (3.5, 3.5) overlaps start 1 at (3, 3)" in d[0].message
    p = tmp_path / "w.toml"
    p.write_text(src)
    code, out, err = run_cli("world", "check", str(p))
    assert code == 1 and f"{p}:8:5" in out + err and "Traceback" not in err, (out, err)


def test_the_bundled_worlds_are_listed_check_and_run(run_cli, tmp_path):
    from cleansweep.bundled import bundled_worlds

    names = list(bundled_worlds())
    assert {"hallway", "dining_room", "flat", "office"} <= set(names)
    code, out, err = run_cli("worlds")
    assert code == 0, err
    listed = [line.split()[0] for line in out.splitlines() if line.strip()]
    assert listed[0] == "paper" and set(names) <= set(listed)
    for name in names:
        w = cleansweep.load_world(name)
        r = cleansweep.run(world=name, max_steps=1500, seed=1)
        cleaned = r.summary["coverage"] * r.summary["cleanable_cells"]
        assert r.summary["cleanable_cells"] > 100 and cleaned > 0.05 * min(r.summary["cleanable_cells"], 2000), name
        assert len(r.world["walls"]) == w.describe()["walls"]
    # the default behavior in a world file (the paper's task with the planner) cleans every bundled world
    for name, most in (("hallway", 3.0), ("dining_room", 4.5), ("flat", 3.0), ("office", 3.0)):
        s = cleansweep.run(world=name, seed=0, max_steps=30_000).summary
        assert s["completed"] and s["ratio_to_lower_bound"] < most, (name, s["ratio_to_lower_bound"])
    # without the planner, the paper's straight pull gets stuck behind the flat's walls
    stuck = cleansweep.run(world="flat", seed=0, behavior="vacuum", max_steps=30_000).summary
    assert not stuck["completed"]
    code, out, err = run_cli("run", "--world", "flta", "--no-save")
    assert_clean_error(code, out, err, "unknown world `flta`", "did you mean `flat`?")


def test_world_show_draws_a_world_and_keeps_what_exists(run_cli, tmp_path):
    out = tmp_path / "flat.png"
    code, o, err = run_cli("world", "show", "flat", "--out", out)
    assert code == 0, err
    png = out.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    code, o, e = run_cli("world", "show", "flat", "--out", out)
    assert_clean_error(code, o, e, "already exists", "--force")
    assert out.read_bytes() == png


def test_runs_in_worlds_with_regions_report_them_and_verify_recomputes_them(tmp_path):
    import shutil

    from cleansweep.verify import verify_run_dir

    d = tmp_path / "flat"
    r = cleansweep.run(world="flat", seed=2, max_steps=30_000)
    r.save(d, figure=False)
    w = json.loads((d / "world.json").read_text())
    assert [x["name"] for x in w["regions"]] == ["hallway", "dining room", "living room", "bedroom"]
    regions = r.summary["regions"]
    assert sum(x["cleanable_cells"] for x in regions.values()) == r.summary["cleanable_cells"]
    assert sum(x["agent_time"] for x in regions.values()) == r.summary["steps"], "every position is in some room"
    assert max(x["time_to_clean"] for x in regions.values()) == r.summary["time_to_clean"]
    assert regions["bedroom"]["kind"] == "bedroom"
    _, bad = verify_run_dir(d)
    assert bad == []
    t = tmp_path / "tampered"
    shutil.copytree(d, t)
    s = json.loads((t / "summary.json").read_text())
    s["regions"]["bedroom"]["agent_time"] += 1
    (t / "summary.json").write_text(json.dumps(s))
    _, bad = verify_run_dir(t)
    assert bad == [f"regions.bedroom.agent_time: summary.json says {regions['bedroom']['agent_time'] + 1}, the trace gives {regions['bedroom']['agent_time']}"]


def test_region_names_are_unique(tmp_path):
    src = 'format = 1\nwidth = 10\nheight = 10\n[[region]]\nname = "a"\nkind = "hallway"\nbox = [0, 0, 5, 5]\n[[region]]\nname = "a"\nkind = "bedroom"\nbox = [5, 5, 10, 10]\n'
    diags = cleansweep.check_world(src, "w.toml")
    assert [d.code for d in diags] == ["W005"] and "already named `a`" in diags[0].message and diags[0].line == 9


def test_a_world_says_how_big_its_units_are(tmp_path):
    p = tmp_path / "big.toml"
    p.write_text("format = 1\nwidth = 10\nheight = 10\nmetres_per_unit = 0.5\n")
    w = cleansweep.run(world=p, max_steps=5).world
    assert w["metres_per_unit"] == 0.5 and abs(w["seconds_per_time_unit"] - 0.5 / 0.3) < 1e-12
    paper = cleansweep.run(max_steps=5).world
    assert (paper["metres_per_unit"], paper["walls"], paper["polygons"], paper["regions"]) == (0.34, [], [], [])


def test_the_scalable_paper_room_is_the_paper_room_at_64(tmp_path):
    """`paper_room` (a world file with [generate]) is `--world paper` bit for bit: same room, same trace."""
    a = cleansweep.run(seed=3)
    b = cleansweep.run(seed=3, world="paper_room")
    assert a.world["obstacles"] == b.world["obstacles"]
    assert a.summary["time_to_clean"] == b.summary["time_to_clean"]
    for k in ("x", "y", "heading", "state", "vacuum"):
        assert np.array_equal(getattr(a.trace, k), getattr(b.trace, k)), k
    # a bigger copy: same density, circles from the seed, every gap wider than the robot
    big = tmp_path / "big.toml"
    big.write_text("format = 1\nwidth = 160\nheight = 96\n[generate]\ncoverage = 0.15\n")
    r = cleansweep.run(seed=5, world=big, max_steps=500)
    circles = r.world["obstacles"]
    area = sum(math.pi * c["r"] ** 2 for c in circles) / (160 * 96)
    assert abs(area - 0.15) < 0.005
    assert r.world["width"] == 160 and r.summary["cleanable_cells"] > 0.8 * 160 * 96
    r2 = cleansweep.run(seed=6, world=big, max_steps=500)
    assert r2.world["obstacles"] != circles, "the circles come from the run's seed"


def test_impacts_are_measured_with_fragile_solids_apart_and_verified(tmp_path, run_cli):
    """WORLDS.md: an impact is a move cut short by a solid; its energy the square of the speed toward the surface."""
    r = cleansweep.run(world="dining_room", seed=0, max_steps=30_000)
    imp = r.summary["impacts"]
    assert 0 < imp["fragile_count"] <= imp["count"] <= r.summary["collisions"]
    assert 0 < imp["fragile_energy"] <= imp["energy"] <= imp["count"] * imp["max_speed"] ** 2 + 1e-9
    assert imp["max_speed"] <= 1.0
    assert sum(x["impact_energy"] for x in r.summary["regions"].values()) == pytest.approx(imp["energy"])
    legs = [o for o in r.world["obstacles"] if o.get("kind") == "chair_leg"]
    assert legs and all(o["fragile"] for o in legs)
    # the paper's room has no fragile solid
    paper = cleansweep.run(seed=0).summary["impacts"]
    assert paper["count"] > 0 and paper["fragile_count"] == 0 and paper["fragile_energy"] == 0
    # verify holds the summary's impacts to what they must satisfy
    out = tmp_path / "run"
    assert run_cli("run", "--world", "dining_room", "--seed", "1", "--max-steps", "3000", "--out", out)[0] == 0
    assert run_cli("verify", out)[0] == 0
    s = json.loads((out / "summary.json").read_text())
    s["impacts"]["count"] = s["collisions"] + 1
    (out / "summary.json").write_text(json.dumps(s))
    code, o, e = run_cli("verify", out)
    assert code == 1 and "impacts:" in (o + e), o + e


def test_a_run_directorys_world_json_is_the_same_world_again(tmp_path, run_cli):
    """--world takes a run directory or its world.json: the same geometry, colliding exactly as it did; with the
    starts drawn from the seed, a run in a world without given starts repeats exactly."""
    for world in ("paper", "dining_room"):
        r = cleansweep.run(world=world, seed=5, max_steps=3000)
        d = tmp_path / world
        r.save(d, figure=False)
        for again in (d, d / "world.json"):
            r2 = cleansweep.run(world=again, seed=5, max_steps=3000)
            for k in ("obstacles", "walls", "polygons", "regions", "cleanable", "metres_per_unit"):
                assert r2.world[k] == r.world[k], (world, k)
        if world == "paper":
            assert np.array_equal(r2.trace.x, r.trace.x) and r2.summary == r.summary
    code, out, err = run_cli("run", "--world", tmp_path / "paper", "--seed", "5", "--max-steps", "3000", "--json", "--no-save")
    assert code == 0 and json.loads(out)["time_to_clean"] == cleansweep.run(seed=5, max_steps=3000).summary["time_to_clean"]
    bad = tmp_path / "bad.json"
    bad.write_text('{"width": 10, "height": 10,\n "obstacles": [{"x": 1}]}\n')
    with pytest.raises(cleansweep.WorldFileError) as e:
        cleansweep.load_world(bad)
    d = e.value.diagnostics[0]
    assert d.code == "W006" and d.line == 2 and "missing field `y`" in d.message
    code, out, err = run_cli("run", "--world", tmp_path, "--no-save")
    assert code == 2 and "not a world file (nor a run directory" in err and "Traceback" not in err


def test_household_slows_in_the_dining_room_and_speed_caps_hold():
    """household runs the careful states (at most 0.3 units per time unit) in and before the dining room and near
    anything fragile (the living room's side table), the fast ones elsewhere; the cap is a language feature and a
    builder option."""
    r = cleansweep.run(world="flat", seed=0, behavior="household", max_steps=30_000)
    assert r.summary["completed"]
    t = r.trace
    names = np.array(r.state_names)[t.state]
    step = np.hypot(np.diff(t.x), np.diff(t.y))
    # row t's state is the one that made the move from t - 1 to t
    careful = np.char.startswith(names[1:], "careful")
    assert careful.any() and (~careful).any()
    assert step[careful].max() <= 0.3 + 1e-9 and step[~careful].max() > 0.9
    # careful states happen where the dining room is (WORLDS.md's region of kind dining_room), or just before it
    dining = next(reg for reg in r.world["regions"] if reg["kind"] == "dining_room")
    xs = [p[0] for p in dining["points"]]
    ys = [p[1] for p in dining["points"]]
    x, y = t.x[1:], t.y[1:]
    inside = (x >= min(xs) - 2.5) & (x <= max(xs) + 2.5) & (y >= min(ys) - 2.5) & (y <= max(ys) + 2.5)
    # ... or within a unit of a fragile solid's surface (the robot's radius 0.5, and the move it came by)
    fragile = [o for o in r.world["obstacles"] if o.get("fragile")]
    assert fragile, "the flat has fragile circles"
    near = np.zeros_like(inside)
    for o in fragile:
        near |= np.hypot(x - o["x"], y - o["y"]) - o["r"] <= 0.5 + 1.0 + 1.0
    assert (inside | near)[careful].all()
    # and it does slow by the side table, outside the dining room
    assert (careful & ~inside & near).any()
    # the same cap from the Python builder
    b = cleansweep.Builder()
    root = b.sum(b.schema("noise", persistence=5), b.schema("vacuum_dirt"), max_speed=0.25)
    r2 = cleansweep.run(behavior=b.finish(root), max_steps=300)
    assert np.hypot(np.diff(r2.trace.x), np.diff(r2.trace.y)).max() <= 0.25 + 1e-9
    b = cleansweep.Builder()
    with pytest.raises(cleansweep.BehaviorError, match="max_speed"):
        b.sum(b.schema("noise"), max_speed=1.5)


def test_the_dock_and_the_battery(tmp_path, run_cli):
    """--battery T: running costs charge (the vacuum more), household goes home when low and charges at the
    world's [dock]; a robot that runs out stops where it is and the summary says so."""
    r = cleansweep.run(world="flat", seed=0, behavior="household", max_steps=60_000, battery=600)
    s = r.summary
    assert s["completed"] and s["battery"]["charges"] >= 1 and not s["battery"]["ran_out"], s["battery"]
    assert s["time_by_state"]["charge"] == s["battery"]["time_charging"] > 0
    dock = r.world["dock"]
    t = r.trace
    charging = np.array(r.state_names)[t.state] == "charge"
    assert (np.hypot(t.x[charging] - dock["x"], t.y[charging] - dock["y"]) <= 0.6).all()
    # a behavior that never goes home runs out: it stops, and so does the run
    out = cleansweep.run(world="flat", seed=0, behavior="fast_everywhere", max_steps=60_000, battery=300)
    assert out.summary["battery"]["ran_out"] and not out.summary["completed"]
    assert out.summary["steps"] < 300  # driving costs 1 per time unit, vacuuming 1.5
    # no battery, no battery key; the paper's room has no dock
    assert "battery" not in cleansweep.run(world="flat", seed=0, max_steps=100).summary
    assert cleansweep.run(seed=0, max_steps=10).world["dock"] is None
    # the command line
    code, o, e = run_cli("run", "--world", "flat", "--behavior", "household", "--battery", "600", "--no-save", "--json")
    assert code == 0 and json.loads(o)["battery"]["charges"] >= 1, e
    code, o, e = run_cli("run", "--battery", "0", "--no-save")
    assert code == 2 and "--battery must be a number of time units" in e and "Traceback" not in e
    bad = tmp_path / "w.toml"
    bad.write_text("format = 1\nwidth = 10\nheight = 10\n[[obstacle]]\nbox = [2, 2, 5, 5]\n[dock]\nx = 3\ny = 3\n")
    with pytest.raises(cleansweep.WorldFileError) as ex:
        cleansweep.load_world(bad)
    assert "the dock at (3, 3) is inside a solid" in str(ex.value) and ex.value.diagnostics[0].line == 7


def test_without_a_dock_household_cleans_while_its_charge_lasts(run_cli):
    """A world without a [dock] has no home to go to: household does not turn to return_to_dock at a quarter
    of its charge (it used to, and wandered there until it ran out), it cleans on; the command line says that
    the robots could not recharge."""
    r = cleansweep.run(seed=0, behavior="household", battery=600, max_steps=20_000)
    s = r.summary
    assert r.world["dock"] is None and s["battery"]["ran_out"] and s["battery"]["charges"] == 0
    assert s["time_by_state"]["return_to_dock"] == 0, s["time_by_state"]
    # its whole charge went to the task: running costs 1 a time unit, 1.5 with the vacuum on
    vacuuming = s["time_by_state"]["vacuum"] + s["time_by_state"]["careful_vacuum"]
    assert s["steps"] + 0.5 * vacuuming == pytest.approx(600, abs=2)
    code, o, e = run_cli("run", "--battery", "600", "--behavior", "household", "--no-save", "--json")
    assert code == 0 and json.loads(o)["battery"]["ran_out"]
    assert "this world has no [dock], so the robots could not recharge" in e
    # with a dock, no such note
    code, o, e = run_cli("run", "--world", "flat", "--battery", "600", "--behavior", "household", "--no-save", "--json")
    assert code == 0 and "[dock]" not in e


def test_a_team_takes_turns_at_the_one_dock():
    """household's turn at the dock (dock_taken, dock_awaited): a robot that comes home while another holds the
    dock waits near it, one charging while another waits makes way, and three robots with batteries of 800 in
    flat clean without running out (before the turns, 7 of seeds 0-9 ran out: they crowded the dock)."""
    waited = 0
    for seed in range(5):
        r = cleansweep.run(world="flat", seed=seed, behavior="household", agents=3, max_steps=8000, battery=800)
        s = r.summary
        assert s["completed"] and not s["battery"]["ran_out"], (seed, s["battery"])
        t = r.trace
        names = np.array(r.state_names)[t.state]
        dock = r.world["dock"]
        waiting = names == "wait_for_dock"
        waited += int(waiting.sum())
        # robots wait near the dock (within 3 when they stop, and a time unit's move), and never charge two at a time
        assert (np.hypot(t.x[waiting] - dock["x"], t.y[waiting] - dock["y"]) <= 3.0 + 1.0).all()
        charging_at = t.t[names == "charge"]
        assert len(np.unique(charging_at)) == len(charging_at), seed
        # while one waits, another holds the dock: within 1.5 of it (and a time unit's move)
        for tick in np.unique(t.t[waiting]):
            now = t.t == tick
            near = np.hypot(t.x[now] - dock["x"], t.y[now] - dock["y"]) <= 1.5 + 1.0
            assert (near & ~waiting[now]).any(), (seed, tick)
    assert waited > 0
    # a lone robot never waits: its runs are as they were
    alone = cleansweep.run(world="flat", seed=0, behavior="household", max_steps=8000, battery=800)
    assert alone.summary["time_by_state"]["wait_for_dock"] == 0


def test_generated_circles_leave_the_starts_the_dock_and_the_peoples_waypoints_free(tmp_path):
    """A world file's [generate] draws each seed's circles around the places the file names: a robot fits at
    its start and at its dock, a person at each waypoint. Before, some seeds put a circle on a waypoint (the
    person overlapped it at t = 0; verify caught it) or on the dock (the run was refused)."""
    from cleansweep.verify import verify_run_dir

    f = tmp_path / "crowded.toml"
    f.write_text(
        "format = 1\nwidth = 20\nheight = 12\n[[start]]\nx = 3\ny = 3\n[dock]\nx = 10\ny = 6\n"
        '[[person]]\nname = "ann"\nradius = 0.7\nroute = [[5, 9], [15, 3], [15, 9]]\npause = [0, 5]\n'
        "[generate]\ncoverage = 0.12\n"
    )
    for seed in range(6):
        d = tmp_path / f"seed{seed}"
        r = cleansweep.run(world=f, seed=seed, behavior="household", max_steps=400)
        r.save(d, figure=False)
        w = r.world
        for o in w["obstacles"]:
            assert math.hypot(o["x"] - 10, o["y"] - 6) >= o["r"] + w["robot_radius"] + 1.2 - 1e-9
            for q in ([5, 9], [15, 3], [15, 9]):
                assert math.hypot(o["x"] - q[0], o["y"] - q[1]) >= o["r"] + 0.7 - 1e-9
        _, bad = verify_run_dir(d)
        assert bad == [], (seed, bad)
