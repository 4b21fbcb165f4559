"""The viewer, end to end in headless Chromium (Debian's package, driven by Playwright)."""

import contextlib
import json
import math
import re
import shutil
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest

import cleansweep
from cleansweep.records import load_actors, load_battery, load_run_dir
from cleansweep.viewer import export_html, make_server
from conftest import ROOT, assert_clean_error, wait_until

ARTIFACTS = ROOT / "test-artifacts"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=["--headless", "--no-sandbox", "--disable-background-networking", "--disable-gpu"])
        yield b
        b.close()


@pytest.fixture(scope="module")
def team_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("view") / "team"
    cleansweep.run(seed=1, agents=3, record_vectors=True).save(d)
    return d


def open_page(browser, url):
    page = browser.new_page(viewport={"width": 1100, "height": 820})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    page.wait_for_function("document.body.dataset.ready === '1' || document.body.dataset.error", timeout=30_000)
    assert not errors, errors
    return page


@contextlib.contextmanager
def live_page(
    browser,
    args: list[str],
    timeout_ms: int = 60_000,
    until: str = "document.body.dataset.liveDone === '1'",
    exit_status: int = 0,
    stderr: list[str] | None = None,
):
    """`cleansweep run --live ARGS` in a subprocess and a page on its URL, once `until` holds in it (by default: the
    run has finished streaming); on the way out the run is asked to stop (SIGTERM) and must exit with
    `exit_status`. Its stderr goes into `stderr`, when given."""
    p = subprocess.Popen(
        [sys.executable, "-m", "cleansweep", "run", "--live", "--no-open", *args, "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        line = p.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:\d+/", line)
        assert m, line + p.stderr.read()
        page = browser.new_page(viewport={"width": 1100, "height": 820})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(m.group(0))
        page.wait_for_function(f"({until}) || document.body.dataset.error", timeout=timeout_ms)
        assert not errors and not page.evaluate("document.body.dataset.error")
        yield page
        page.close()
    finally:
        # SIGTERM, not SIGINT: a shell that runs the tests in the background makes its children ignore SIGINT
        p.send_signal(signal.SIGTERM)
        # communicate() drains the pipes, so a chatty child cannot block on a full one
        try:
            _, err = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            out_, err = p.communicate()
            raise AssertionError(f"the live run did not stop when asked; stdout: {out_!r}; stderr: {err[-3000:]!r}") from None
        if stderr is not None:
            stderr.append(err)
        assert p.returncode == exit_status, err


def pixel(page, x, y):
    return page.evaluate(f"Array.from(document.getElementById('room').getContext('2d').getImageData({x}, {y}, 1, 1).data)")


def to_canvas(page, x, y):
    return page.evaluate(f"[Math.round(viewer.X({x})), Math.round(viewer.Y({y}))]")


def test_exported_page_shows_the_run(browser, team_run, tmp_path):
    html = export_html(team_run, tmp_path / "run.html")
    page = open_page(browser, html.as_uri())
    ARTIFACTS.mkdir(exist_ok=True)
    world = json.loads((team_run / "world.json").read_text())
    o = max(world["obstacles"], key=lambda o: o["r"])
    assert pixel(page, *to_canvas(page, o["x"], o["y"]))[:3] == [0, 0, 0], "an obstacle's centre is black"
    r = cleansweep.run(seed=1, agents=3, record_vectors=True)
    tr = r.trace
    t = 1200
    page.evaluate(f"viewer.setTime({t})")
    page.screenshot(path=str(ARTIFACTS / "viewer-t1200.png"))
    for a in range(3):
        row = (tr.t == t) & (tr.agent == a)
        x, y = float(tr.x[row][0]), float(tr.y[row][0])
        h = float(tr.heading[row][0])
        # a point of the agent's disc behind its centre (the white heading line starts at the centre)
        px = pixel(page, *to_canvas(page, x - 0.3 * math.cos(h), y - 0.3 * math.sin(h)))
        colour = page.evaluate(f"COLOURS[{a}]")
        want = [int(colour[i : i + 2], 16) for i in (1, 3, 5)]
        assert max(abs(p - w) for p, w in zip(px[:3], want)) < 40, (a, px, want)
        state = r.state_names[int(tr.state[row][0])]
        assert page.inner_text(f"[data-agent-state='{a}']") == state
    # a point of agent 0's path well before t is drawn (not white)
    row = (tr.t == 300) & (tr.agent == 0)
    px = pixel(page, *to_canvas(page, float(tr.x[row][0]), float(tr.y[row][0])))
    assert px[:3] != [255, 255, 255]
    # step and scrub
    page.keyboard.press("ArrowRight")
    assert page.inner_text("#tlabel").startswith(f"t = {t + 1} ")
    page.keyboard.press("Shift+ArrowLeft")
    assert page.inner_text("#tlabel").startswith(f"t = {t - 99} ")
    page.fill("#scrub", "2000")
    page.dispatch_event("#scrub", "input")
    assert page.inner_text("#tlabel").startswith("t = 2000 ")
    # the dirt layer, kept by flipping the cells cleaned between two times, forward or back, shows exactly the
    # cells still dirty at each (a grey pixel each, in the row of the cell from the far wall)
    clean_time = json.loads((team_run / "cleaning.json").read_text())["clean_time"]
    width, height = world["width"], world["height"]
    for at in (2000, 35, 1700, 0, 2600, 2600, 900):
        page.evaluate(f"viewer.setTime({at})")
        dirty = sorted((height - 1 - k // width) * width + k % width for k, c in enumerate(clean_time) if c != -1 and (c is None or c > at))
        grey = page.evaluate("Array.from(viewer.dirt.px.keys()).filter(k => viewer.dirt.px[k] === DIRT_GREY)")
        assert grey == dirty, at
    page.evaluate("viewer.setTime(2000)")
    # the vector arrows change the picture around the selected agent
    before = page.evaluate("Array.from(document.getElementById('room').getContext('2d').getImageData(0, 0, 640, 640).data).reduce((s, v) => s + v, 0)")
    page.keyboard.press("v")
    after = page.evaluate("Array.from(document.getElementById('room').getContext('2d').getImageData(0, 0, 640, 640).data).reduce((s, v) => s + v, 0)")
    assert before != after
    assert "sum" in page.inner_text("#vtable")
    page.screenshot(path=str(ARTIFACTS / "viewer-vectors.png"))
    # play advances time
    page.click("#play")
    page.wait_for_function("viewer.t > 2050", timeout=60_000)
    page.click("#play")
    page.close()


def test_served_run_streams_in_parts(browser, team_run):
    srv = make_server(team_run)
    th = threading.Thread(target=srv.serve_forever, daemon=True)
    th.start()
    try:
        page = open_page(browser, f"http://127.0.0.1:{srv.server_address[1]}/")
        assert page.evaluate("viewer.data.trace_parts") >= 1
        assert page.evaluate("viewer.data.trace.t.length") == len(cleansweep.run(seed=1, agents=3, max_steps=10**6).trace)
        page.evaluate("viewer.setTime(viewer.data.steps)")
        assert page.inner_text("#tlabel").endswith(f"/ {page.evaluate('viewer.data.steps')}")
        page.screenshot(path=str(ARTIFACTS / "viewer-served.png"))
        page.close()
    finally:
        srv.shutdown()
        srv.server_close()


def test_a_served_run_of_every_nth_time_unit_sends_those_rows(team_run):
    import urllib.request

    srv = make_server(team_run, every=10)
    th = threading.Thread(target=srv.serve_forever, daemon=True)
    th.start()
    try:
        base = f"http://127.0.0.1:{srv.server_address[1]}/"
        meta = json.load(urllib.request.urlopen(base + "meta.json"))
        steps = meta["time_units"]
        frames = steps // 10 + 1 + (1 if steps % 10 else 0)
        assert (meta["every"], meta["steps"]) == (10, frames - 1)
        rows = [json.load(urllib.request.urlopen(f"{base}trace/{k}.json")) for k in range(meta["trace_parts"])]
        assert sum(len(p["t"]) for p in rows) == 3 * frames
        assert sorted({t for p in rows for t in p["t"]}) == list(range(frames))
    finally:
        srv.shutdown()
        srv.server_close()


def test_a_page_without_data_says_so(browser, tmp_path):
    page = browser.new_page()
    page.goto((ROOT / "python" / "cleansweep" / "viewer" / "page.html").as_uri())
    page.wait_for_function("document.body.dataset.error", timeout=10_000)
    assert "cannot show this run" in page.inner_text("#error")
    page.close()


def test_bad_run_directories(run_cli, tmp_path, team_run):
    code, out, err = run_cli("view", tmp_path, "--export", tmp_path / "x.html")
    assert_clean_error(code, out, err, "world.json: missing")
    bad = tmp_path / "truncated"
    shutil.copytree(team_run, bad)
    lines = (bad / "trace.csv").read_text().splitlines()
    (bad / "trace.csv").write_text("\n".join(lines[:500] + ["37,1,12.5"]) + "\n")
    code, out, err = run_cli("view", bad, "--export", tmp_path / "y.html")
    assert_clean_error(code, out, err, "trace.csv:501", "truncated")
    assert not (tmp_path / "y.html").exists()
    code, out, err = run_cli("view", team_run, "--export", tmp_path / "ok.html")
    assert code == 0, err
    code, out, err = run_cli("view", team_run, "--export", tmp_path / "ok.html")
    assert_clean_error(code, out, err, "already exists")


def test_a_port_that_is_no_port_or_is_taken_is_refused(run_cli, team_run, tmp_path):
    import socket

    code, out, err = run_cli("view", team_run, "--port", "99999", "--no-open")
    assert_clean_error(code, out, err, "--port must be a port in 0..=65535 (0: a free one), got 99999")
    code, out, err = run_cli("run", "--live", "--port", "70000", "--no-open", "--out", tmp_path / "live")
    assert_clean_error(code, out, err, "--port must be a port in 0..=65535")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        code, out, err = run_cli("view", team_run, "--port", str(port), "--no-open")
        assert_clean_error(code, out, err, f"cannot serve on 127.0.0.1:{port}", "choose another --port")
        # (a long run: it has started writing into its folder when the port is found taken; it is stopped, and its
        # folder goes with it)
        code, out, err = run_cli("run", "--live", "--port", str(port), "--no-open", "--agents", "300", "--world", "paper_room_1024", "--out", tmp_path / "live")
        assert_clean_error(code, out, err, f"cannot serve on 127.0.0.1:{port}")
        assert list(tmp_path.iterdir()) == []


def test_a_page_that_joins_a_live_run_as_it_runs_follows_it(browser, tmp_path):
    """A run long enough that the page opens while it is still being computed (the usual case): the page's
    questions do not collide with the wait for the run's end, frames keep coming past the page's first room
    (its columns grow; they are not sized for --max-steps up front), and stopping the run mid-way ends it
    cleanly, with nothing saved."""
    out = tmp_path / "joined"
    err: list[str] = []
    # 500 robots for 100,000 time units in a 1024 x 1024 building: minutes of computing on any machine, so
    # the page joins long before the end (no trace file: tens of MB a second that the test does not need)
    args = ["--agents", "500", "--world", "paper_room_1024", "--trace", "none", "--out", str(out)]
    with live_page(browser, args, timeout_ms=120_000, until="viewer.limit > 1500 && viewer.data.steps >= viewer.limit", exit_status=130, stderr=err) as page:
        assert page.evaluate("document.body.dataset.liveDone") != "1", "the run was meant to be still going"
        # room for what came, doubled as it came: not for the 100,000 time units of --max-steps
        limit, room = page.evaluate("[viewer.limit, viewer.data.steps]")
        assert limit <= room < 2 * limit + 1024, (limit, room)
        assert page.inner_text("#tlabel").startswith("t = ")
    assert "interrupted" in err[0] and "Traceback" not in err[0] and "Error" not in err[0], err[0]
    assert not out.exists(), "a run stopped mid-way saves nothing"
    assert list(tmp_path.iterdir()) == [], "nor leaves its unfinished folder behind"


def test_live_run_streams_to_the_page(browser, tmp_path):
    out = tmp_path / "live"
    with live_page(browser, ["--agents", "3", "--seed", "1", "--out", str(out)], timeout_ms=30_000) as page:
        steps = cleansweep.run(seed=1, agents=3).summary["steps"]
        assert page.evaluate("viewer.limit") == steps
        assert page.inner_text("#tlabel").endswith(f"/ {steps}")
        assert "finished" in page.inner_text("#loading")
        page.screenshot(path=str(ARTIFACTS / "viewer-live.png"))
        assert wait_until(lambda: (out / "summary.json").exists(), timeout=60), "the live run never saved its run directory"
        assert json.loads((out / "summary.json").read_text())["steps"] == steps


def test_a_live_run_writes_its_run_directory_as_a_run_without_live_does(browser, run_cli, tmp_path):
    """`run --live --trace parquet --snapshot T`: the trace is streamed to trace.parquet as the run goes (none is kept
    in memory), the figure and the snapshot are drawn, and the directory is the one the same run without --live
    writes: the same trace, and `verify` agrees with it."""
    out, plain = tmp_path / "live-pq", tmp_path / "plain-pq"
    args = ["--agents", "2", "--seed", "4", "--trace", "parquet", "--snapshot", "150"]
    with live_page(browser, [*args, "--out", str(out)], timeout_ms=30_000):
        assert wait_until(lambda: (out / "summary.json").exists(), timeout=60), "the live run never saved its run directory"
    assert run_cli("run", *args, "--out", plain)[0] == 0
    for name in ("trace.parquet", "figure.png", "figure-t150.png", "summary.json", "world.json", "cleaning.json"):
        assert (out / name).is_file(), name
    assert not (out / "trace.csv").exists()
    from cleansweep.records import load_run_dir

    live_run, plain_run = load_run_dir(out), load_run_dir(plain)
    for column in ("t", "agent", "x", "y", "heading", "state", "vacuum"):
        assert np.array_equal(getattr(live_run.trace, column), getattr(plain_run.trace, column)), column
    assert json.loads((out / "summary.json").read_text()) == json.loads((plain / "summary.json").read_text())
    code, said, err = run_cli("verify", out)
    assert code == 0, said + err


def test_the_page_draws_the_walls_and_furniture_of_a_world_file(browser, tmp_path):
    d = tmp_path / "flat"
    cleansweep.run(world="flat", seed=0, max_steps=400).save(d, figure=False)
    page = open_page(browser, export_html(d, tmp_path / "flat.html").as_uri())
    page.evaluate("viewer.setTime(0)")
    # a point on the wall between the living room and the bedroom (x = 24, y 5-20), the bed, and open floor
    # (the dirt left is drawn in translucent grey over its cells, so a wall between dirty cells is dark grey)
    assert sum(pixel(page, *to_canvas(page, 24.0, 15.0))[:3]) < 240, "the wall is dark"
    assert pixel(page, *to_canvas(page, 30.0, 15.0))[:3] == [0, 0, 0], "the bed is black"
    assert sum(pixel(page, *to_canvas(page, 18.0, 12.0))[:3]) > 450, "the living room's floor is light"
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "viewer-flat.png"))
    page.close()


def test_the_page_shows_regions_their_cleaning_and_each_robots_region(browser, tmp_path):
    d = tmp_path / "flat"
    r = cleansweep.run(world="flat", seed=0, max_steps=30_000)
    r.save(d, figure=False)
    page = open_page(browser, export_html(d, tmp_path / "flat.html").as_uri())
    names = [reg["name"] for reg in r.world["regions"]]
    rows = page.eval_on_selector_all("#regions tr", "rs => rs.map(r => r.cells[0].textContent)")
    assert rows == names
    end = r.summary["steps"]
    page.evaluate(f"viewer.setTime({end})")
    shares = page.eval_on_selector_all("[data-region-clean]", "cs => cs.map(c => c.textContent)")
    assert shares == ["100%"] * len(names), shares
    page.evaluate("viewer.setTime(0)")
    at0 = page.eval_on_selector_all("[data-region-clean]", "cs => cs.map(c => c.textContent)")
    assert all(s != "100%" for s in at0), at0
    # the robot's region at t = 0 is the region its start lies in
    x0, y0 = r.world["start"][0]
    first = next(reg["name"] for reg in r.world["regions"] if _inside(reg["points"], x0, y0))
    assert page.text_content('[data-agent-region="0"]') == first
    # the start is marked with a ring in the agent's colour (outside the agent's own disc)
    ring = page.evaluate(f"[Math.round(viewer.X({x0}) + Math.max(4, 0.6 * viewer.scale)), Math.round(viewer.Y({y0}))]")
    rgb = pixel(page, *ring)[:3]
    assert rgb[0] < 100 and rgb[1] < 130 and rgb[2] > 110, rgb  # the agent's blue, not the floor's teal and grey
    # the dock is a green square
    dock = r.world["dock"]
    g = pixel(page, *to_canvas(page, dock["x"], dock["y"]))[:3]
    assert g[1] > g[0] + 30 and g[1] > g[2] + 15, g
    # a region's colour shows through under the dirt (the hallway is the first region: teal)
    px = pixel(page, *to_canvas(page, 2.0, 2.0))
    assert px[1] > px[0], px
    # the summary says how long that was in minutes, and how many impacts
    text = page.text_content("#summary")
    assert " min" in text and "impacts" in text
    page.close()


def _inside(pts, x, y) -> bool:
    c = False
    for i in range(len(pts)):
        (xi, yi), (xj, yj) = pts[i], pts[i - 1]
        if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
            c = not c
    return c


def test_the_page_draws_people_pets_clutter_and_the_battery(browser, tmp_path):
    d = tmp_path / "busy"
    r = cleansweep.run(world="flat_busy", behavior="household", seed=2, battery=700, max_steps=1500)
    r.save(d, figure=False)
    page = open_page(browser, export_html(d, tmp_path / "busy.html").as_uri())
    names = page.eval_on_selector_all("[data-actor]", "xs => xs.map(x => x.textContent)")
    assert names == ["ann (person)", "bob (person)", "cleo (person)", "rex (dog)"], names
    track = load_actors(d, r.world)
    t = 300
    page.evaluate(f"viewer.setTime({t})")
    # each person is drawn in purple where actors.csv has them at t (unless a robot is drawn over them)
    robot = (float(r.trace.x[t]), float(r.trace.y[t]))
    for k in range(3):
        x, y = track[t, k]
        if (x - robot[0]) ** 2 + (y - robot[1]) ** 2 < 4:
            continue
        rgb = pixel(page, *to_canvas(page, x, y))[:3]
        assert rgb[2] > rgb[1] + 40 and rgb[0] > rgb[1], (k, rgb)
    # the clutter on the floor at t, by kind, as world.json's times say
    present = [c["kind"] for c in r.world["clutter"] if c["appear"] <= t and (c["remove"] is None or t < c["remove"])]
    text = page.text_content("#clutter-now")
    assert (text == "none") == (not present), (text, present)
    for kind in set(present):
        assert kind in text
    # the battery, as battery.csv has it
    share = load_battery(d, 1)[t, 0]
    assert page.text_content('[data-agent-battery="0"]') == f"{round(100 * share)}%"
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "viewer-household.png"))
    page.close()


def test_a_live_household_streams_its_people_clutter_and_battery(browser, tmp_path):
    out = tmp_path / "live-busy"
    args = ["--world", "flat_busy", "--behavior", "household", "--battery", "700", "--max-steps", "600", "--seed", "2", "--out", str(out)]
    with live_page(browser, args) as page:
        assert wait_until(lambda: (out / "actors.csv").exists() and (out / "summary.json").exists(), timeout=60)
        world = json.loads((out / "world.json").read_text())
        track = load_actors(out, world)
        t = 500
        page.evaluate(f"viewer.setTime({t})")
        names = page.eval_on_selector_all("[data-actor]", "xs => xs.map(x => x.textContent)")
        assert names == ["ann (person)", "bob (person)", "cleo (person)", "rex (dog)"], names
        streamed = page.evaluate(f"[viewer.data.actors.x[{t} * 4], viewer.data.actors.y[{t} * 4]]")
        assert abs(streamed[0] - track[t, 0, 0]) < 1e-3 and abs(streamed[1] - track[t, 0, 1]) < 1e-3, (streamed, track[t, 0])
        present = sum(1 for c in world["clutter"] if c["appear"] <= t and (c["remove"] is None or t < c["remove"]))
        text = page.text_content("#clutter-now")
        assert (text == "none") == (present == 0), (text, present)
        assert page.text_content('[data-agent-battery="0"]') == f"{round(100 * load_battery(out, 1)[t, 0])}%"


def test_a_swarms_page_lists_a_few_robots_and_draws_none_labelled(browser, tmp_path):
    d = tmp_path / "swarm"
    cleansweep.run(seed=0, agents=120, max_steps=30).save(d, figure=False)
    page = open_page(browser, export_html(d, tmp_path / "swarm.html").as_uri())
    listed = page.eval_on_selector_all("[data-agent-state]", "xs => xs.map(x => +x.dataset.agentState)")
    assert listed == list(range(50)), listed
    assert "and 70 more agents" in page.inner_text("#agents")
    # the robot followed is listed too
    page.select_option("#selagent", "99")
    listed = page.eval_on_selector_all("[data-agent-state]", "xs => xs.map(x => +x.dataset.agentState)")
    assert listed == [*range(50), 99], listed
    # no state labels on the canvas: the text drawn is none
    drawn = page.evaluate("""() => { let n = 0; const ctx = document.getElementById('room').getContext('2d');
        const f = ctx.fillText; ctx.fillText = function (...a) { n++; return f.apply(this, a); }; viewer.setTime(10);
        ctx.fillText = f; return n; }""")
    assert drawn == 0, drawn
    # each robot is drawn where it is, in its colour (a swarm's as pixels of a layer of their own)
    tr = load_run_dir(d).trace
    for a in (0, 37, 119):
        row = (tr.t == 10) & (tr.agent == a)
        x, y, h = float(tr.x[row][0]), float(tr.y[row][0]), float(tr.heading[row][0])
        px = pixel(page, *to_canvas(page, x - 0.3 * math.cos(h), y - 0.3 * math.sin(h)))
        colour = page.evaluate(f"COLOURS[{a} % COLOURS.length]")
        assert px[:3] == [int(colour[i : i + 2], 16) for i in (1, 3, 5)], (a, px, colour)
    # the paths, as pixels: each robot's place at t = 5 is on a path by t = 10; going back to 3 takes the later
    # stretches away, and coming forward again draws the same pixels as drawing up to 10 at once
    marked = "() => viewer.trailPixels.px.reduce((n, v) => n + (v !== 0), 0)"
    on_path = "viewer.trailPixels.px[Math.round(viewer.Y(viewer.per[{a}].y[5])) * viewer.trailPixels.W + Math.round(viewer.X(viewer.per[{a}].x[5]))]"
    assert all(page.evaluate(on_path.format(a=a)) != 0 for a in range(120))
    at_ten = page.evaluate(marked)
    page.evaluate("viewer.setTime(3)")
    assert 0 < page.evaluate(marked) < at_ten
    page.evaluate("viewer.setTime(10)")
    assert page.evaluate(marked) == at_ten
    page.close()


def test_a_page_too_big_for_a_browser_is_warned_of(team_run, tmp_path, monkeypatch, capsys):
    """A swarm's page (10,000 robots over 1,000 time units: 384 MB) is written, with a warning that says how
    big it is and what draws the run instead; a page of the usual size gets none."""
    import cleansweep.viewer as viewer
    from cleansweep.cli import main

    assert main(["view", str(team_run), "--export", str(tmp_path / "small.html")]) == 0
    assert "warning" not in capsys.readouterr().err
    rows = sum(1 for _ in open(team_run / "trace.csv")) - 1
    monkeypatch.setattr(viewer, "LARGE_ROWS", rows - 1)
    assert main(["view", str(team_run), "--export", str(tmp_path / "big.html")]) == 0
    err = capsys.readouterr().err
    assert f"warning: {team_run} has {rows:,} trace rows (3 agents x {rows // 3:,} time units)" in err, err
    assert f"cleansweep figure {team_run}" in err and (tmp_path / "big.html").exists()
    # the warning's --every makes a page under the limit, and says nothing
    assert "--every 2 (one time unit in 2) makes it about" in err, err
    assert main(["view", str(team_run), "--export", str(tmp_path / "half.html"), "--every", "2"]) == 0
    assert "warning" not in capsys.readouterr().err
    assert (tmp_path / "half.html").stat().st_size < 0.6 * (tmp_path / "big.html").stat().st_size


def test_a_page_of_every_nth_time_unit_shows_the_run_then(browser, tmp_path, run_cli):
    d = tmp_path / "busy"
    r = cleansweep.run(world="flat_busy", behavior="household", seed=2, battery=700, max_steps=1500)
    r.save(d, figure=False)
    steps = r.summary["steps"]
    html = tmp_path / "every7.html"
    code, out, err = run_cli("view", d, "--export", html, "--every", "7")
    assert code == 0 and err == "", err
    page = open_page(browser, html.as_uri())
    frames = steps // 7 + 1 + (1 if steps % 7 else 0)  # 0, 7, ... and the last time unit
    assert page.evaluate("viewer.limit") == frames - 1
    assert page.evaluate("viewer.data.trace.t.length") == frames, "one robot, one row a frame"
    page.evaluate(f"viewer.setTime({frames - 1})")
    assert page.inner_text("#tlabel") == f"t = {steps} / {steps} (one time unit in 7)"
    f, t = 43, 301
    page.evaluate(f"viewer.setTime({f})")
    assert page.inner_text("#tlabel").startswith(f"t = {t} / {steps}")
    # the robot, the people, the clutter, the battery and the dirt left as they were at time 301
    x, y = float(r.trace.x[t]), float(r.trace.y[t])
    assert page.evaluate(f"[viewer.per[0].x[{f}], viewer.per[0].y[{f}]]") == [round(x, 4), round(y, 4)]
    track = load_actors(d, r.world)
    got = page.evaluate(f"[viewer.data.actors.x[{f} * 4 + 1], viewer.data.actors.y[{f} * 4 + 1]]")
    assert got == [round(float(track[t, 1, 0]), 4), round(float(track[t, 1, 1]), 4)]
    present = [c["kind"] for c in r.world["clutter"] if c["appear"] <= t and (c["remove"] is None or t < c["remove"])]
    text = page.text_content("#clutter-now")
    assert (text == "none") == (not present), (text, present)
    for kind in set(present):
        assert kind in text
    assert page.text_content('[data-agent-battery="0"]') == f"{round(100 * load_battery(d, 1)[t, 0])}%"
    cleaning = json.loads((d / "cleaning.json").read_text())
    dirty = sum(1 for c in cleaning["clean_time"] if c != -1 and (c is None or c > t))
    assert page.evaluate(f"viewer.data.clean_time.filter(c => c >= 0 && c > {f}).length") == dirty
    page.close()
    code, out, err = run_cli("view", d, "--export", tmp_path / "x.html", "--every", "0")
    assert_clean_error(code, out, err, "--every must be at least 1, got 0")


def test_the_live_servers_connection_log_drops_endings_and_tells_the_rest_in_a_line(capsys):
    """What the WebSocket library logs of a connection: a page that went away mid-message is not worth a word
    (nor a traceback); anything else is one line on stderr."""
    from cleansweep.viewer.live import _connection_logger

    log = _connection_logger()
    try:
        raise EOFError("stream ended")
    except EOFError:
        log.error("unexpected internal error", exc_info=True)
    try:
        raise ValueError("bad frame")
    except ValueError:
        log.error("connection handler failed", exc_info=True)
    log.info("connection open")
    assert capsys.readouterr().err == "cleansweep: live viewer connection: connection handler failed: ValueError: bad frame\n"


def test_a_live_run_keeps_frames_for_its_pages_up_to_a_most_and_goes_on(browser):
    """A live run keeps its frames for the pages only up to a number of robot positions (a swarm's would fill the
    memory long before its end): past it, the page is told up to when it holds the run, and the run goes on to
    its end, whole, with its newest time unit kept and the cells cleaned since: the page goes on showing the
    run as it is. The frames go out in batches of bounded size."""
    from cleansweep import _core
    from cleansweep.api import Run, run_args
    from cleansweep.viewer.live import serve_live, stop
    from cleansweep.world_info import world_of

    args = run_args("paper", 3, 1, 3000)
    live = _core.run_live(args, held_rows=3 * 400)
    srv, url, state = serve_live(live, world_of(args), 1, 3000)
    try:
        r = Run(live.result())
        frames, done, full_at = live.frames(0)
        assert done and full_at == 400 and len(frames) == 400
        assert [json.loads(f)["t"] for f in frames] == list(range(400))
        assert len(live.frames(0, 7)[0]) == 7 and len(live.frames(396, 7)[0]) == 4
        # the run itself is whole
        steps = r.summary["steps"]
        assert steps == len(np.unique(r.trace.t)) - 1 and steps > 400
        # past the frames kept: the newest time unit (the last), with every cell cleaned from t = 400 on
        counts = r._raw.clean_counts()
        newest, t, cells = live.newest()
        last = json.loads(newest)
        assert t == last["t"] == steps and cells == len(last["c"]) == counts[-1] - counts[399] > 0
        at_end = r.trace.t == steps
        assert np.allclose(last["p"][0::2], r.trace.x[at_end], atol=1e-4) and np.allclose(last["p"][1::2], r.trace.y[at_end], atol=1e-4)
        assert live.newest(steps) is None, "nothing newer than the last time unit"
        assert json.loads(live.newest(None, cells)[0])["c"] == [] and live.newest(None, cells - 3)[2] == cells
        assert len(json.loads(live.newest(None, cells - 3)[0])["c"]) == 3
        state["summary"] = r.summary
        page = open_page(browser, url)
        page.wait_for_function("document.body.dataset.liveDone === '1' || document.body.dataset.error", timeout=60_000)
        # the frames kept, then one slot for the newest time unit: the page shows the run's end as it is
        assert page.evaluate("[viewer.limit, viewer.nowT, viewer.t]") == [400, steps, 400]
        assert page.inner_text("#tlabel").startswith(f"t = {steps} / {steps}")
        assert page.evaluate("viewer.dirt.clean") == counts[-1], "the dirt layer shows every cell cleaned by the end"
        assert page.evaluate("[viewer.per[0].x[400], viewer.per[0].y[400]]") == last["p"][:2]
        text = page.inner_text("#loading")
        assert f"finished at t = {steps:,}" in text and "from 0 to 399" in text and "then the newest only" in text, text
        # scrubbing back shows the frames kept, with the dirt as it was then
        page.evaluate("viewer.setTime(399)")
        assert page.inner_text("#tlabel").startswith(f"t = 399 / {steps}")
        assert page.evaluate("viewer.dirt.clean") == counts[399]
        page.close()
    finally:
        stop(srv, state)


def test_the_page_server_says_nothing_of_a_page_gone_mid_part_and_a_line_of_anything_else(team_run, capsys):
    """A page closed or reloaded while a part of the trace is on its way breaks the connection: that is not the
    user's problem and gets no traceback; any other failure of a request is one line on stderr."""
    srv = make_server(team_run)
    try:
        for exc in (BrokenPipeError(32, "Broken pipe"), ConnectionResetError(104, "Connection reset by peer"), ValueError("bad part")):
            try:
                raise exc
            except Exception:
                srv.handle_error(None, ("127.0.0.1", 40000))
    finally:
        srv.server_close()
    assert capsys.readouterr().err == "cleansweep: viewer: a request from 127.0.0.1 failed: ValueError: bad part\n"
