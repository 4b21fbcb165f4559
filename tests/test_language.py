import json

import pytest

import cleansweep
from cleansweep import BehaviorFileError
from cleansweep.bundled import default_behavior
from cleansweep.language import check_behavior, diagnostic_codes, format_behavior, parse_behavior
from conftest import ROOT, assert_clean_error

BEHAVIORS = sorted((ROOT / "behaviors").glob("*.sweep"))


def test_the_default_behavior_file_is_the_builtin_task():
    assert default_behavior().text == (ROOT / "behaviors" / "vacuum.sweep").read_text(encoding="utf-8")
    b = cleansweep.load_behavior("vacuum")
    assert b.states() == ["forage", "acquire", "vacuum"]
    assert cleansweep.run(seed=4, behavior=b).summary == cleansweep.run(seed=4).summary


@pytest.mark.parametrize("path", BEHAVIORS, ids=[p.name for p in BEHAVIORS])
def test_every_behavior_file_checks_and_runs(path):
    b = cleansweep.load_behavior(path)
    agents = 3 if path.name.startswith("team_") else 1
    r = cleansweep.run(seed=2, behavior=b, max_steps=3000, agents=agents)
    # the edge-cleaning baseline cleans the room's rim only (about 8% of it)
    assert r.summary["coverage"] > (0.05 if path.name == "wall_follow.sweep" else 0.3)


def test_diagnostics_are_structured_records():
    src = "b1 = noise(persistance: 10)\nmain = [@sum b1, b2]\n"
    ds = check_behavior(src, "x.sweep")
    assert [(d.code, d.line, d.column) for d in ds] == [("E202", 1, 12), ("E101", 2, 18)]
    assert ds[0].hint.startswith("did you mean `persistence`?")
    assert ds[1].path == "x.sweep" and ds[1].end_column == 20
    with pytest.raises(BehaviorFileError) as e:
        parse_behavior(src, "x.sweep")
    assert len(e.value.diagnostics) == 2
    assert "x.sweep:1:12" in e.value.rendered and "x.sweep: 2 errors" in e.value.rendered
    assert isinstance(e.value, cleansweep.BehaviorError)
    assert {c for c, _ in diagnostic_codes()} >= {"E001", "E002", "E101", "E405", "E501"}


def test_format_is_canonical_and_keeps_comments():
    src = "# c\nb = noise( persistence:10 )  # t\nmain=[@sum 0.5*b,vacuum_dirt()]\n"
    out = format_behavior(src)
    assert out == "# c\nb = noise(persistence: 10)  # t\nmain = [@sum 0.5*b, vacuum_dirt()]\n"
    assert format_behavior(out) == out
    with pytest.raises(BehaviorFileError):
        format_behavior("b = noise(\n")


def test_cli_check(run_cli, tmp_path):
    code, out, err = run_cli("check", *BEHAVIORS)
    assert code == 0, err
    assert out.count(": ok") == len(BEHAVIORS)
    bad = tmp_path / "bad.sweep"
    bad.write_text("b1 = noise(persistance: 10)\nb2 = move_to_goal(find_obstacle())\nmain = [@summ b1, b2]\n")
    code, out, err = run_cli("check", bad)
    assert code == 1
    assert "Traceback" not in err
    for needle in ("E202", "E303", "E206", f"{bad}:1:12", "did you mean `persistence`?", "did you mean `@sum`?", "3 errors"):
        assert needle in err, needle
    code, out, err = run_cli("check", "--json", bad)
    assert code == 1
    rec = json.loads(out)
    assert rec["ok"] is False and [d["code"] for d in rec["diagnostics"]] == ["E202", "E303", "E206"]
    code, out, err = run_cli("check", tmp_path / "missing.sweep")
    assert_clean_error(code, out, err, "no such behavior file")
    # an empty name (a shell variable that was never set) is said to be one, not read as the folder `.`
    code, out, err = run_cli("run", "--behavior", "", "--max-steps", "5", "--out", tmp_path / "e")
    assert_clean_error(code, out, err, "no behavior given (an empty name)")
    code, out, err = run_cli("run", "--world", "", "--max-steps", "5", "--out", tmp_path / "e")
    assert_clean_error(code, out, err, "no world given (an empty name")


def test_cli_run_with_a_behavior_file(run_cli, tmp_path):
    code, out, err = run_cli("run", "--behavior", ROOT / "behaviors" / "random_wander.sweep", "--max-steps", "500", "--no-save", "--json")
    assert code == 0, err
    s = json.loads(out)
    assert list(s["time_by_state"]) == ["main"] and s["vacuum_fraction"] == 1.0
    bad = tmp_path / "bad.sweep"
    bad.write_text("main = [@sum nois()]\n")
    code, out, err = run_cli("run", "--behavior", bad, "--no-save")
    assert code == 2 and "E201" in err and "did you mean `noise`?" in err and "Traceback" not in err
    code, out, err = run_cli("run", "--behavior", bad, "--set", "avoid.gain=1", "--no-save")
    assert code == 2 and "E201" in err, "the file's own errors come first"
    # --set overrides any behavior's parameters by path; the task's names are aliases in vacuum.sweep
    wander = ROOT / "behaviors" / "random_wander.sweep"
    code, out, err = run_cli("run", "--behavior", wander, "--set", "wander.persistence=3", "--max-steps", "500", "--no-save", "--json")
    assert code == 0, err
    assert json.loads(out) != s, "the override changed the run"
    code, out, err = run_cli("run", "--behavior", wander, "--set", "wander.persistance=3", "--no-save")
    assert_clean_error(code, out, err, "the override `wander.persistance` matches nothing", "did you mean `wander.persistence`?")
    code, out, err = run_cli("run", "--behavior", wander, "--set", "avoid.gain=1", "--no-save")
    assert_clean_error(code, out, err, "the override `avoid.gain` matches nothing")


def test_set_names_are_aliases_of_override_paths():
    import cleansweep.language as lang

    by_name = cleansweep.run(seed=6, max_steps=3000, params={"avoid.gain": 1.1, "noise.forage": 0.7}).summary
    by_path = cleansweep.run(seed=6, max_steps=3000, behavior=lang.load_behavior("vacuum", {"b1.gain": 1.1, "A_f.b2.gain": 0.7})).summary
    by_alias = cleansweep.run(seed=6, max_steps=3000, behavior=lang.load_behavior("vacuum", {"avoid.gain": 1.1, "noise.forage": 0.7})).summary
    assert by_name == by_path == by_alias
    assert by_name != cleansweep.run(seed=6, max_steps=3000).summary


def test_cli_show_tree_and_dot(run_cli):
    code, out, err = run_cli("show", ROOT / "behaviors" / "vacuum.sweep")
    assert code == 0, err
    assert out.startswith("A_vt = @fsa") and "forage -> acquire when A_dd" in out
    code, out, err = run_cli("show", ROOT / "behaviors" / "vacuum.sweep", "--dot")
    assert code == 0 and out.startswith("digraph assemblage {") and "doublecircle" in out


def test_cli_fmt(run_cli, tmp_path):
    f = tmp_path / "messy.sweep"
    f.write_text("b=noise( persistence:10 ) # keep me\nmain=[@sum 0.5*b,vacuum_dirt()]\n")
    code, out, err = run_cli("fmt", "--check", f)
    assert code == 1 and "would be reformatted" in out
    code, out, err = run_cli("fmt", f)
    assert code == 0, err
    assert f.read_text() == "b = noise(persistence: 10)  # keep me\nmain = [@sum 0.5*b, vacuum_dirt()]\n"
    code, out, err = run_cli("fmt", "--check", f)
    assert code == 0
    broken = tmp_path / "broken.sweep"
    broken.write_text("b = noise(\n")
    code, out, err = run_cli("fmt", broken)
    assert code == 2 and "E002" in err
    assert broken.read_text() == "b = noise(\n", "a file with syntax errors is left untouched"
    code, out, err = run_cli("fmt", "--check", *BEHAVIORS)
    assert code == 0, out + err


def test_language_reference_lists_every_code():
    text = (ROOT / "docs" / "language.md").read_text()
    for code, meaning in diagnostic_codes():
        assert f"| {code} | {meaning} |" in text, code
