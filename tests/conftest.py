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
