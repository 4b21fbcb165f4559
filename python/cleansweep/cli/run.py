"""`cleansweep run`: one run of a behavior in a world, written as a run directory."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from cleansweep import ConfigError
from cleansweep.cli.common import PROG, UsageError, as_flags, fail, nonneg_int, parse_set, parse_starts, port_number, world_arg

NAME = "run"


def add_parser(sub) -> None:
    r = sub.add_parser(
        "run",
        help="run the paper's vacuuming task and write a run directory",
        description=(
            "Run the paper's vacuuming task A_vt in the paper's room (64 x 64, 15% obstacles, generated from the seed) "
            "and write world.json, trace.csv (or trace.parquet: --trace), summary.json and figure.png into the run directory."
        ),
    )
    r.add_argument("--seed", type=nonneg_int("--seed"), default=0, help="the run's seed: the room and every random draw (default 0)")
    r.add_argument("--agents", type=nonneg_int("--agents"), default=1, help="number of identical agents (default 1)")
    r.add_argument("--max-steps", type=nonneg_int("--max-steps"), default=100_000, help="stop after this many time units (default 100000)")
    r.add_argument(
        "--world",
        default="paper",
        metavar="paper|FILE",
        help="the world: `paper` (the paper's room, from the seed; default) or a world file (TOML, docs/worlds.md)",
    )
    r.add_argument(
        "--behavior",
        metavar="NAME|FILE",
        action="append",
        help=(
            "a bundled behavior by name (see `cleansweep behaviors`) or a behavior file (default: vacuum, the paper's task); "
            "give it once for all agents or once per agent"
        ),
    )
    r.add_argument(
        "--comm",
        action="append",
        metavar="NAME=VALUE",
        help="the message medium: range=UNITS (default infinite), delay=TIME_UNITS (default 1), loss=PROBABILITY (default 0); repeatable",
    )
    r.add_argument("--start", action="append", metavar="X,Y", help="an agent's start position (once per agent; default: drawn from the seed)")
    r.add_argument(
        "--threads",
        type=nonneg_int("--threads"),
        default=0,
        metavar="N",
        help=(
            "threads that share out each time unit of the run, for a team of 150 or more with 1,000 square units "
            "of room each, or of 1,000 or more (default 0: every core); the run is the same bytes on any number"
        ),
    )
    r.add_argument("--live", action="store_true", help="stream the run to the browser viewer while it is computed (a WebSocket on 127.0.0.1)")
    r.add_argument("--port", type=port_number("--port"), default=0, help="with --live: the port (default: a free one)")
    r.add_argument("--no-open", action="store_true", help="with --live: do not open a browser")
    r.add_argument(
        "--battery",
        type=float,
        metavar="T",
        help=(
            "give the robots batteries of T time units of running (the vacuum on costs 1.5 per time unit, driving 1; "
            "charging at the world's [dock] adds 2%% of a full charge per time unit); a robot that runs out stops"
        ),
    )
    r.add_argument(
        "--record-vectors", action="store_true", help="also write vectors.csv: every motor schema's output at every time unit (for `cleansweep view`)"
    )
    r.add_argument("--snapshot", type=nonneg_int("--snapshot"), metavar="T", help="also draw figure-tT.png: the run up to time T (like the paper's Figure 5)")
    r.add_argument("--preset", default="paper", help="parameter preset of the task (default: paper)")
    r.add_argument(
        "--set",
        action="append",
        metavar="PATH=VALUE",
        help=(
            "override a parameter of the behavior by its path (b1.gain, A_f.b2.gain: `cleansweep show BEHAVIOR --paths`) or, "
            "for the paper's task, by its name (avoid.gain: `cleansweep params`); repeatable"
        ),
    )
    r.add_argument("--out", help="run directory to write (default runs/seed-SEED)")
    r.add_argument("--force", action="store_true", help="replace the run directory if it exists")
    r.add_argument(
        "--trace",
        choices=("csv", "parquet", "none"),
        default="csv",
        help=(
            "the trace file: trace.csv (default), trace.parquet (the same columns, compressed and streamed in row "
            "groups: for large teams and long runs) or none (no trace and no figure)"
        ),
    )
    r.add_argument("--no-figure", action="store_true", help="do not draw figure.png")
    r.add_argument("--no-save", action="store_true", help="write nothing; only print the summary")
    r.add_argument("--json", action="store_true", help="print summary.json instead of the table")
    r.add_argument("--quiet", action="store_true", help="print nothing")
    r.set_defaults(func=main)


def _behavior_for_run(a: argparse.Namespace, params: dict[str, float]):
    """The behavior to run: --behavior (once for everyone, or once per agent) with --set's overrides;
    else the bundled `vacuum` (behaviors/vacuum.sweep, the paper's task) with them. None: the built-in
    task with a --preset or `fsa.lost_goal`, which only the built-in task has."""
    from cleansweep.bundled import DEFAULT_BEHAVIOR_NAME
    from cleansweep.language import load_behavior

    if a.behavior:
        if a.preset != "paper":
            raise UsageError("--preset chooses the built-in task's values; with --behavior, use --set PATH=VALUE or edit the file")
        if len(a.behavior) not in (1, a.agents):
            raise UsageError(f"{len(a.behavior)} --behavior files for {a.agents} agents: give one for all, or one per agent")
        loaded = [load_behavior(f, params) for f in a.behavior]
        return loaded[0] if len(loaded) == 1 else loaded
    from cleansweep.registry import task_parameters

    if a.world != "paper" and a.preset == "paper":
        return None  # a world file: the API's default for it (the paper's task with the planner), with --set
    if a.preset != "paper" or set(params) <= {p["name"] for p in task_parameters()}:
        return None if params or a.preset != "paper" else load_behavior(DEFAULT_BEHAVIOR_NAME)
    return load_behavior(DEFAULT_BEHAVIOR_NAME, params)


def main(a: argparse.Namespace) -> int:
    params = parse_set(a.set)
    if a.trace == "none" and a.snapshot is not None:
        raise UsageError("--snapshot draws the trace up to a time: it needs --trace csv or parquet, not none")
    out = Path(a.out) if a.out else Path("runs") / f"seed-{a.seed}"
    if out.exists() and not a.force and not a.no_save:
        return fail(f"{out} already exists; pass --force to replace it, or choose another --out")
    if a.force and not a.no_save:
        from cleansweep.rundir import check_replaceable

        check_replaceable(out)  # before the run, not after it
    behavior = _behavior_for_run(a, params)
    if behavior is not None:
        params = {}  # applied to the behavior's text already
    comm = parse_set(a.comm, flag="--comm")
    starts = parse_starts(a.start)
    try:
        if a.live:
            return _run_live(a, out, behavior, params, comm, starts)
        return _run(a, out, behavior, params, comm, starts)
    except ConfigError as e:
        raise as_flags(e) from None


def _run(a: argparse.Namespace, out: Path, behavior, params: dict, comm: dict, starts) -> int:
    """The run of `main`, written to `out` (or not saved), and its report."""
    from cleansweep import _core
    from cleansweep.api import Run, run_args, run_into_dir

    args = run_args(
        world_arg(a.world),
        a.agents,
        a.seed,
        a.max_steps,
        behavior,
        a.preset,
        params,
        starts,
        comm,
        record_trace=not a.no_save,
        record_vectors=a.record_vectors,
        battery=a.battery,
        threads=a.threads,
    )
    if a.no_save:
        r = Run(_core.run({**args, "record_trace": False}))
    else:
        # straight into the run directory: the engine streams trace.csv as it goes
        r = run_into_dir(args, out, force=a.force, figure=not a.no_figure, trace=a.trace)
    if a.snapshot is not None and a.snapshot > r.summary["steps"]:
        raise UsageError(_snapshot_too_late(a, r, None if a.no_save else out))
    if not a.no_save and a.snapshot is not None:
        from cleansweep.figure import draw_run_dir

        draw_run_dir(out, out / f"figure-t{a.snapshot}.png", until=a.snapshot)
    if a.json:
        print(json.dumps(r.summary, indent=2))
    elif not a.quiet:
        summary_table(r.summary, None if a.no_save else out, r.world)
    if a.battery is not None and r.world.get("dock") is None and not a.quiet:
        print(f"{PROG}: note: this world has no [dock], so the robots could not recharge", file=sys.stderr)
    return 0


def summary_table(summary: dict, out_dir: Path | None, world: dict | None = None) -> None:
    """The run's figures beside the paper's, in the terminal; with the world, in metres and minutes too."""
    from rich.console import Console
    from rich.table import Table

    from cleansweep.units import area, distance, duration, scale

    world = world or {}
    lb = summary["lower_bound"]
    n = summary["agents"]
    # the paper's own figures (its room): 7692 time units and 71% vacuuming for one agent, 1554 for three
    paper_room = not world.get("walls") and not world.get("polygons") and world.get("width", 64) == 64 == world.get("height", 64)
    paper_time = {1: 7692, 3: 1554}.get(n) if paper_room else None
    paper_vac = "71%" if n == 1 and paper_room else ""
    t = Table(title=f"cleansweep run: seed {summary['seed']}, {n} agent{'s' if n != 1 else ''}", show_header=True)
    t.add_column("figure")
    t.add_column("value", justify="right")
    t.add_column("in metres and minutes", justify="right")
    if paper_room:
        t.add_column(f"paper ({n} agent{'s' if n != 1 else ''})", justify="right")
    add_row = t.add_row

    def row(*cells: str) -> None:
        add_row(*(cells if paper_room else cells[:3]))

    def tu(v: int | None) -> str:
        return "not reached" if v is None else f"{v:,}"

    def real(v: float | None) -> str:
        return "" if v is None else duration(v, world)

    ttc = summary["time_to_clean"]
    row("time to clean", tu(ttc), real(ttc), f"{paper_time:,}" if paper_time else "")
    row("time with the vacuum on", f"{summary['vacuum_fraction']:.1%}", "", paper_vac)
    ratio = summary["ratio_to_lower_bound"]
    row("time / lower bound", "-" if ratio is None else f"{ratio:.2f}x", "", f"{paper_time / lb:.2f}x" if paper_time else "")
    row("lower bound", f"{lb:,.0f}", real(lb), "")
    row("cleanable cells", f"{summary['cleanable_cells']:,}", area(summary["cleanable_cells"], world), "")
    for key, label in (("0.9", "90%"), ("0.95", "95%"), ("0.99", "99%"), ("1.0", "100%")):
        v = summary["milestones"][key]
        row(f"coverage {label} at", tu(v) + ("" if v is None else f"  ({v / lb:.2f}x LB)"), real(v), "")
    row("final coverage", f"{summary['coverage']:.2%}", "", "")
    if summary.get("occluded_at_end") is not None:
        row("under clutter at the end", f"{summary['occluded_at_end']:,} cells", area(summary["occluded_at_end"], world), "")
    total = sum(summary["time_by_state"].values()) or 1
    for state, v in summary["time_by_state"].items():
        row(f"  {state}", f"{v:,} ({v / total:.0%})", "", "")
    row("path length", f"{summary['path_length']:,.0f}", distance(summary["path_length"], world), "")
    row("collisions", f"{summary['collisions']:,}", "", "")
    imp = summary.get("impacts")
    if imp:
        fragile = f", {imp['fragile_count']:,} fragile (energy {imp['fragile_energy']:.1f})" if imp["fragile_count"] else ""
        row("impacts", f"{imp['count']:,}{fragile}", f"top {imp['max_speed'] * scale(world)[0] / scale(world)[1]:.2f} m/s" if imp["count"] else "", "")
    bat = summary.get("battery")
    if bat:
        row(
            "battery",
            f"{bat['charges']:,} charges, {bat['time_charging']:,} charging" + (", ran out" if bat["ran_out"] else ""),
            real(bat["time_charging"]) if bat["time_charging"] else "",
            "",
        )
    act = summary.get("actors")
    if act:
        mpu = scale(world)[0]
        least = act["min_clearance"]
        row("actor contacts", f"{act['contacts']:,}", "" if least is None else f"closest {least * mpu:.2f} m", "")
        row("  time in their personal space", f"{act['time_personal']:,} ({act['time_intimate']:,} intimate)", real(act["time_personal"]), "")
    for name, reg in (summary.get("regions") or {}).items():
        share = reg["clean_cells"] / reg["cleanable_cells"] if reg["cleanable_cells"] else 1.0
        done = f", clean at {reg['time_to_clean']:,}" if reg["time_to_clean"] is not None else ""
        row(f"  {name} ({reg['kind']})", f"{share:.0%}{done}", real(reg["time_to_clean"]), "")
    console = Console()
    console.print(t)
    if out_dir is not None:
        console.print(f"run directory: {out_dir}")
        if (out_dir / "figure.png").exists():
            console.print(f"figure:        {out_dir / 'figure.png'}")


def _snapshot_too_late(a, r, written: Path | None) -> str:
    """What to say of a --snapshot after the run's last time unit (`written`: the run directory, when one is)."""
    kept = "" if written is None else f"; {written} is written, without figure-t{a.snapshot}.png"
    return f"--snapshot {a.snapshot} is after the run's last time unit ({r.summary['steps']}){kept}"


def _snapshot_and_figure(a, r, tmp: Path, out: Path) -> None:
    """A live run's figures, drawn into its directory before it is put in place (`tmp`): figure.png, and
    --snapshot's figure-tT.png (a snapshot after the run's end is told of, and the run kept)."""
    from cleansweep.figure import draw_run_dir

    if a.trace == "none":
        return
    if not a.no_figure:
        draw_run_dir(tmp)
    if a.snapshot is not None:
        if a.snapshot > r.summary["steps"]:
            print(f"cleansweep: {_snapshot_too_late(a, r, out)}", file=sys.stderr, flush=True)
        else:
            draw_run_dir(tmp, tmp / f"figure-t{a.snapshot}.png", until=a.snapshot)


def _run_live(a, out, behavior, params, comm, starts) -> int:
    """`run --live`: compute in a Rust thread, stream to the page, and write the run directory as it goes (the trace
    streamed to its file, as a run without --live writes it)."""
    import contextlib
    import signal
    import threading
    import webbrowser

    from cleansweep.cli.common import require

    require("run --live", "viewer", "websockets")
    from cleansweep import _core
    from cleansweep.api import TRACE_FILE_OF, Run, run_args
    from cleansweep.rundir import atomic_dir
    from cleansweep.viewer.live import serve_live, stop
    from cleansweep.world_info import world_of

    def _stop(signum, frame):
        raise KeyboardInterrupt

    # Ctrl-C and a polite kill both end the serving (a shell that starts us in the background ignores
    # SIGINT for us; the live server must still stop when asked)
    signal.signal(signal.SIGINT, _stop)
    signal.signal(signal.SIGTERM, _stop)
    args = run_args(
        world_arg(a.world), a.agents, a.seed, a.max_steps, behavior, a.preset, params, starts, comm, record_trace=False, battery=a.battery, threads=a.threads
    )
    trace_name = TRACE_FILE_OF[a.trace]
    finished, server = False, None
    try:
        # the run directory is written into a hidden folder as the run goes, and put in place at its end (a
        # stopped run leaves nothing)
        with contextlib.nullcontext(None) if a.no_save else atomic_dir(out, a.force) as tmp:
            live = _core.run_live(args, dir=None if tmp is None else str(tmp), trace=a.trace)
            try:
                srv, url, state = server = serve_live(live, world_of(args), args["seed"], args["max_steps"], port=a.port)
            except BaseException:
                live.stop()  # no one will watch it (the port is taken, say): end it before its folder goes
                raise
            print(f"live: {url} (Ctrl-C to stop)", flush=True)
            if not a.no_open:
                threading.Thread(target=webbrowser.open, args=(url,), daemon=True).start()
            r = Run(live.result(), trace_file=None if tmp is None or trace_name is None else out / trace_name)
            state["summary"] = r.summary
            if tmp is not None:
                _snapshot_and_figure(a, r, tmp, out)
        if not a.no_save:
            print(f"run directory: {out}", flush=True)
        finished = True
        print(f"finished at t = {r.summary['steps']}; still serving {url} (Ctrl-C to stop)", flush=True)
        threading.Event().wait()
    except KeyboardInterrupt:
        pass
    finally:
        if server is not None:
            stop(server[0], server[2])
    # The server is stopped (and the run directory written, if the run got to its end); do not wait on
    # connection threads that a browser may still hold open: leave now.
    if not finished:
        # stopped before the run's end: nothing was saved
        print("cleansweep: interrupted", file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0 if finished else 130)
