"""docs/your-map.md says what its commands print: the example ROS map imports as it shows, the file with its
additions checks, and the comparison, the modes and the battery sizes give its numbers (runs are the same bytes on
every machine, so a changed number is a changed engine, and the walk-through must be measured again)."""

import re
import shutil
import statistics
from pathlib import Path

import pytest

import cleansweep
from conftest import ROOT, block_and_output, cli, doc_blocks, lines, median_in_lower_bounds, printed_by

DOC = ROOT / "docs" / "your-map.md"
BLOCKS = doc_blocks(DOC)


def shown_after(kind: str, nth: int = 0) -> tuple[str, str]:
    return block_and_output(BLOCKS, kind, nth)


def without_times(text: str) -> list[str]:
    """A text's lines with the time an import took taken out (it is the machine's)."""
    return [re.sub(r"imported in [0-9.]+ s", "imported in T", line) for line in lines(text)]


def with_additions(world: Path) -> None:
    """Append the walk-through's additions (its TOML block) to an imported world file."""
    additions = next(text for kind, text in BLOCKS if kind == "toml")
    with open(world, "a", encoding="utf-8") as f:
        f.write("\n" + additions)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """An empty folder with the example map, imported and with the walk-through's additions."""
    d = tmp_path_factory.mktemp("your-map")
    for name in ["two_bed_flat.yaml", "two_bed_flat.pgm"]:
        shutil.copy(ROOT / "docs" / "examples" / "ros" / name, d / name)
    command, shown = shown_after("sh", 0)
    assert command.strip() == "cleansweep world import two_bed_flat.yaml --out flat.toml"
    code, out, err = cli("world", "import", "two_bed_flat.yaml", "--out", "flat.toml", cwd=d)
    assert code == 0, err
    assert without_times(out) == without_times(shown)
    with_additions(d / "flat.toml")
    return d


def test_despeckling_the_map_gives_what_the_walk_through_shows(folder, monkeypatch):
    command, shown = shown_after("sh", 1)
    assert command.strip() == "cleansweep world import two_bed_flat.yaml --out clean.toml --despeckle 0.01"
    code, out, err = cli("world", "import", "two_bed_flat.yaml", "--out", "clean.toml", "--despeckle", "0.01", cwd=folder)
    assert code == 0, err
    assert without_times(err + out) == without_times(shown)
    with_additions(folder / "clean.toml")
    monkeypatch.chdir(folder)
    text = DOC.read_text(encoding="utf-8")
    for world in ["clean.toml", "flat.toml"]:
        runs = cleansweep.run_batch(range(30), world=world, behavior="household")
        time = statistics.median(r["time_to_clean"] for r in runs)
        collisions = statistics.median(r["collisions"] for r in runs)
        assert f"{time:,}" in text and f"{collisions:g} collisions" in text, (world, time, collisions)


def test_the_file_with_its_additions_checks_and_draws(folder):
    _, shown = shown_after("sh", 2)
    code, out, err = cli("world", "check", "flat.toml", cwd=folder)
    assert code == 0, err
    assert out.strip() == shown.strip()
    code, out, err = cli("world", "show", "flat.toml", "--out", "flat.png", cwd=folder)
    assert code == 0 and (folder / "flat.png").stat().st_size > 1000, err


def test_the_ranking_has_the_walk_throughs_medians(folder, monkeypatch):
    monkeypatch.chdir(folder)
    for name in ["household", "vacuum_planned", "boustrophedon", "random_bounce"]:
        runs = cleansweep.run_batch(range(30), world="flat.toml", behavior=name)
        clean = sum(r["time_to_clean"] is not None for r in runs)
        want = [f"{clean}/30", *(median_in_lower_bounds(runs, key) for key in ["0.9", "0.99", "1.0"])]
        row = next(line for line in DOC.read_text(encoding="utf-8").splitlines() if line.startswith(f"| `{name}` |"))
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert [cells[1], *(c.split()[0] for c in cells[2:5])] == want, (name, cells)


@pytest.mark.parametrize("nth", [0, 1], ids=["modes.py", "battery.py"])
def test_the_walk_throughs_scripts_print_what_it_shows(folder, monkeypatch, nth):
    monkeypatch.chdir(folder)
    script, shown = shown_after("python", nth)
    assert printed_by(script) == lines(shown)
