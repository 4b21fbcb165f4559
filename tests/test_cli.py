import json
import os

import pytest

import cleansweep
from cleansweep.records import RunDirError
from conftest import ROOT, assert_clean_error


def _subcommands(parser):
    import argparse

    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices


def test_every_command_has_help(run_cli):
    from cleansweep.cli import COMMANDS, build_parser

    names = _subcommands(build_parser())
    # every module in COMMANDS is a command, and every command comes from one module
    assert sorted(names) == sorted(m.NAME for m in COMMANDS)
    code, out, _ = run_cli("--help")
    assert code == 0
    for cmd, p in names.items():
        assert cmd in out, f"`cleansweep --help` does not list {cmd}"
        text = p.format_help()
        assert text.startswith("usage: cleansweep " + cmd), text
        assert p.description and len(p.description) > 40, f"{cmd} has no description"
        # every option says what it does
        for action in p._actions:
            if action.option_strings and action.dest != "help":
                assert action.help, f"cleansweep {cmd} {action.option_strings[0]} has no help"
    code, out, err = run_cli("report", "--help")
    assert code == 0 and out.startswith("usage: cleansweep report"), err


def test_run_end_to_end(run_cli, tmp_path):
    out = tmp_path / "demo"
    code, stdout, err = run_cli("run", "--seed", "0", "--out", out)
    assert code == 0, err
    assert "time to clean" in stdout and "7,692" in stdout and "coverage 99% at" in stdout
    assert str(out / "figure.png") in stdout.replace("\n", "")
    s = json.loads((out / "summary.json").read_text())
    assert s["seed"] == 0 and s["completed"]
    # by default the CLI runs behaviors/vacuum.sweep: the same trace as the built-in task
    import hashlib

    from test_rundir import GOLDEN_SEED0

    assert hashlib.sha256((out / "trace.csv").read_bytes()).hexdigest() == GOLDEN_SEED0
    code, stdout, err = run_cli("verify", out)
    assert code == 0 and "ok" in stdout, err
    # the same run again does not overwrite
    before = (out / "trace.csv").read_bytes()
    code, o, e = run_cli("run", "--seed", "3", "--out", out)
    assert_clean_error(code, o, e, "already exists", "--force")
    assert (out / "trace.csv").read_bytes() == before
    code, o, e = run_cli("run", "--seed", "3", "--out", out, "--force", "--max-steps", "100", "--quiet")
    assert code == 0 and o == ""
    assert json.loads((out / "summary.json").read_text())["seed"] == 3
    # a figure at a snapshot time, not over an existing file
    code, o, e = run_cli("figure", out, "--until", "50")
    assert_clean_error(code, o, e, "already exists")
    code, o, e = run_cli("figure", out, "--until", "50", "--out", tmp_path / "t50.png")
    assert code == 0 and (tmp_path / "t50.png").exists()


def test_json_output(run_cli):
    code, out, err = run_cli("run", "--seed", "4", "--max-steps", "200", "--no-save", "--json")
    assert code == 0, err
    s = json.loads(out)
    assert s["steps"] == 200 and s["seed"] == 4


@pytest.mark.parametrize(
    "args, needles",
    [
        (["run", "--seed", "-1"], ["--seed must not be negative"]),
        (["run", "--seed", "abc"], ["--seed must be a whole number"]),
        (["run", "--seed", str(2**64)], ["--seed must be in"]),
        (["run", "--max-steps", "0", "--no-save"], ["--max-steps must be in 1..="]),
        (["run", "--agents", "0", "--no-save"], ["--agents must be in 1..="]),
        (["run", "--set", "avoid.gian=2", "--no-save"], ["the override `avoid.gian` matches nothing", "did you mean `avoid.gain`?"]),
        (["run", "--set", "b1.gian=2", "--no-save"], ["the override `b1.gian` matches nothing", "did you mean `b1.gain`?"]),
        (["run", "--set", "avoid.gain=lots", "--no-save"], ["not a number"]),
        (["run", "--set", "avoid.gain", "--no-save"], ["NAME=VALUE"]),
        (["run", "--set", "dirt.range=-5", "--no-save"], ["dirt.range", "must be in"]),
        (["run", "--preset", "fast", "--no-save"], ["unknown preset `fast`"]),
        (["run", "--world", "house", "--no-save"], ["unknown world `house`"]),
        (["runn"], ["invalid choice"]),
        (["verify", "/nonexistent/run"], ["not a directory"]),
    ],
)
def test_bad_input_is_one_clear_line_and_exit_2(run_cli, args, needles):
    code, out, err = run_cli(*args)
    assert_clean_error(code, out, err, *needles)


def test_unwritable_output_folder(run_cli, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, out, err = run_cli("run", "--max-steps", "10", "--out", blocker / "run")
    assert_clean_error(code, out, err, "cannot write")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_verify_rejects_a_broken_run_directory(run_cli, tmp_path):
    code, out, err = run_cli("run", "--max-steps", "300", "--out", tmp_path / "r", "--no-figure", "--quiet")
    assert code == 0, err
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    s["path_length"] += 1.0
    (tmp_path / "r" / "summary.json").write_text(json.dumps(s))
    code, out, err = run_cli("verify", tmp_path / "r")
    assert code == 1 and "path_length" in err and "Traceback" not in err


def test_schemas_and_params_list_the_registry(run_cli):
    code, out, err = run_cli("schemas", "--json")
    assert code == 0, err
    reg = json.loads(out)
    assert len(reg["schemas"]) == 33 and len(reg["operators"]) == 5
    code, out, err = run_cli("schemas")
    assert code == 0
    for name in ("avoid_static_obstacle", "detect_dirt", "null_motor", "@fsa", "persistence"):
        assert name in out
    code, out, err = run_cli("params")
    assert code == 0 and "over_dirt.ahead" in out


def test_reference_docs_match_the_registry(run_cli):
    from conftest import ROOT

    code, out, err = run_cli("schemas", "--markdown")
    assert code == 0, err
    assert (ROOT / "docs" / "schemas.md").read_text() == out, "regenerate: cleansweep schemas --markdown > docs/schemas.md"


def test_force_replaces_a_run_directory_never_a_folder_of_the_users(run_cli, tmp_path):
    # `--force` is for runs: a folder holding anything a run does not write is left whole, before the run starts
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("precious")
    (mine / "figure.png").write_bytes(b"")
    code, o, e = run_cli("run", "--max-steps", "20", "--out", mine, "--force")
    assert_clean_error(code, o, e, "holds notes.txt, which no run writes: --force replaces only a run directory")
    assert sorted(p.name for p in mine.iterdir()) == ["figure.png", "notes.txt"]
    with pytest.raises(RunDirError, match="which no run writes"):
        cleansweep.run(max_steps=20).save(mine, force=True)
    # a run directory, with a snapshot's figure too, is replaced
    run = tmp_path / "run"
    assert run_cli("run", "--max-steps", "20", "--out", run, "--snapshot", "10", "--quiet")[0] == 0
    assert run_cli("run", "--max-steps", "30", "--out", run, "--force", "--quiet")[0] == 0
    # compare writes its report over a comparison's report, never over another file without --force
    readme = tmp_path / "README.md"
    readme.write_text("# my notes\n")
    code, o, e = run_cli("compare", "spiral", "--seeds", "2", "--max-steps", "50", "--out", tmp_path / "cmp", "--report", readme, "--quiet")
    assert_clean_error(code, o, e, "README.md already exists and is not a comparison's report")
    assert readme.read_text() == "# my notes\n"


def test_an_output_file_that_is_a_folder_is_refused(run_cli, tmp_path):
    # a folder given where a file goes is said to be one (world import raised IsADirectoryError; world show
    # and figure wrote FOLDER.png and printed FOLDER), --force or not
    folder = tmp_path / "pics"
    folder.mkdir()
    run = tmp_path / "run"
    assert run_cli("run", "--max-steps", "20", "--out", run, "--quiet", "--no-figure")[0] == 0
    for args in (
        ("world", "show", "flat", "--out", folder, "--force"),
        ("figure", run, "--out", folder, "--force"),
        ("world", "import", ROOT / "tests" / "data" / "nope.yaml", "--out", folder, "--force"),
    ):
        code, o, e = run_cli(*args)
        assert_clean_error(code, o, e, f"{folder} is a folder; give a file's name")
    assert list(folder.iterdir()) == []
    # a name without a suffix is written, and printed, as the PNG it becomes
    code, o, e = run_cli("world", "show", "flat", "--out", tmp_path / "flat")
    assert code == 0 and o.strip() == str(tmp_path / "flat.png") and (tmp_path / "flat.png").stat().st_size > 1000


# A robot that never vacuums: its run never ends before its steps do, however fast the machine.
WANDERER = "A = [@sum 1*noise(persistence: 10)]\n"


def _interrupt(p, started, what, sig=None):
    """Wait until `started()` says the engine is computing, send Ctrl-C (or `sig`), and wait for the exit (a
    deadline, not a sleep); returns (exit code, stderr)."""
    import signal
    import subprocess

    from conftest import wait_until

    assert wait_until(lambda: started() or p.poll() is not None, 120), f"{what} did not start"
    assert p.poll() is None, (what, p.communicate())
    p.send_signal(signal.SIGINT if sig is None else sig)
    try:
        _, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        raise AssertionError(f"{what}: still running 60 s after Ctrl-C") from None
    return p.returncode, err


def _cpu_seconds(pid: int) -> float:
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _popen(args, cwd):
    import signal
    import subprocess
    import sys

    # Ctrl-C as a terminal sends it: a shell that starts us in the background may ignore SIGINT
    return subprocess.Popen(
        [sys.executable, *map(str, args)],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def test_ctrl_c_stops_a_long_run_at_once_and_leaves_nothing_behind(tmp_path):
    """Ctrl-C reached Python only when the engine's run returned (70 s here, hours for a big team); now the
    run asks for it every few hundredths of a second: the command says `interrupted`, exits 130 and
    removes the unfinished run directory; in Python, `run` and `run_batch` raise KeyboardInterrupt; a sweep
    stops its pool's runs too."""
    (tmp_path / "wander.sweep").write_text(WANDERER)
    p = _popen(["-m", "cleansweep", "run", "--behavior", "wander.sweep", "--max-steps", "100000000", "--out", "runs/long"], tmp_path)
    streaming = lambda: any(f.stat().st_size > 0 for f in tmp_path.glob("runs/.long.partial-*/trace.csv"))
    code, err = _interrupt(p, streaming, "cleansweep run")
    assert code == 130 and "interrupted" in err and "Traceback" not in err, (code, err)
    assert not (tmp_path / "runs" / "long").exists() and not list((tmp_path / "runs").glob(".long*"))
    # a polite kill (a batch scheduler's time limit) stops it the same way
    import signal

    p = _popen(["-m", "cleansweep", "run", "--behavior", "wander.sweep", "--max-steps", "100000000", "--out", "runs/long"], tmp_path)
    code, err = _interrupt(p, streaming, "cleansweep run", signal.SIGTERM)
    assert code == 143 and "terminated" in err and "Traceback" not in err, (code, err)
    assert not (tmp_path / "runs" / "long").exists() and not list((tmp_path / "runs").glob(".long*"))
    for call in (
        "cleansweep.run(behavior='wander.sweep', max_steps=100_000_000)",
        "cleansweep.run_batch([0, 1, 2, 3], behavior='wander.sweep', max_steps=100_000_000)",
    ):
        script = f"import cleansweep, sys\nprint('go', flush=True)\ntry:\n    {call}\nexcept KeyboardInterrupt:\n    sys.exit(7)\n"
        p = _popen(["-c", script], tmp_path)
        assert p.stdout.readline() == "go\n"
        base = _cpu_seconds(p.pid)
        # computing: a second of CPU time spent after the call began
        code, err = _interrupt(p, lambda p=p, base=base: _cpu_seconds(p.pid) > base + 1.0, call)
        assert code == 7, (call, code, err)
    # a live run computes on a thread of its own, while this one serves the page and waits
    p = _popen(["-m", "cleansweep", "run", "--live", "--no-open", "--behavior", "wander.sweep", "--max-steps", "100000000", "--out", "live"], tmp_path)
    assert p.stdout.readline().startswith("live: http://127.0.0.1:")
    base = _cpu_seconds(p.pid)
    code, err = _interrupt(p, lambda: _cpu_seconds(p.pid) > base + 1.0, "cleansweep run --live")
    assert code == 130 and "interrupted" in err and "Traceback" not in err, (code, err)
    assert not (tmp_path / "live").exists()
    # a sweep's runs are on a pool's threads, which the signal does not reach: they are stopped too
    (tmp_path / "long.toml").write_text('[experiment]\nname = "long"\nseeds = 4\nmax_steps = 100000000\n\n[grid]\nbehavior = ["wander.sweep"]\n')
    p = _popen(["-m", "cleansweep", "sweep", "long.toml", "--out", "sw"], tmp_path)
    assert "4 runs" in p.stdout.readline()
    base = _cpu_seconds(p.pid)
    code, err = _interrupt(p, lambda: _cpu_seconds(p.pid) > base + 1.0, "cleansweep sweep")
    assert code == 130 and "interrupted" in err and "Traceback" not in err, (code, err)


def test_ctrl_c_stops_a_run_still_preparing_a_big_world(tmp_path):
    """Preparing a 4096 x 4096 room (its cleanable cells) takes seconds and asks no question: Ctrl-C then
    used to wait for the preparation's end. Now the command returns within about a second of it, says
    `interrupted`, exits 130 and leaves nothing behind, while the preparation is let go."""
    import time

    (tmp_path / "big.toml").write_text("format = 1\nwidth = 4096\nheight = 4096\n")
    p = _popen(["-m", "cleansweep", "run", "--world", "big.toml", "--max-steps", "10", "--trace", "none", "--out", "runs/big"], tmp_path)
    # two seconds of CPU time: Python's start takes well under one, so the engine is preparing (about 9 s of
    # CPU time here)
    signalled: list[float] = []
    code, err = _interrupt(p, lambda: _cpu_seconds(p.pid) > 2.0 and not signalled.append(time.monotonic()), "cleansweep run (preparing)")
    waited = time.monotonic() - signalled[-1]
    assert code == 130 and "interrupted" in err and "Traceback" not in err, (code, err)
    # (a generous bound: the call waits at most a second for its run to stop)
    assert waited < 5, f"{waited:.1f} s from Ctrl-C to the exit"
    assert not (tmp_path / "runs" / "big").exists() and not list((tmp_path / "runs").glob(".big*"))
