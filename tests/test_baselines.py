"""The field's reactive baselines as bundled behaviors (issue 13): random_bounce, spiral, wall_follow, roomba."""

import re

import numpy as np
import pytest

import cleansweep

BASELINES = ("random_bounce", "spiral", "wall_follow", "roomba")


@pytest.mark.parametrize("name", BASELINES)
def test_each_baseline_runs_by_name_with_the_vacuum_always_on(name):
    for world in ("paper", "flat"):
        r = cleansweep.run(world=world, behavior=name, seed=3, max_steps=1500)
        assert r.summary["vacuum_fraction"] == 1.0
        assert r.summary["coverage"] > 0.02
        assert r.summary["path_length"] > 0.9 * r.summary["steps"], "they drive at full speed"


def test_random_bounce_goes_straight_between_bumps():
    r = cleansweep.run(behavior="random_bounce", seed=5, max_steps=400)
    h = r.trace.heading
    turns = int((np.abs(np.diff(np.unwrap(h))) > 1e-6).sum())
    # a turn at each bump (and where a move slides along a surface), straight in between
    assert 0 < turns < r.summary["steps"] / 3, (turns, r.summary["steps"])


def test_spiral_starts_by_spiralling_out():
    r = cleansweep.run(world="hallway", behavior="spiral", seed=1, max_steps=300)
    tr = r.trace
    # until the first bump, it turns every time unit and stays near where it began
    states = [r.state_names[s] for s in tr.state]
    first_bounce = states.index("bounce") if "bounce" in states else len(states)
    assert first_bounce > 5
    d = np.hypot(tr.x[:first_bounce] - tr.x[0], tr.y[:first_bounce] - tr.y[0])
    assert d.max() < first_bounce  # a spiral, not a straight line


def test_wall_follow_keeps_to_the_walls():
    r = cleansweep.run(behavior="wall_follow", seed=2, max_steps=2000)
    tr, w = r.trace, r.world
    edge = np.minimum.reduce([tr.x, tr.y, w["width"] - tr.x, w["height"] - tr.y])
    assert np.median(edge[500:]) < 1.0, "after finding a wall, it stays along the room's walls"


def test_roomba_switches_between_its_modes():
    r = cleansweep.run(world="flat", behavior="roomba", seed=4, max_steps=3000)
    assert all(r.summary["time_by_state"][s] > 0 for s in ("spiral", "bounce", "follow")), r.summary["time_by_state"]


@pytest.mark.parametrize("name", ("boustrophedon", "spanning_tree"))
def test_the_planned_baselines_finish_and_cover_first(name):
    for world in ("paper", "flat"):
        out = cleansweep.run_batch(range(3), world=world, behavior=cleansweep.load_behavior(name), max_steps=30_000)
        assert all(s["completed"] for s in out), [s["coverage"] for s in out]
        assert all(s["time_by_state"]["cover"] > 0 for s in out)


def test_boustrophedon_in_the_paper_room_is_near_the_lower_bound():
    out = cleansweep.run_batch(range(8), world="paper", behavior=cleansweep.load_behavior("boustrophedon"), max_steps=30_000)
    r99 = np.median([s["milestones"]["0.99"] / s["lower_bound"] for s in out])
    r100 = np.median([s["time_to_clean"] / s["lower_bound"] for s in out])
    assert r99 <= 1.4 and r100 <= 1.5, (r99, r100)


def test_compare_ranks_behaviors_against_the_lower_bound(tmp_path, run_cli):
    out = tmp_path / "cmp"
    args = ["random_bounce", "boustrophedon", "--world", "paper", "--world", "hallway", "--seeds", "3", "--max-steps", "40000"]
    code, o, err = run_cli("compare", *args, "--out", str(out), "--quiet")
    assert code == 0, err
    text = (out / "compare.md").read_text()
    for heading in ("## `paper`", "## `hallway`"):
        assert heading in text
    assert (
        "`boustrophedon` | 3/3" in text
        and "Koopman" in text
        and "Ranked by the median time to 99% (those that never get there by the median coverage they reach): `boustrophedon`" in text
    )
    assert (out / "img" / "compare-paper.png").stat().st_size > 5_000
    assert (out / "results.sqlite").exists()
    # behaviors that never get to 99% are ranked by the coverage they reach, and it is shown
    short = tmp_path / "short"
    code, o, err = run_cli("compare", "wall_follow", "boustrophedon", "--world", "paper", "--seeds", "2", "--max-steps", "400", "--out", str(short), "--quiet")
    assert code == 0, err
    line = next(x for x in (short / "compare.md").read_text().splitlines() if x.startswith("Ranked by"))
    got = re.findall(r"`(\w+)` never \((\d+)% covered\)", line)
    assert [b for b, _ in got] == ["boustrophedon", "wall_follow"] and int(got[0][1]) > int(got[1][1]), line
    # the same comparison again resumes (nothing to run); another one in the same folder needs --force
    code, o, err = run_cli("compare", *args, "--out", str(out), "--quiet")
    assert code == 0, err
    code, o, err = run_cli("compare", "roomba", "--seeds", "3", "--out", str(out), "--quiet")
    assert code != 0 and "--force" in err and "Traceback" not in err
    code, o, err = run_cli("compare", "no_such_behavior", "--seeds", "3", "--out", str(tmp_path / "x"), "--quiet")
    assert code == 2 and "no_such_behavior" in err and "Traceback" not in err, err
    code, o, err = run_cli("compare", "random_bounce", "--world", "flt", "--seeds", "3", "--out", str(tmp_path / "x"), "--quiet")
    assert code == 2 and "--world flt" in err and "did you mean `flat`?" in err, err
    assert not (tmp_path / "x").exists(), "nothing is written for a misspelt name"


def test_the_planners_own_path_is_reported_beside():
    from cleansweep.compare import plan_length

    b = plan_length("paper", "boustrophedon", 0)
    s = plan_length("paper", "spanning_tree", 0)
    assert 0.9 < b < 1.3 and 0.3 < s < 1.0, (b, s)
    assert plan_length("paper", "random_bounce", 0) is None


@pytest.mark.parametrize("name", BASELINES + ("boustrophedon", "spanning_tree"))
def test_baseline_runs_replay_independently(name, tmp_path, run_cli):
    d = tmp_path / name
    code, out, err = run_cli("run", "--world", "flat", "--behavior", name, "--seed", "6", "--max-steps", "4000", "--out", str(d), "--no-figure")
    assert code == 0, err
    code, out, err = run_cli("verify", str(d))
    assert code == 0, err
