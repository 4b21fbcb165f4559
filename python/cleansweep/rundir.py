"""The run directory of SIMULATION.md, written all at once or not at all.

Files are first written into a hidden sibling folder, then moved into place with one rename, so an
interrupted or failed write never leaves a half-written run directory, and an existing one is replaced
only with ``force=True``.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from cleansweep.records import RECORD_FILES, RunDirError

__all__ = ["RECORD_FILES", "RunDirError", "atomic_dir", "check_replaceable", "write_run_dir"]

# every file a run directory may hold (SIMULATION.md, WORLDS.md; figure-tT.png from --snapshot)
RUN_FILES = frozenset({*RECORD_FILES, "trace.parquet", "figure.png", "actors.csv", "battery.csv", "vectors.csv"})


def _run_file(p: Path) -> bool:
    return p.is_file() and (p.name in RUN_FILES or (p.name.startswith("figure-t") and p.suffix == ".png"))


def check_replaceable(out: Path) -> None:
    """Refuse to replace ``out`` unless it is a run directory (or empty): ``--force`` replaces a run, never a
    folder of the user's that happens to be named."""
    if not out.is_dir():
        return
    foreign = sorted(p.name for p in out.iterdir() if not _run_file(p))
    if foreign:
        more = f" and {len(foreign) - 1} more" if len(foreign) > 1 else ""
        raise RunDirError(f"{out} holds {foreign[0]}{more}, which no run writes: --force replaces only a run directory; choose another --out")


@contextlib.contextmanager
def atomic_dir(out: Path, force: bool) -> Iterator[Path]:
    """A hidden sibling folder to write into; moved into place as `out` when the block succeeds."""
    out = Path(out)
    if out.exists() and not force:
        raise RunDirError(f"{out} already exists; pass --force (force=True) to replace it")
    if out.exists() and not out.is_dir():
        raise RunDirError(f"{out} exists and is not a directory")
    check_replaceable(out)
    parent = out.parent if str(out.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-", dir=parent))
    except OSError as e:
        raise RunDirError(f"cannot write into {parent}: {e.strerror or e}") from None
    try:
        yield tmp
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=parent))
            os.rename(out, old / "run")
            os.rename(tmp, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, out)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise RunDirError(f"cannot write {out}: {e.strerror or e}") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def write_run_dir(run, out: Path, force: bool = False, figure: bool = True) -> Path:
    """Write a finished run (held in memory) as a run directory."""
    with atomic_dir(out, force) as tmp:
        run._raw.write_records(str(tmp))
        if figure:
            from cleansweep.figure import draw_run
            from cleansweep.records import load_actors, load_battery

            draw_run(
                run.world,
                run.trace,
                run.state_names,
                run.summary,
                tmp / "figure.png",
                actors=load_actors(tmp, run.world),
                battery=load_battery(tmp, len(run.world["start"])),
            )
    return Path(out)
