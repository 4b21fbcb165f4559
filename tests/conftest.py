import contextlib
import io
import math
import re
import statistics
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def cli(*args, cwd=None):
    """Run the real command line in a subprocess; returns (exit code, stdout, stderr)."""
    p = subprocess.run(
        [sys.executable, "-m", "cleansweep", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def run_cli():
    return cli


def assert_clean_error(code, out, err, *needles):
    """A misuse: exit 2, one error line (argparse may add its usage lines), no traceback."""
    assert code == 2, (code, out, err)
    assert "Traceback" not in err and "panicked" not in err, err
    lines = [l for l in err.strip().splitlines() if "error" in l]
    assert len(lines) == 1, err
    for n in needles:
        assert n in lines[0], (n, err)


def wait_until(condition, timeout: float, interval: float = 0.005) -> bool:
    """Poll `condition` until it holds or `timeout` seconds pass; True when it held.

    Tests wait for what they need (a row in a database, a file written), never for a fixed time.
    """
    import threading
    import time

    deadline = time.monotonic() + timeout
    pause = threading.Event()
    while True:
        if condition():
            return True
        if time.monotonic() >= deadline:
            return False
        pause.wait(interval)


def doc_blocks(path: Path) -> list[tuple[str, str]]:
    """A Markdown file's fenced blocks, in order: (info string, text)."""
    return re.findall(r"^```([^\n]*)\n(.*?)^```$", path.read_text(encoding="utf-8"), flags=re.S | re.M)


def block_and_output(blocks: list[tuple[str, str]], kind: str, nth: int = 0) -> tuple[str, str]:
    """The `nth` block of `kind` among a document's `blocks`, and the plain block that follows it (what it prints)."""
    at = [k for k, (info, _) in enumerate(blocks) if info == kind][nth]
    assert blocks[at + 1][0] == "", "a block of output follows"
    return blocks[at][1], blocks[at + 1][1]


def lines(text: str) -> list[str]:
    """A text's lines without the blanks around it or at their ends (as a documentation block shows them)."""
    return [line.rstrip() for line in text.strip().splitlines()]


def median_in_lower_bounds(runs: list[dict], milestone: str) -> str:
    """A milestone's median in lower bounds as compare.md gives it: a run that never got there counts as the
    longest, and `never` when half or more did not."""
    times = [r["milestones"].get(milestone) for r in runs]
    m = statistics.median(math.inf if t is None else t / r["lower_bound"] for t, r in zip(times, runs))
    return "never" if math.isinf(m) else f"{m:.2f}"


def printed_by(script: str) -> list[str]:
    """What a documentation's Python block prints, line by line (run here, in the working folder)."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(script, "<documentation block>", "exec"), {"__name__": "documentation"})
    return lines(out.getvalue())
