"""Maps people already have (WORLDS.md): ROS occupancy grids, plain images and HouseExpo plans, each written
here by the test, imported, run in, and written as a world file that reads back to the same world."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import cleansweep
from conftest import ROOT, assert_clean_error

FREE, WALL, UNKNOWN = 254, 0, 205


def two_rooms(px: int = 4) -> np.ndarray:
    """Two rooms (6 m x 4 m each at 0.05 m/pixel when px = 4... scaled by px per 0.2 m) joined by a door,
    unknown outside, a free pocket outside the walls that is not floor. Row 0 is the top."""
    a = np.full((26 * px, 64 * px), UNKNOWN, np.uint8)
    a[2 * px : 22 * px, 2 * px : 62 * px] = WALL
    a[3 * px : 21 * px, 3 * px : 61 * px] = FREE
    a[3 * px : 21 * px, 32 * px : 33 * px] = WALL
    a[10 * px : 15 * px, 32 * px : 33 * px] = FREE  # the door, 1 m wide at 0.05 m per pixel
    a[23 * px : 25 * px, 2 * px : 6 * px] = FREE  # a pocket outside: unreachable, not floor
    return a


def write_pgm(path: Path, a: np.ndarray) -> None:
    path.write_bytes(f"P5\n{a.shape[1]} {a.shape[0]}\n255\n".encode() + a.tobytes())


def ros(tmp: Path, image: str, extra: str = "", origin: str = "[0.0, 0.0, 0.0]") -> Path:
    y = tmp / "map.yaml"
    y.write_text(f"image: {image}\nresolution: 0.05\norigin: {origin}\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}")
    return y


def solid(w: cleansweep.World, x: float, y: float) -> bool:
    """Whether the imported world has a solid at (x, y) (units), read from its world file."""
    return _solid_from_text(w, x, y)


def _inside(pts, x, y) -> bool:
    inside = False
    for i in range(len(pts)):
        (xi, yi), (xj, yj) = pts[i], pts[i - 1]
        if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
            inside = not inside
    return inside


def _solid_from_text(w: cleansweep.World, x: float, y: float) -> bool:
    import tomllib

    doc = tomllib.loads(w.text or "")
    for o in doc.get("obstacle", []):
        if "box" in o:
            x0, y0, x1, y1 = o["box"]
            if x0 < x < x1 and y0 < y < y1:
                return True
        elif "polygon" in o and _inside(o["polygon"], x, y):
            return True
    return False


def test_a_ros_map_imports_cropped_to_its_floor_and_runs(tmp_path):
    write_pgm(tmp_path / "map.pgm", two_rooms())
    w = cleansweep.import_map(ros(tmp_path, "map.pgm", origin="[-3.2, 10.5, 0.0]"))
    d = w.describe()
    # the floor's pixels and one pixel of wall around them: 234 x 74 pixels of 0.05 m, at 0.34 m per unit
    assert (d["width"], d["height"]) == (35, 11)
    assert w.text is not None and "(pixel column 11, row 19 from the bottom)" in w.text
    assert "the map's (-2.65, 11.45) m" in w.text
    px = 0.05 / 0.34

    def at(col: float, row: float) -> tuple[float, float]:  # image column and row (row 0 at the top) to units
        return (col - 11 + 0.5) * px, (84 - row + 0.5) * px

    assert solid(w, *at(11, 50)) and not solid(w, *at(31, 50)), "the outer wall kept, the floor free"
    assert solid(w, *at(130, 20)) and not solid(w, *at(130, 50)), "the inner wall, and its door open"
    r = cleansweep.run(world=w, seed=0, max_steps=20_000)
    s = r.summary
    assert s["completed"], s
    # the pocket outside the walls is neither floor nor cleanable, and the import says so
    assert s["cleanable_cells"] < 35 * 11
    pocket = (
        "a free area of 128 pixels (0.32 m²) that starts at pixel column 8, row 92 from the top is not connected to the "
        "floor (the largest free area), so it is solid in the world"
    )
    assert len(w.notes) == 1 and w.notes[0].startswith(f"{tmp_path / 'map.yaml'}: warning: {pocket}"), w.notes
    assert f"# Left out: {pocket}" in w.text


def test_a_room_a_closed_door_cuts_off_is_warned_of(tmp_path, run_cli):
    a = two_rooms()
    a[10 * 4 : 15 * 4, 32 * 4 : 33 * 4] = WALL  # the door closed while mapping
    write_pgm(tmp_path / "map.pgm", a)
    yaml = ros(tmp_path, "map.pgm")
    code, out, err = run_cli("world", "import", yaml, "--out", tmp_path / "closed.toml")
    assert code == 0, err
    lines = err.splitlines()
    # the left room is the floor (72 x 116 pixels); the right room (72 x 112) and the pocket outside are told of
    assert len(lines) == 2, err
    assert lines[0].startswith(f"{yaml}: warning: a free area of 8064 pixels (20.16 m²) that starts at pixel column 132, row 12 "), err
    assert lines[0].endswith("a door closed while mapping, or a gap narrower than a pixel, cuts a room off"), err
    assert lines[1].startswith(f"{yaml}: warning: a free area of 128 pixels (0.32 m²)"), err
    assert (tmp_path / "closed.toml").read_text().count("# Left out: a free area of") == 2


def test_a_turned_ros_map_says_where_its_world_lies(tmp_path):
    """map_server turns the image by the origin's yaw about its lower-left pixel: the header places the
    kept pixels' corner in the map's frame turned the same way, and says the world's axes are the image's."""
    write_pgm(tmp_path / "map.pgm", two_rooms())
    w = cleansweep.import_map(ros(tmp_path, "map.pgm", origin="[-3.2, 10.5, 1.5707963267948966]"))
    assert w.text is not None
    # the crop starts 11 columns right of and 19 rows above the image's corner: (0.55, 0.95) m, turned a
    # quarter turn counter-clockwise, is (-0.95, 0.55)
    assert "the map's (-4.15, 11.05) m" in w.text, w.text[:400]
    assert "the world's x axis (along the image's rows) is the map's turned by 1.570796 rad" in w.text
    # an unturned map says nothing of axes
    plain = cleansweep.import_map(ros(tmp_path, "map.pgm"))
    assert plain.text is not None and "x axis" not in plain.text


def test_the_written_world_file_is_the_same_world(tmp_path, run_cli):
    write_pgm(tmp_path / "map.pgm", two_rooms())
    y = ros(tmp_path, "map.pgm")
    code, out, err = run_cli("world", "import", y, "--out", tmp_path / "map.toml")
    assert code == 0, err
    assert "map.toml: 35 x 11 units" in out
    direct = cleansweep.run(world=y, seed=2, max_steps=3000)
    via_file = cleansweep.run(world=tmp_path / "map.toml", seed=2, max_steps=3000)
    assert direct.world == via_file.world
    assert np.array_equal(direct.trace.x, via_file.trace.x)
    # nothing the user has is overwritten without --force
    code, out, err = run_cli("world", "import", y, "--out", tmp_path / "map.toml")
    assert_clean_error(code, out, err, "already exists", "--force")
    assert run_cli("world", "import", y, "--out", tmp_path / "map.toml", "--force")[0] == 0
    code, out, err = run_cli("world", "check", tmp_path / "map.toml")
    assert code == 0 and "ok" in out


@pytest.mark.parametrize("mode", ["L", "RGB", "RGBA", "LA"])
def test_grey_colour_and_alpha_pngs_read_as_map_server_reads_them(tmp_path, mode):
    a = two_rooms()
    img = Image.fromarray(a, "L").convert(mode)
    img.save(tmp_path / "map.png")
    w = cleansweep.import_map(ros(tmp_path, "map.png"))
    assert (w.describe()["width"], w.describe()["height"]) == (35, 11), mode


def test_negate_thresholds_and_modes(tmp_path):
    # negated: dark is free; the same rooms drawn in reverse read the same
    write_pgm(tmp_path / "inv.pgm", 255 - two_rooms())
    w = cleansweep.import_map(ros(tmp_path, "inv.pgm", extra="").with_name("map.yaml"))
    assert w.describe()["width"] != 35  # not negated: the unknown (50) reads occupied, the walls free
    (tmp_path / "map.yaml").write_text((tmp_path / "map.yaml").read_text().replace("negate: 0", "negate: 1"))
    assert cleansweep.import_map(tmp_path / "map.yaml").describe()["width"] == 35
    # unknown is not floor: a map that is all unknown grey has no floor
    write_pgm(tmp_path / "grey.pgm", np.full((20, 20), UNKNOWN, np.uint8))
    with pytest.raises(cleansweep.WorldFileError) as e:
        cleansweep.import_map(ros(tmp_path, "grey.pgm"))
    assert "M005" in str(e.value) and "no free pixel" in str(e.value)
    # raw mode: the values are occupancy in percent
    raw = np.where(two_rooms() == FREE, 0, 100).astype(np.uint8)
    write_pgm(tmp_path / "raw.pgm", raw)
    assert cleansweep.import_map(ros(tmp_path, "raw.pgm", extra="mode: raw\n")).describe()["width"] == 35
    # scale mode: a transparent pixel is unknown
    rgba = Image.fromarray(two_rooms(), "L").convert("RGBA")
    px = np.array(rgba)
    px[:, : 33 * 4, 3] = 0  # the left room transparent
    Image.fromarray(px, "RGBA").save(tmp_path / "half.png")
    half = cleansweep.import_map(ros(tmp_path, "half.png", extra="mode: scale\n"))
    assert half.describe()["width"] < 20


#: the map importer's codes' meanings (`cleansweep_world::import::CODES`): the label under each span
MEANING = {"M002": "not valid YAML or JSON", "M003": "a key is missing, unknown or has a bad value"}


def test_bad_map_yaml_is_reported_with_file_line_and_column(tmp_path, run_cli):
    write_pgm(tmp_path / "map.pgm", two_rooms())
    y = tmp_path / "map.yaml"
    cases = [
        ("image: map.pgm\nresolution: -1\n", "M003", 2, "`resolution` must be a positive number"),
        ("image: map.pgm\nresolutoin: 0.05\n", "M003", 2, "unknown key `resolutoin`"),
        ("image: missing.pgm\nresolution: 0.05\n", "M003", 1, "cannot read the image"),
        ("image: map.pgm\nresolution: 0.05\norigin: [1, 2]\n", "M003", 3, "`origin` must be [x, y, yaw]"),
        ("image: map.pgm\nresolution: 0.05\nfree_thresh: 0.9\n", "M003", 3, "above `occupied_thresh`"),
        ("image: [map.pgm\n", "M002", 1, "not valid YAML"),
        ("resolution: 0.05\n", "M003", 1, "needs `image`"),
    ]
    for text, code_, line, needle in cases:
        y.write_text(text)
        with pytest.raises(cleansweep.WorldFileError) as e:
            cleansweep.import_map(y)
        d = e.value.diagnostics[0]
        assert (d.code, d.line) == (code_, line) and needle in d.message, (text, d)
        code, out, err = run_cli("world", "import", y, "--out", tmp_path / "x.toml")
        assert code == 1 and f"map.yaml:{line}:" in err and "Traceback" not in err, err
        # the span underlined, labelled with its code's meaning
        assert re.search(rf"\n +{line} │ .*\n +│ +[─┬│]+ *\n +│ +╰─+ {MEANING[code_]}\n", err), err
    assert not (tmp_path / "x.toml").exists()
    (tmp_path / "bad.pgm").write_bytes(b"P5\n10 10\n255\nshort")
    y.write_text("image: bad.pgm\nresolution: 0.05\n")
    with pytest.raises(cleansweep.WorldFileError) as e:
        cleansweep.import_map(y)
    assert e.value.diagnostics[0].code == "M004"


def test_a_plain_image_needs_its_resolution(tmp_path, run_cli):
    a = two_rooms()
    a[a == UNKNOWN] = WALL  # a drawing: black and white
    Image.fromarray(a, "L").save(tmp_path / "plan.png")
    code, out, err = run_cli("world", "import", tmp_path / "plan.png", "--out", tmp_path / "plan.toml")
    assert_clean_error(code, out, err, "needs its scale", "--resolution")
    code, out, err = run_cli("world", "import", tmp_path / "plan.png", "--resolution", "0.05", "--out", tmp_path / "plan.toml")
    assert code == 0, err
    w = cleansweep.load_world(tmp_path / "plan.toml")
    assert (w.describe()["width"], w.describe()["height"]) == (35, 11)
    # twice the metres per unit, half the units
    code, out, err = run_cli("world", "import", tmp_path / "plan.png", "--resolution", "0.05", "--metres-per-unit", "0.68", "--out", tmp_path / "big.toml")
    assert code == 0 and "18 x 6 units" in out, out


def leaky_rooms() -> np.ndarray:
    """The two rooms with a gap in the outer wall (a window the lidar saw through): unknown space joins the floor."""
    a = two_rooms()
    a[2 * 4 : 3 * 4, 10 * 4 : 11 * 4] = FREE
    return a


def test_a_ros_map_imported_as_a_plain_image_is_warned_of_its_unknown_grey(tmp_path, run_cli):
    # map_saver's PGM without its YAML: the unknown grey all round the rooms reads as floor at the default threshold,
    # and through the gap the rooms and the space round them are one floor
    alone = tmp_path / "alone"
    alone.mkdir()
    write_pgm(alone / "map.pgm", leaky_rooms())
    code, out, err = run_cli("world", "import", alone / "map.pgm", "--resolution", "0.05", "--out", alone / "map.toml")
    assert code == 0, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0] == (
        f"{alone / 'map.pgm'}: warning: 7296 pixels (27% of the image) are the grey 205 that ROS's map_saver "
        "writes for unknown space, read as floor (their darkness, 0.196, is under --threshold 0.5): if the "
        "image came with a map.yaml, import that instead; to read them as solid, pass --threshold 0.19"
    ), err
    assert "# Note: 7296 pixels (27% of the image) are the grey 205" in (alone / "map.toml").read_text()
    whole = cleansweep.load_world(alone / "map.toml").describe()
    assert (whole["width"], whole["height"]) == (38, 16), "the whole picture is floor"
    # with its YAML beside it, the warning names it
    write_pgm(tmp_path / "map.pgm", leaky_rooms())
    yaml = ros(tmp_path, "map.pgm")
    code, out, err = run_cli("world", "import", tmp_path / "map.pgm", "--resolution", "0.05", "--out", tmp_path / "plain.toml")
    assert code == 0 and f"import {yaml} instead (it says which pixels are unknown)" in err, err
    # the threshold the warning gives reads the grey as solid: the world of the YAML's import, and not a word of grey
    code, out, err = run_cli("world", "import", tmp_path / "map.pgm", "--resolution", "0.05", "--threshold", "0.19", "--out", tmp_path / "dark.toml")
    assert code == 0 and "205" not in err, err
    via_yaml = cleansweep.import_map(yaml).describe()
    dark = cleansweep.load_world(tmp_path / "dark.toml").describe()
    assert (dark["width"], dark["height"]) == (via_yaml["width"], via_yaml["height"]) != (whole["width"], whole["height"])
    # a plan drawn in a grey that is not map_saver's is not warned of
    a = leaky_rooms()
    a[a == UNKNOWN] = 206
    Image.fromarray(a, "L").save(tmp_path / "drawn.png")
    code, out, err = run_cli("world", "import", tmp_path / "drawn.png", "--resolution", "0.05", "--out", tmp_path / "drawn.toml")
    assert code == 0 and err == "", err


def houseexpo_plan() -> dict:
    """A HouseExpo-style plan in metres: an L-shaped flat whose interior wall is a 0.1 m slit with a doorway, one
    self-crossing glitch, and rough, overlapping room boxes (one with two labels, one past the walls)."""
    verts = [
        [0, 0],
        [8, 0],
        [8, 5],
        [4.1, 5],
        [4.1, 2.0],
        [4.0, 2.0],
        [4.0, 5],  # a slit from the top wall down to y = 2 (a doorway below)
        [3, 5],
        [3, 9],
        [0, 9],
    ]
    verts = [[x + 101.3, y - 7.0] for x, y in verts]
    return {
        "id": "0a1b2c",
        "room_num": 3,
        "bbox": {"min": [101.3, -7.0], "max": [109.3, 2.0]},
        "verts": verts,
        "room_category": {
            "Living_Room": [[101.3, -7.0, 105.35, -1.9]],
            "Dining_Room": [[105.3, -7.2, 109.6, -2.0]],
            "Kitchen": [[105.3, -7.2, 109.6, -2.0]],
            "Bedroom": [[101.0, -2.1, 104.4, 2.3]],
            "Hallway": [[101.3, -7.0, 109.3, 2.0]],
        },
    }


def test_a_houseexpo_plan_imports_with_its_rooms_and_runs(tmp_path):
    p = tmp_path / "0a1b2c.json"
    p.write_text(json.dumps(houseexpo_plan()))
    w = cleansweep.import_map(p)
    d = w.describe()
    mpu = 0.34
    assert d["name"] == "0a1b2c" and (d["width"], d["height"]) == (24, 27)
    kinds = [r["kind"] for r in d["regions"]]
    # one region per distinct box, the double-labelled box the dining room, the whole-flat box last
    assert sorted(kinds) == ["bedroom", "dining_room", "hallway", "living_room"] and kinds[-1] == "hallway"
    # outside the L is solid, the slit is solid, the doorway below it is open
    assert solid(w, 5 / mpu, 7 / mpu) and solid(w, 4.05 / mpu, 4 / mpu)
    assert not solid(w, 4.05 / mpu, 1 / mpu) and not solid(w, 1 / mpu, 8 / mpu)
    r = cleansweep.run(world=w, seed=0, max_steps=40_000)
    s = r.summary
    assert s["completed"], s
    assert set(s["regions"]) == {x["name"] for x in d["regions"]}
    assert sum(x["cleanable_cells"] for x in s["regions"].values()) == s["cleanable_cells"]


def test_a_self_crossing_houseexpo_polygon_is_repaired(tmp_path):
    plan = houseexpo_plan()
    # swap two vertices of the outline: the edges now cross (a real flaw of some HouseExpo files)
    v = plan["verts"]
    v[1], v[2] = v[2], v[1]
    plan["verts"] = v + [v[0]]  # and a repeated last vertex
    p = tmp_path / "bent.json"
    p.write_text(json.dumps(plan))
    w = cleansweep.import_map(p)
    r = cleansweep.run(world=w, seed=1, max_steps=2000)
    assert r.summary["cleanable_cells"] > 100
    # the written file reads back to the same world
    assert cleansweep.parse_world(w.text or "").describe() == w.describe()


def test_room_boxes_a_houseexpo_import_leaves_out_are_warned_of_where_they_stand(tmp_path, run_cli):
    plan = houseexpo_plan()
    plan["room_category"]["Bathroom"] = [[101.5, -6.5, 102.5, -5.5], [130.0, 10.0, 132.0, 12.0]]
    plan["room_category"]["Study"] = [[102.0, -6.0, 102.0, -4.0]]
    p = tmp_path / "rough.json"
    text = json.dumps(plan, indent=1)
    p.write_text(text)
    lines = text.splitlines()
    at = {label: next(k + 1 for k, ln in enumerate(lines) if f'"{label}"' in ln) for label in ("Bathroom", "Study")}
    col = {label: lines[at[label] - 1].index(f'"{label}"') + 1 for label in at}
    w = cleansweep.import_map(p)
    assert w.notes == (
        f"{p}:{at['Bathroom']}:{col['Bathroom']}: warning: room box 2 of `Bathroom` ([130.0, 10.0, 132.0, 12.0] m) lies outside the floor: no region for it",
        f"{p}:{at['Study']}:{col['Study']}: warning: room box 1 of `Study` ([102.0, -6.0, 102.0, -4.0] m) encloses no area: no region for it",
    ), w.notes
    # the bathroom inside the floor is a region; the two left out are not, and the file's header says so
    assert [r["kind"] for r in w.describe()["regions"]].count("bathroom") == 1
    assert "study" not in [r["kind"] for r in w.describe()["regions"]]
    assert f"# Left out (line {at['Study']}): room box 1 of `Study`" in (w.text or "")
    code, out, err = run_cli("world", "import", p, "--out", tmp_path / "rough.toml")
    assert code == 0 and err.splitlines() == list(w.notes), err
    code, out, err = run_cli("world", "check", p)
    assert code == 0 and "ok" in out and err.splitlines() == list(w.notes), (out, err)
    code, out, err = run_cli("run", "--world", p, "--max-steps", "20", "--no-save")
    assert code == 0 and err.splitlines() == list(w.notes), err
    (tmp_path / "exp.toml").write_text('[experiment]\nseeds = 1\nmax_steps = 20\n[grid]\nworld = ["rough.json"]\n')
    code, out, err = run_cli("sweep", tmp_path / "exp.toml", "--out", tmp_path / "sw", "--quiet")
    assert code == 0 and err.splitlines() == list(w.notes), err
    # a plan whose boxes all give regions has nothing to say
    q = tmp_path / "clean.json"
    q.write_text(json.dumps(houseexpo_plan()))
    assert cleansweep.import_map(q).notes == ()


def test_bad_houseexpo_files_are_reported(tmp_path):
    p = tmp_path / "h.json"
    for text, code, needle in [
        ('{"verts": [[0, 0], [1, 0]]}', "M003", "needs at least three"),
        ('{"verts": [[0, 0], [1, 0], [1, 1]],\n "room_category": 3}', "M003", "not a HouseExpo plan"),
        ('{"verts": [[0, 0], [1, 0], [1, 1]', "M002", "not valid JSON"),
        ('{"id": "x"}', "M003", "missing field `verts`"),
    ]:
        p.write_text(text)
        with pytest.raises(cleansweep.WorldFileError) as e:
            cleansweep.import_map(p)
        d = e.value.diagnostics[0]
        assert d.code == code and needle in d.message and d.line >= 1, (text, d)


def test_sweeps_take_maps_and_run_directories_as_worlds(tmp_path, run_cli):
    p = tmp_path / "plan.json"
    p.write_text(json.dumps(houseexpo_plan()))
    r = cleansweep.run(world="dining_room", seed=1, max_steps=500)
    r.save(tmp_path / "rd", figure=False)
    (tmp_path / "exp.toml").write_text('[experiment]\nseeds = 2\nmax_steps = 3000\n[grid]\nworld = ["plan.json", "rd"]\n')
    code, out, err = run_cli("sweep", tmp_path / "exp.toml", "--out", tmp_path / "sw", "--quiet")
    assert code == 0, err
    import sqlite3

    with sqlite3.connect(tmp_path / "sw" / "results.sqlite") as db:
        rows = db.execute("select count(*) from runs").fetchone()[0]
    assert rows == 4
    (tmp_path / "bad.toml").write_text('[experiment]\nseeds = 2\n[grid]\nworld = ["plan.png"]\n')
    Image.fromarray(two_rooms(), "L").save(tmp_path / "plan.png")
    code, out, err = run_cli("sweep", tmp_path / "bad.toml", "--out", tmp_path / "sw2", "--quiet")
    assert code != 0 and "needs its scale" in err and "Traceback" not in err, err


def test_pgm_variants_of_real_map_savers_read_alike(tmp_path):
    """map_saver writes a comment in the PGM header; other tools write ASCII (P2) or 16-bit grids."""
    a = two_rooms()
    (tmp_path / "c.pgm").write_bytes(f"P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n{a.shape[1]} {a.shape[0]}\n255\n".encode() + a.tobytes())
    rows = "\n".join(" ".join(map(str, r)) for r in a)
    (tmp_path / "a.pgm").write_text(f"P2\n# ascii\n{a.shape[1]} {a.shape[0]}\n255\n{rows}\n")
    (tmp_path / "w.pgm").write_bytes(f"P5\n{a.shape[1]} {a.shape[0]}\n65535\n".encode() + (a.astype(">u2") * 257).tobytes())
    worlds = []
    for n in ("c", "a", "w"):
        y = tmp_path / f"{n}.yaml"
        y.write_text(f"image: {n}.pgm\nresolution: 0.05\norigin: [-10.000000, -10.000000, 0.000000]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
        worlds.append(cleansweep.import_map(y).describe() | {"name": None})
    assert worlds[0] == worlds[1] == worlds[2] and (worlds[0]["width"], worlds[0]["height"]) == (35, 11)


def test_files_saved_with_a_byte_order_mark_read_as_without(tmp_path, run_cli):
    """Windows editors start UTF-8 files with a byte-order mark; behaviors, experiments, world files and maps
    saved that way read as the same text without it (before, a behavior was refused at 1:1 and a map's first
    key was unknown)."""
    bom = "\ufeff"
    vac = (ROOT / "behaviors" / "vacuum.sweep").read_text()
    sweep_file = tmp_path / "bom.sweep"
    sweep_file.write_text(bom + vac, encoding="utf-8")
    code, out, err = run_cli("check", sweep_file)
    assert code == 0 and ": ok" in out, err
    assert cleansweep.parse_behavior(bom + vac).tree() == cleansweep.parse_behavior(vac).tree()
    # an error on the first line is still told at its own column
    bad = tmp_path / "bad.sweep"
    bad.write_text(bom + "b1 = noise(persistance: 10)\n", encoding="utf-8")
    code, out, err = run_cli("check", bad)
    assert code == 1 and f"{bad}:1:12" in err, err
    exp = tmp_path / "exp.toml"
    exp.write_text(bom + f'[experiment]\nname = "bom"\nseeds = 1\nmax_steps = 50\n\n[grid]\nbehavior = ["{sweep_file}"]\n', encoding="utf-8")
    code, out, err = run_cli("sweep", exp, "--out", tmp_path / "runs")
    assert code == 0, err
    world = tmp_path / "two_rooms.toml"
    world.write_text(bom + (ROOT / "docs" / "examples" / "two_rooms.toml").read_text(), encoding="utf-8")
    assert cleansweep.load_world(world).describe() == cleansweep.load_world(ROOT / "docs" / "examples" / "two_rooms.toml").describe()
    write_pgm(tmp_path / "map.pgm", two_rooms())
    y = ros(tmp_path, "map.pgm")
    plain = cleansweep.import_map(y).text
    y.write_text(bom + y.read_text(), encoding="utf-8")
    assert cleansweep.import_map(y).text == plain
    plan = tmp_path / "plan.json"
    plan.write_text(bom + (ROOT / "docs" / "examples" / "houseexpo" / "studio.json").read_text(), encoding="utf-8")
    assert cleansweep.load_world(plan).describe() == cleansweep.load_world(ROOT / "docs" / "examples" / "houseexpo" / "studio.json").describe()


def test_a_file_that_is_not_utf8_is_told_where(tmp_path, run_cli):
    """A comment saved as Latin-1 (`café`) is reported at its line and column, in behaviors, world files, an
    experiment's world file (a traceback before) and maps, with exit 1 or 2 and no traceback."""
    vac = (ROOT / "behaviors" / "vacuum.sweep").read_bytes()
    b = tmp_path / "latin.sweep"
    b.write_bytes(b"# caf\xe9\n" + vac)
    w = tmp_path / "latin.toml"
    w.write_bytes(b"# caf\xe9\n" + (ROOT / "docs" / "examples" / "two_rooms.toml").read_bytes())
    exp = tmp_path / "exp.toml"
    exp.write_text('[experiment]\nname = "latin"\nseeds = 1\nmax_steps = 50\n\n[grid]\nworld = ["latin.toml"]\n')
    write_pgm(tmp_path / "map.pgm", two_rooms())
    y = ros(tmp_path, "map.pgm")
    y.write_bytes(b"# caf\xe9\n" + y.read_bytes())
    for args, where in (
        (("check", b), f"{b}:1:6"),
        (("run", "--world", w, "--no-save"), f"{w}:1:6"),
        (("sweep", exp, "--out", tmp_path / "runs"), "latin.toml:1:6"),
        (("world", "import", y, "--out", tmp_path / "map.toml"), f"{y.name}:1:6"),
    ):
        code, out, err = run_cli(*args)
        assert code in (1, 2) and "Traceback" not in err, (args, err)
        assert where in err and "not UTF-8" in err and "0xe9" in err, (args, err)
    assert not (tmp_path / "map.toml").exists()


def test_despeckle_makes_floor_of_the_specks_inside_it_and_of_nothing_else(tmp_path, run_cli):
    a = two_rooms()
    a[40, 40] = WALL  # a one-pixel speck of scan noise in the left room
    a[60:62, 100:102] = WALL  # a speck of four pixels (0.01 m²)
    a[30:34, 150:154] = WALL  # sixteen pixels: a post, 0.04 m²
    write_pgm(tmp_path / "map.pgm", a)
    yaml = ros(tmp_path, "map.pgm")
    kept = cleansweep.import_map(yaml)
    w = cleansweep.import_map(yaml, despeckle=0.01)
    # each speck was a box of its own; the post stays
    obstacles = [x.text.count("[[obstacle]]") for x in (kept, w)]
    assert obstacles[1] == obstacles[0] - 2, obstacles
    assert any("2 specks of solid inside the floor, of at most 0.01 m² (4 pixels) each, became floor (5 pixels in all)" in n for n in w.notes), w.notes
    code, out, err = run_cli("world", "import", yaml, "--out", tmp_path / "d.toml", "--despeckle", "0.04")
    assert code == 0, err
    assert (tmp_path / "d.toml").read_text().count("[[obstacle]]") == obstacles[0] - 3
    assert "3 specks of solid inside the floor, of at most 0.04 m² (16 pixels) each, became floor (21 pixels in all)" in err
    for bad in ["-1", "nan"]:
        code, out, err = run_cli("world", "import", yaml, "--out", tmp_path / "e.toml", "--despeckle", bad)
        assert_clean_error(code, out, err, "despeckle must be an area in square metres")
    plan = ROOT / "docs" / "examples" / "houseexpo" / "studio.json"
    code, out, err = run_cli("world", "import", plan, "--out", tmp_path / "h.toml", "--despeckle", "0.01")
    assert_clean_error(code, out, err, "a HouseExpo plan has no specks")
