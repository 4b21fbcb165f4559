import json

import pytest

import cleansweep
from cleansweep import ConfigError
from conftest import ROOT, assert_clean_error

GOAL = ROOT / "behaviors" / "team_goal.sweep"


def test_team_runs_record_every_agent(tmp_path):
    r = cleansweep.run(seed=1, agents=3, behavior=cleansweep.load_behavior(GOAL), comm={"range": 30, "loss": 0.2})
    s = r.summary
    assert s["agents"] == 3 and len(s["per_agent"]) == 3 and s["completed"]
    m = s["messages"]
    assert m["sent"] > 0 and m["lost"] > 0 and m["delivered"] > 0
    assert set(r.trace.agent.tolist()) == {0, 1, 2}
    assert s["lower_bound"] == pytest.approx(s["cleanable_cells"] / 3)
    out = r.save(tmp_path / "team")
    from cleansweep.verify import verify_run_dir

    _, bad = verify_run_dir(out)
    assert bad == []


def test_given_starts_and_heterogeneous_teams():
    drawn = cleansweep.run(seed=0, agents=2, max_steps=1).world["start"]
    swapped = [tuple(drawn[1]), tuple(drawn[0])]
    r = cleansweep.run(seed=0, agents=2, starts=swapped, max_steps=10)
    assert r.world["start"] == [list(p) for p in swapped]
    wander = cleansweep.load_behavior(ROOT / "behaviors" / "random_wander.sweep")
    r = cleansweep.run(seed=0, agents=2, behavior=[cleansweep.load_behavior(ROOT / "behaviors" / "vacuum.sweep"), wander], max_steps=500)
    assert r.state_names == ["forage", "acquire", "vacuum", "main"]
    with pytest.raises(ConfigError, match="2 behaviors for 3 agents"):
        cleansweep.run(agents=3, behavior=[wander, wander])
    with pytest.raises(ConfigError, match="overlaps"):
        cleansweep.run(agents=2, starts=[(2.0, 2.0), (2.5, 2.0)])
    with pytest.raises(ConfigError, match="unknown communication parameter `lag`"):
        cleansweep.run(agents=2, comm={"lag": 2})


@pytest.mark.parametrize(
    "args, needles",
    [
        (["run", "--agents", "0", "--no-save"], ["--agents must be in 1..="]),
        (["run", "--agents", "5000", "--no-save"], ["do not fit"]),
        (["run", "--agents", "3", "--comm", "lag=1", "--no-save"], ["unknown communication parameter `lag`"]),
        (["run", "--agents", "3", "--comm", "loss=2", "--no-save"], ["loss", "probability"]),
        (["run", "--behavior", str(GOAL), "--no-save"], ["runs alone", "--agents 2 or more"]),
        (["run", "--agents", "3", "--behavior", str(GOAL), "--behavior", str(GOAL), "--no-save"], ["2 --behavior files for 3 agents"]),
        (["run", "--start", "1;2", "--no-save"], ["--start expects X,Y"]),
        (["run", "--start", "999,999", "--no-save"], ["agent 0 at (999, 999) lies outside the room", "0.5..63.5 x 0.5..63.5"]),
        (["run", "--start", "0.2,5", "--no-save"], ["agent 0 at (0.2, 5) lies outside the room"]),
        (["run", "--max-steps", "50", "--snapshot", "80", "--no-save"], ["after the run's last time unit"]),
    ],
)
def test_team_bad_input(run_cli, args, needles):
    code, out, err = run_cli(*args)
    assert_clean_error(code, out, err, *needles)


def test_cli_team_run_with_snapshot(run_cli, tmp_path):
    out = tmp_path / "t3"
    code, o, e = run_cli("run", "--agents", "3", "--behavior", GOAL, "--comm", "range=25", "--seed", "2", "--out", out, "--snapshot", "400")
    assert code == 0, e
    assert (out / "figure-t400.png").exists() and (out / "figure.png").exists()
    s = json.loads((out / "summary.json").read_text())
    assert s["agents"] == 3 and s["messages"]["out_of_range"] > 0


def test_reproduce_small(run_cli, tmp_path):
    import re

    import numpy as np

    report = tmp_path / "repro" / "report.md"
    report.parent.mkdir()
    code, o, e = run_cli("reproduce", "--seeds", "3", "--out", report, "--quiet")
    assert code == 0, e
    text = report.read_text()
    # the report's numbers are the runs' numbers: recompute the medians of seeds 0-2 here
    t1 = [s["time_to_clean"] for s in cleansweep.run_batch(range(3))]
    vacuum = cleansweep.load_behavior("vacuum")
    t3 = [s["time_to_clean"] for s in cleansweep.run_batch(range(3), agents=3, behavior=vacuum)]
    m1, m3 = float(np.median(t1)), float(np.median(t3))
    row1 = re.search(r"\| one agent: time to clean \| 7692 \| ([\d,]+) \[", text)
    assert row1 and float(row1.group(1).replace(",", "")) == round(m1), (row1, m1)
    row3 = re.search(r"\| three agents, communication `none`: time to clean \| 1554 \| ([\d,]+) \[", text)
    assert row3 and float(row3.group(1).replace(",", "")) == round(m3), (row3, m3)
    assert f"{m1 / m3:.2f} (ratio of medians)" in text
    for needle in ("7692 / 1554 = 4.95", "| 8 |", "Wilcoxon", "Figure 5"):
        assert needle in text, needle
    for img in ("reproduction-fig4.png", "reproduction-fig5.png", "reproduction-fig6.png", "reproduction-teams.png"):
        png = (report.parent / "img" / img).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5_000, img
    code, o, e = run_cli("reproduce", "--seeds", "3", "--out", report)
    assert_clean_error(code, o, e, "already exists", "--force")


def test_reproduce_in_a_world_with_walls_uses_the_planned_behaviors(run_cli, tmp_path):
    import re

    import numpy as np

    report = tmp_path / "flat.md"
    code, o, e = run_cli("reproduce", "--world", "flat", "--seeds", "2", "--out", report, "--quiet")
    assert code == 0, e
    text = report.read_text()
    assert text.startswith("# The paper's experiments in `flat`") and "`vacuum_planned` (none)" in text
    t1 = [s["time_to_clean"] for s in cleansweep.run_batch(range(2), world="flat", behavior=cleansweep.load_behavior("vacuum_planned"))]
    row1 = re.search(r"\| one agent: time to clean \| 7692 \| ([\d,]+) \[", text)
    assert row1 and float(row1.group(1).replace(",", "")) == round(float(np.median(t1))), (row1, t1)
    assert "Where the paper disagrees with itself" not in text and " min " in text
    assert (tmp_path / "img" / "reproduction-flat-fig4.png").exists()
    # a team bigger than the world file's starts: the first agent starts at the file's start, the rest are drawn
    r = cleansweep.run(world="hallway", agents=3, max_steps=10)
    start = cleansweep.load_world("hallway").describe()["starts"][0]
    assert r.world["start"][0] == start and len(r.world["start"]) == 3


def test_committed_reproduction_report_is_the_generated_one():
    import re

    import numpy as np

    text = (ROOT / "docs" / "reproduction.md").read_text()
    assert text.startswith("# Reproducing the paper's results")
    seeds = int(re.search(r"`cleansweep reproduce --seeds (\d+)`", text).group(1))
    # the committed figures are what the engine gives today for those rooms
    m1 = float(np.median([s["time_to_clean"] for s in cleansweep.run_batch(range(seeds))]))
    row1 = re.search(r"\| one agent: time to clean \| 7692 \| ([\d,]+) \[", text)
    assert row1 and float(row1.group(1).replace(",", "")) == round(m1), "docs/reproduction.md is stale: make reproduce"
    vacuum = cleansweep.load_behavior("vacuum")
    m3 = float(np.median([s["time_to_clean"] for s in cleansweep.run_batch(range(seeds), agents=3, behavior=vacuum)]))
    row3 = re.search(r"\| three agents, communication `none`: time to clean \| 1554 \| ([\d,]+) \[", text)
    assert row3 and float(row3.group(1).replace(",", "")) == round(m3), "docs/reproduction.md is stale: make reproduce"
    for img in ("reproduction-fig4.png", "reproduction-fig5.png", "reproduction-fig6.png", "reproduction-teams.png"):
        assert (ROOT / "docs" / "img" / img).exists()
