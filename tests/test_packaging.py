"""The package as a user gets it: a wheel built from this tree, installed into a fresh virtual environment,
driven from an empty folder with nothing of the checkout in reach.

This is the test that catches package data left behind (behaviors, experiments, the viewer's page), paths
into the checkout, dependencies that are not declared and typing markers that do not ship.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT

MATURIN = Path(sys.executable).with_name("maturin")


def _sh(args, cwd, env=None, timeout=600):
    p = subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    code, o, e = _sh([MATURIN, "build", "--release", "--quiet", "--out", out], cwd=ROOT)
    assert code == 0, o + e
    (w,) = out.glob("cleansweep-*.whl")
    return w


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """(run, empty folder): `run(*args)` runs a program of the fresh environment in the empty folder."""
    venv = tmp_path_factory.mktemp("venv") / "env"
    code, o, e = _sh([sys.executable, "-m", "venv", venv], cwd=venv.parent)
    assert code == 0, o + e
    bin_ = venv / "bin"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["PATH"] = f"{bin_}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    code, o, e = _sh([bin_ / "python", "-m", "pip", "install", "--quiet", "--disable-pip-version-check", wheel], cwd=venv.parent, env=env)
    assert code == 0, o + e
    empty = tmp_path_factory.mktemp("empty")

    def run(*args, cwd=None):
        prog = args[0]
        exe = bin_ / prog if (bin_ / prog).exists() else prog
        return _sh([exe, *args[1:]], cwd=cwd or empty, env=env)

    run.env = env  # type: ignore[attr-defined]
    return run, empty, bin_


def test_the_wheel_carries_every_file_the_package_reads(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    bundled = sorted(p.name for p in (ROOT / "python/cleansweep/behaviors").glob("*.sweep"))
    assert bundled, "no bundled behaviors in the tree"
    for b in bundled:
        assert f"cleansweep/behaviors/{b}" in names
    for e in (ROOT / "python/cleansweep/experiments").glob("*.toml"):
        assert f"cleansweep/experiments/{e.name}" in names
    for w in (ROOT / "python/cleansweep/worlds").glob("*.toml"):
        assert f"cleansweep/worlds/{w.name}" in names
    for f in ("cleansweep/viewer/page.html", "cleansweep/py.typed", "cleansweep/_core.pyi", "cleansweep/cli/__init__.py"):
        assert f in names, f
    # no symbolic link stands in for a file (a link to the checkout does not survive installation)
    for info in zipfile.ZipFile(wheel).infolist():
        assert (info.external_attr >> 16) & 0o170000 != 0o120000, info.filename


def test_installed_commands_work_from_an_empty_folder(installed):
    run, empty, bin_ = installed
    # the default run: the bundled paper task
    code, out, err = run("cleansweep", "run", "--seed", "0", "--out", "r0")
    assert code == 0, err
    s = json.loads((empty / "r0" / "summary.json").read_text())
    assert s["completed"]
    # the installed package runs the same bytes as the checkout (the golden trace of seed 0)
    from test_rundir import GOLDEN_SEED0

    assert hashlib.sha256((empty / "r0" / "trace.csv").read_bytes()).hexdigest() == GOLDEN_SEED0
    code, out, err = run("cleansweep", "verify", "r0")
    assert code == 0 and "ok" in out, err
    # a team on two threads with trace.parquet: the engine writes it and reads it back, with no Python Parquet
    # library installed
    code, out, err = run(
        "cleansweep", "run", "--agents", "40", "--max-steps", "200", "--threads", "2", "--trace", "parquet", "--out", "pq", "--no-figure", "--quiet"
    )
    assert code == 0, err
    assert (empty / "pq" / "trace.parquet").exists() and not (empty / "pq" / "trace.csv").exists()
    code, out, err = run("cleansweep", "verify", "pq")
    assert code == 0 and "ok" in out, err
    # bundled behaviors by name, and the list of them
    code, out, err = run("cleansweep", "behaviors")
    assert code == 0, err
    listed = [line.split()[0] for line in out.splitlines() if line.strip()]
    assert {"vacuum", "mop_floor", "tuned", "random_wander"} <= set(listed)
    code, out, err = run("cleansweep", "run", "--behavior", "mop_floor", "--seed", "1", "--max-steps", "3000", "--json", "--no-save")
    assert code == 0, err
    assert "mopped_coverage" in json.loads(out)
    code, out, err = run("cleansweep", "run", "--behavior", "mop_flor", "--no-save")
    assert code == 2 and "Traceback" not in err
    assert "did you mean `mop_floor`?" in err and "bundled:" in err and "vacuum" in err
    # paths still work, before names
    (empty / "mine.sweep").write_text("main = [@sum noise(persistence: 10), vacuum_dirt()]\n")
    code, out, err = run("cleansweep", "run", "--behavior", "mine.sweep", "--max-steps", "200", "--no-save", "--quiet")
    assert code == 0, err
    code, out, err = run("cleansweep", "check", "vacuum", "mine.sweep")
    assert code == 0 and "vacuum: ok" in out, err
    code, out, err = run("cleansweep", "show", "vacuum", "--dot")
    assert code == 0 and out.startswith("digraph"), err
    # the viewer's page is package data
    code, out, err = run("cleansweep", "view", "r0", "--export", "r0.html")
    assert code == 0, err
    page = (empty / "r0.html").read_text()
    assert "<canvas" in page and '"obstacles"' in page and "/*CLEANSWEEP_DATA*/" not in page
    # a bundled world by name
    code, out, err = run("cleansweep", "run", "--world", "dining_room", "--max-steps", "300", "--no-save", "--json")
    assert code == 0 and json.loads(out)["cleanable_cells"] > 100, err
    # the served viewer finds its page in the package too
    import re
    import signal
    import urllib.request

    p = subprocess.Popen([bin_ / "cleansweep", "view", "r0", "--no-open"], cwd=empty, env=run.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = p.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:\d+/", line)
        assert m, line + p.stderr.read()
        html = urllib.request.urlopen(m.group(0), timeout=30).read().decode()
        assert "<canvas" in html
    finally:
        p.send_signal(signal.SIGTERM)
        p.communicate(timeout=30)
    # an experiment of the user's naming a bundled behavior, and a bundled experiment by name
    (empty / "exp.toml").write_text('[experiment]\nseeds = 3\n[grid]\nbehavior = ["tuned", "mine.sweep"]\n')
    code, out, err = run("cleansweep", "sweep", "exp.toml", "--out", "sw", "--quiet")
    assert code == 0, err
    code, out, err = run("cleansweep", "sweep", "paper_gains", "--paths", "--out", "unused")
    assert code == 0 and "b1.gain" in out, err
    assert not (empty / "unused").exists()
    # commands that need an extra say which one
    code, out, err = run("cleansweep", "report", "sw")
    assert code == 1 and "pip install 'cleansweep[report]'" in err and "Traceback" not in err
    # the Python API
    code, out, err = run(
        "python",
        "-c",
        (
            "import cleansweep; r = cleansweep.run(seed=2, behavior='tuned', max_steps=5000); "
            "print(r.summary['coverage'] > 0.5, cleansweep.load_behavior('mop_floor').states())"
        ),
    )
    assert code == 0, err
    assert out.split()[0] == "True" and "mop" in out
    # the scalable paper room is package data and is the paper's room at 64 x 64
    code, out, err = run("cleansweep", "run", "--world", "paper_room", "--seed", "0", "--out", "pr", "--no-figure")
    assert code == 0, err
    assert hashlib.sha256((empty / "pr" / "trace.csv").read_bytes()).hexdigest() == GOLDEN_SEED0
    # a ROS map the user has: imported to a world file, run directly, and the written file is the same world
    pgm = bytearray(b"P5\n40 30\n255\n" + bytes([205]) * 1200)
    for j in range(3, 27):
        for i in range(3, 37):
            pgm[14 + j * 40 + i] = 0 if j in (3, 26) or i in (3, 36) or (i == 20 and j < 18) else 254
    (empty / "map.pgm").write_bytes(bytes(pgm))
    (empty / "map.yaml").write_text("image: map.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    code, out, err = run("cleansweep", "world", "import", "map.yaml", "--out", "map.toml")
    assert code == 0 and "map.toml:" in out, err
    a = run("cleansweep", "run", "--world", "map.yaml", "--seed", "4", "--max-steps", "2000", "--json", "--no-save")
    b = run("cleansweep", "run", "--world", "map.toml", "--seed", "4", "--max-steps", "2000", "--json", "--no-save")
    assert a[0] == b[0] == 0 and json.loads(a[1]) == json.loads(b[1]), a[2] + b[2]
    # a lived-in house: people, a dog, clutter, a battery; recorded and replayed
    code, out, err = run("cleansweep", "run", "--world", "flat_busy", "--behavior", "household", "--battery", "643", "--max-steps", "800", "--out", "busy")
    assert code == 0 and "actor contacts" in out, err
    assert {"actors.csv", "battery.csv", "figure.png"} <= {p.name for p in (empty / "busy").iterdir()}
    code, out, err = run("cleansweep", "verify", "busy")
    assert code == 0 and "people, pets and clutter" in out, err
    # nothing was written outside the folder's own outputs
    assert sorted(p.name for p in empty.iterdir()) == ["busy", "exp.toml", "map.pgm", "map.toml", "map.yaml", "mine.sweep", "pq", "pr", "r0", "r0.html", "sw"]


def test_installed_reproduce_and_report_with_the_report_extra(installed, wheel):
    run, empty, bin_ = installed
    code, out, err = run("cleansweep", "reproduce", "--seeds", "2", "--out", "rep/paper.md")
    assert code == 1 and "cleansweep[report]" in err
    code, out, err = run("python", "-m", "pip", "install", "--quiet", "--disable-pip-version-check", f"{wheel}[report]")
    assert code == 0, out + err
    code, out, err = run("cleansweep", "reproduce", "--seeds", "2", "--out", "rep/paper.md", "--quiet")
    assert code == 0, err
    report = (empty / "rep" / "paper.md").read_text()
    assert "7692" in report or "7,692" in report
    assert (empty / "rep" / "img").is_dir() and any((empty / "rep" / "img").glob("*.png"))
    (empty / "e2.toml").write_text('[experiment]\nseeds = 3\n[grid]\nbehavior = ["vacuum"]\nagents = [1, 2]\n')
    code, out, err = run("cleansweep", "sweep", "e2.toml", "--out", "sw2", "--quiet")
    assert code == 0, err
    code, out, err = run("cleansweep", "report", "sw2")
    assert code == 0 and (empty / "sw2" / "report.md").exists(), err


LEARN = """
import importlib.metadata, warnings
warnings.simplefilter("ignore")
import gymnasium
import cleansweep.gym
from gymnasium.utils.env_checker import check_env
from cleansweep.pettingzoo import parallel_env
from pettingzoo.test import parallel_api_test
eps = [e.value for e in importlib.metadata.entry_points(group="gymnasium.envs") if e.name == "cleansweep"]
env = gymnasium.make("cleansweep/Vacuum-v0", behavior="activation_vacuum", render_mode="rgb_array")
check_env(env.unwrapped)
env.reset(seed=0)
vec = gymnasium.make_vec("cleansweep/Vacuum-v0", num_envs=4, world="flat", action="gains")
obs, _ = vec.reset(seed=0)
obs, r, te, tr, _ = vec.step(vec.action_space.sample())
parallel_api_test(parallel_env(agents=2), num_cycles=50)
print(eps, env.render().shape, obs["dirt"].shape)
"""


def test_installed_learning_environments_with_the_learn_extra(installed, wheel):
    run, empty, bin_ = installed
    code, out, err = run("python", "-c", "import cleansweep.gym")
    assert code == 1 and "pip install 'cleansweep[learn]'" in err
    code, out, err = run("python", "-m", "pip", "install", "--quiet", "--disable-pip-version-check", f"{wheel}[learn]")
    assert code == 0, out + err
    code, out, err = run("python", "-c", LEARN)
    assert code == 0, err
    assert "['cleansweep.gym:register_envs'] (384, 384, 3) (4, 11, 11)" in out, out


def test_editors_and_mypy_see_the_installed_types(installed, tmp_path):
    run, empty, bin_ = installed
    mypy = Path(sys.executable).with_name("mypy")
    script = tmp_path / "user.py"
    script.write_text(
        "import cleansweep\n"
        "from cleansweep import _core\n"
        "r = cleansweep.run(seed=0, max_steps=10)\n"
        "ok: dict = r.summary\n"
        "bad: int = _core.suggest('noize', ['noise'])\n"
    )
    code, out, err = _sh([mypy, "--python-executable", bin_ / "python", "--no-incremental", script], cwd=tmp_path)
    # the one deliberate mistake is found, through the stub; nothing is "missing library stubs"
    assert "missing library stubs" not in out and "py.typed" not in out, out
    assert code == 1 and 'user.py:5: error: Incompatible types in assignment (expression has type "str | None"' in out, out + err
    assert out.count("error:") == 1, out


def test_the_stub_names_exactly_what_the_extension_has():
    import ast

    from cleansweep import _core

    tree = ast.parse((ROOT / "python/cleansweep/_core.pyi").read_text())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    stubbed |= {
        t.id
        for n in tree.body
        if isinstance(n, (ast.Assign, ast.AnnAssign))
        for t in ([n.target] if isinstance(n, ast.AnnAssign) else n.targets)
        if isinstance(t, ast.Name)
    }
    helpers = {"Condition", "RunArgs"}  # typing aids in the stub, not objects of the extension
    actual = {n for n in dir(_core) if not n.startswith("_")} | {"__version__"}
    assert stubbed - helpers == actual, (sorted(stubbed - helpers - actual), sorted(actual - stubbed))
