"""docs/tutorial.md says what its commands print: its behaviors compile, its mistake gets the diagnostics shown,
its runs and scripts give its numbers (runs are the same bytes on every machine, so a changed number is a
changed engine, and the tutorial must be measured again)."""

import pytest

import cleansweep
from cleansweep.language import check_behavior
from conftest import ROOT, block_and_output, cli, doc_blocks, lines, median_in_lower_bounds, printed_by

DOC = (ROOT / "docs" / "tutorial.md").read_text(encoding="utf-8")
BLOCKS = doc_blocks(ROOT / "docs" / "tutorial.md")


def behaviors() -> dict[str, str]:
    return {info.split()[1]: text for info, text in BLOCKS if info.startswith("sweep ")}


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """An empty folder holding the tutorial's behavior files, as its reader's would, made the working folder."""
    for name, text in behaviors().items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_tutorial_has_its_three_behaviors_and_they_compile():
    assert sorted(behaviors()) == ["careful.sweep", "seek.sweep", "wander.sweep"]
    for name, text in behaviors().items():
        assert check_behavior(text, name) == [], name


def test_check_prints_what_the_tutorial_shows(folder):
    code, out, err = cli("check", "wander.sweep", cwd=folder)
    assert code == 0 and "wander.sweep: ok (runs `main`; states: main)" in DOC
    assert out.strip() == "wander.sweep: ok (runs `main`; states: main)", (out, err)
    # the mistake of section 2: two misspellings in seek.sweep
    seek = (folder / "seek.sweep").read_text(encoding="utf-8")
    typo = seek.replace("move_to_goal(dd)", "move_to_gaol(dd)").replace("clean -> search", "clean -> serch")
    assert typo.count("gaol") == 1 and typo.count("serch") == 1
    (folder / "typo.sweep").write_text(typo, encoding="utf-8")
    code, out, err = cli("check", "typo.sweep", cwd=folder)
    assert code == 1, (code, out, err)
    shown = next(text for info, text in BLOCKS if info == "" and text.startswith("[E201]"))
    assert lines(out + err) == lines(shown)


def test_the_seed_3_runs_give_the_tutorials_figures(folder):
    paper = cleansweep.run(seed=3).summary
    assert (paper["time_to_clean"], paper["lower_bound"]) == (7775, 3446.0)
    assert f"{paper['ratio_to_lower_bound']:.2f}x" == "2.26x"
    wander = cleansweep.run(seed=3, behavior="wander.sweep").summary
    assert wander["time_to_clean"] is None and wander["steps"] == 100_000
    assert (wander["milestones"]["0.9"], wander["milestones"]["0.99"]) == (19_859, 54_649)
    assert f"{wander['coverage']:.2%}" == "99.68%"
    seek = cleansweep.run(seed=3, behavior="seek.sweep").summary
    assert seek["time_to_clean"] == 6455
    assert seek["time_by_state"] == {"search": 1769, "clean": 4686}
    for figure in ["7,775", "not reached", "19,859", "54,649", "99.68%", "6,455", "1,769 (27%)", "4,686 (73%)"]:
        assert figure in DOC, figure


def test_the_comparison_over_thirty_seeds_has_the_tutorials_medians(folder):
    rows = {}
    for name in ["vacuum", "seek.sweep", "wander.sweep"]:
        runs = cleansweep.run_batch(range(30), behavior=name, max_steps=60_000)

        clean = sum(r["time_to_clean"] is not None for r in runs)
        rows[name] = (f"{clean}/30", *(median_in_lower_bounds(runs, key) for key in ["0.9", "0.99", "1.0"]))
    for name, (clean, m90, m99, m100) in rows.items():
        row = next(l for l in DOC.splitlines() if l.startswith(f"| `{name}` |"))
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[1] == clean, (name, cells)
        assert [cells[2].split()[0], cells[3].split()[0], cells[4].split()[0]] == [m90, m99, m100], (name, cells)


@pytest.mark.parametrize("nth", [0, 1], ids=["study.py", "modes.py"])
def test_the_tutorials_scripts_print_what_it_shows(folder, nth):
    script, shown = block_and_output(BLOCKS, "python", nth)
    assert printed_by(script) == lines(shown)
