"""The ``cleansweep`` command line.

Every subcommand has ``--help``. Bad input gets one line on stderr saying what is wrong and exit
status 2; nothing already on disk is replaced without ``--force``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from cleansweep._core import CleansweepError

PROG = "cleansweep"


class UsageError(Exception):
    pass


def _fail(msg: str, code: int = 2) -> int:
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    return code


def _parse_set(items: list[str], flag: str = "--set") -> dict[str, float]:
    out: dict[str, float] = {}
    for item in items or []:
        name, eq, value = item.partition("=")
        if not eq or not name:
            raise UsageError(f"{flag} expects NAME=VALUE, got `{item}`")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise UsageError(f"{flag} {name}: `{value}` is not a number") from None
    return out


def _parse_starts(items: list[str] | None):
    if not items:
        return None
    out = []
    for item in items:
        try:
            x, y = (float(v) for v in item.split(","))
        except ValueError:
            raise UsageError(f"--start expects X,Y (two numbers), got `{item}`") from None
        out.append((x, y))
    return out


def _summary_table(summary: dict, out_dir: Path | None):
    from rich.console import Console
    from rich.table import Table

    lb = summary["lower_bound"]
    n = summary["agents"]
    # the paper's own figures: 7692 time units and 71% vacuuming for one agent, 1554 for three
    paper_time = {1: 7692, 3: 1554}.get(n)
    paper_vac = "71%" if n == 1 else ""
    t = Table(title=f"cleansweep run: seed {summary['seed']}, {n} agent{'s' if n != 1 else ''}", show_header=True)
    t.add_column("figure")
    t.add_column("value", justify="right")
    t.add_column(f"paper ({n} agent{'s' if n != 1 else ''})", justify="right")

    def tu(v):
        return "not reached" if v is None else f"{v:,}"

    t.add_row("time to clean", tu(summary["time_to_clean"]), f"{paper_time:,}" if paper_time else "")
    t.add_row("time in vacuum state", f"{summary['vacuum_fraction']:.1%}", paper_vac)
    ratio = summary["ratio_to_lower_bound"]
    t.add_row("time / lower bound", "-" if ratio is None else f"{ratio:.2f}x", f"{paper_time / lb:.2f}x" if paper_time else "")
    t.add_row("lower bound", f"{lb:,.0f}", "")
    for key, label in (("0.9", "90%"), ("0.95", "95%"), ("0.99", "99%"), ("1.0", "100%")):
        v = summary["milestones"][key]
        t.add_row(f"coverage {label} at", tu(v) + ("" if v is None else f"  ({v / lb:.2f}x LB)"), "")
    t.add_row("final coverage", f"{summary['coverage']:.2%}", "")
    for state, v in summary["time_by_state"].items():
        total = sum(summary["time_by_state"].values()) or 1
        t.add_row(f"  {state}", f"{v:,} ({v / total:.0%})", "")
    t.add_row("path length", f"{summary['path_length']:,.0f}", "")
    t.add_row("collisions", f"{summary['collisions']:,}", "")
    console = Console()
    console.print(t)
    if out_dir is not None:
        console.print(f"run directory: {out_dir}")
        if (out_dir / "figure.png").exists():
            console.print(f"figure:        {out_dir / 'figure.png'}")


def _behavior_for_run(a):
    """The behavior to run: --behavior FILE (once for everyone, or once per agent); else the built-in
    task when --preset/--set change it; else behaviors/vacuum.sweep (the built-in paper task's graph)."""
    from cleansweep.language import DEFAULT_BEHAVIOR, load_behavior

    if a.behavior:
        if a.set or a.preset != "paper":
            raise UsageError("--set and --preset change the built-in task; with --behavior FILE, edit the file instead")
        if len(a.behavior) not in (1, a.agents):
            raise UsageError(f"{len(a.behavior)} --behavior files for {a.agents} agents: give one for all, or one per agent")
        loaded = [load_behavior(f) for f in a.behavior]
        return loaded[0] if len(loaded) == 1 else loaded
    if a.set or a.preset != "paper":
        return None
    return load_behavior(DEFAULT_BEHAVIOR)


def cmd_run(a) -> int:
    from cleansweep.api import run

    params = _parse_set(a.set)
    out = Path(a.out) if a.out else Path("runs") / f"seed-{a.seed}"
    if out.exists() and not a.force and not a.no_save:
        return _fail(f"{out} already exists; pass --force to replace it, or choose another --out")
    behavior = _behavior_for_run(a)
    comm = _parse_set(a.comm, flag="--comm")
    starts = _parse_starts(a.start)
    if a.live:
        return _run_live(a, out, behavior, params, comm, starts)
    r = run(
        world=a.world, agents=a.agents, seed=a.seed, max_steps=a.max_steps, behavior=behavior, preset=a.preset,
        params=params, comm=comm, starts=starts, record_vectors=a.record_vectors,
    )
    if a.snapshot is not None and a.snapshot > r.summary["steps"]:
        raise UsageError(f"--snapshot {a.snapshot} is after the run's last time unit ({r.summary['steps']})")
    if not a.no_save:
        r.save(out, force=a.force, figure=not a.no_figure)
        if a.snapshot is not None:
            from cleansweep.figure import draw_run

            draw_run(r.world, r.trace, r.state_names, r.summary, out / f"figure-t{a.snapshot}.png", until=a.snapshot)
    if a.json:
        print(json.dumps(r.summary, indent=2))
    elif not a.quiet:
        _summary_table(r.summary, None if a.no_save else out)
    return 0


def _param_line(p: dict) -> str:
    kind = p["kind"]
    if isinstance(kind, dict):
        choices = kind["choice"]
        value = f"{choices[int(p['default'])]}  (one of {', '.join(choices)})"
    elif kind == "bool":
        value = "true" if p["default"] else "false"
    else:
        unit = f" {p['unit']}" if p["unit"] else ""
        value = f"{p['default']:g}{unit}  [{p['min']:g}, {p['max']:g}]" + ("  whole" if kind == "int" else "")
    return f"      {p['name']:<15} = {value:<34} {p['doc']}"


def schemas_text() -> str:
    """The registry as plain text (what `cleansweep schemas` prints)."""
    from cleansweep.registry import operators, schemas

    out = []
    for cls in ("perceptual", "motor"):
        out.append(f"{cls.upper()} SCHEMAS")
        for s in schemas():
            if s["class"] != cls:
                continue
            if s["output"]:
                io = f"percept: {s['output']}"
            elif s["inputs"]:
                io = "embeds: " + ", ".join(
                    (i["percept"] or "any perceptual schema") + ("" if i["required"] else " (optional)") for i in s["inputs"]
                )
            else:
                io = "embeds no perceptual schema"
            out.append(f"  {s['name']}  (paper: {s['paper_name']}; {io})")
            out.append(f"      {s['doc']}")
            out.extend(_param_line(p) for p in s["params"])
            out.append(f"      source: {s['source']}")
            out.append("")
    out.append("COORDINATION OPERATORS")
    for o in operators():
        out.append(f"  @{o['name']}  ({o['class']})")
        out.append(f"      {o['doc']}")
        out.append(f"      source: {o['source']}")
    return "\n".join(out) + "\n"


def schemas_markdown() -> str:
    """The registry as the reference page docs/schemas.md (`cleansweep schemas --markdown`)."""
    from cleansweep.registry import operators, schemas

    out = [
        "# Schema and operator reference",
        "",
        "Generated from the engine's registry by `cleansweep schemas --markdown > docs/schemas.md`; a test checks that",
        "this page matches the registry. Parameter names are what the builder (and the behavior language) accept.",
        "",
    ]
    for cls in ("perceptual", "motor"):
        out += [f"## {cls.capitalize()} schemas", ""]
        for s in schemas():
            if s["class"] != cls:
                continue
            out += [f"### `{s['name']}` ({s['paper_name']})", "", s["doc"], ""]
            if s["output"]:
                out.append(f"Percept: **{s['output']}**.")
            elif s["inputs"]:
                out.append(
                    "Embeds: "
                    + ", ".join(f"**{i['percept'] or 'any perceptual schema'}**" + ("" if i["required"] else " (optional)") for i in s["inputs"])
                    + "."
                )
            else:
                out.append("Embeds no perceptual schema.")
            out.append("")
            if s["params"]:
                out += ["| parameter | default | range | unit | meaning |", "|---|---|---|---|---|"]
                for p in s["params"]:
                    kind = p["kind"]
                    if isinstance(kind, dict):
                        default, rng = kind["choice"][int(p["default"])], " / ".join(kind["choice"])
                    elif kind == "bool":
                        default, rng = ("true" if p["default"] else "false"), "true / false"
                    else:
                        default, rng = f"{p['default']:g}", f"{p['min']:g} to {p['max']:g}" + (", whole" if kind == "int" else "")
                    out.append(f"| `{p['name']}` | {default} | {rng} | {p['unit']} | {p['doc']} |")
                out.append("")
            out += [f"Source: {s['source']}.", ""]
    out += ["## Coordination operators", "", "| operator | class | what it does | source |", "|---|---|---|---|"]
    for o in operators():
        out.append(f"| `@{o['name']}` | {o['class']} | {o['doc']} | {o['source']} |")
    return "\n".join(out) + "\n"


def _run_live(a, out, behavior, params, comm, starts) -> int:
    """`run --live`: compute in a Rust thread, stream to the page, then save the run directory as usual."""
    import threading
    import webbrowser

    from cleansweep import _core
    from cleansweep.api import Run, _check, _comm, _team
    from cleansweep.builder import _dotted
    from cleansweep.viewer.live import serve_live, stop
    from cleansweep.world_info import paper_world

    import signal

    def _stop(signum, frame):
        raise KeyboardInterrupt

    # Ctrl-C and a polite kill both end the serving (a shell that starts us in the background ignores
    # SIGINT for us; the live server must still stop when asked)
    signal.signal(signal.SIGINT, _stop)
    signal.signal(signal.SIGTERM, _stop)
    agents, seed, max_steps = _check(a.world, a.agents, a.seed, a.max_steps)
    one, team = _team(behavior, agents)
    live = _core.run_live(seed, agents, max_steps, one, a.preset, _dotted(params), team, starts, _comm(comm))
    srv, url, state = serve_live(live, paper_world(seed), seed, max_steps, port=a.port)
    print(f"live: {url} (Ctrl-C to stop)", flush=True)
    if not a.no_open:
        threading.Thread(target=webbrowser.open, args=(url,), daemon=True).start()
    try:
        r = Run(live.result())
        state["summary"] = r.summary
        if not a.no_save:
            r.save(out, force=a.force, figure=not a.no_figure)
            print(f"run directory: {out}", flush=True)
        print(f"finished at t = {r.summary['steps']}; still serving {url} (Ctrl-C to stop)", flush=True)
        threading.Event().wait()
    except KeyboardInterrupt:
        pass
    finally:
        stop(srv, state)
    # The run directory is written and the server stopped; do not wait on connection threads that a
    # browser may still hold open: leave now.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def cmd_schemas(a) -> int:
    from cleansweep.registry import operators, schemas

    if a.json:
        print(json.dumps({"schemas": schemas(), "operators": operators()}, indent=2))
    elif a.markdown:
        sys.stdout.write(schemas_markdown())
    else:
        sys.stdout.write(schemas_text())
    return 0


def cmd_params(a) -> int:
    from cleansweep.registry import task_parameters

    ps = task_parameters()
    if a.json:
        print(json.dumps(ps, indent=2))
        return 0
    from rich.console import Console
    from rich.table import Table

    t = Table(title="vacuuming task parameters (cleansweep run --set NAME=VALUE)")
    t.add_column("name")
    t.add_column("paper preset", justify="right")
    t.add_column("range")
    t.add_column("meaning")
    for p in ps:
        t.add_row(p["name"], f"{p['paper']:g}", f"[{p['min']:g}, {p['max']:g}]" + (" whole" if p["whole"] else ""), p["doc"])
    Console().print(t)
    return 0


def cmd_check(a) -> int:
    from cleansweep.language import read_text

    bad = 0
    for f in a.files:
        text = read_text(f)
        from cleansweep import _core

        behavior, recs, rendered, root = _core.compile_behavior(text, f)
        if a.json:
            print(json.dumps({"path": f, "ok": behavior is not None, "root": root, "diagnostics": json.loads(recs)}))
        elif behavior is None:
            sys.stderr.write(rendered)
        else:
            print(f"{f}: ok (runs `{root}`; states: {', '.join(behavior.states())})")
        if behavior is None:
            bad += 1
    return 1 if bad else 0


def cmd_show(a) -> int:
    from cleansweep.language import load_behavior

    b = load_behavior(a.file)
    sys.stdout.write(b.to_dot() if a.dot else b.tree())
    return 0


def cmd_fmt(a) -> int:
    import os
    import tempfile

    from cleansweep.language import format_behavior, read_text

    changed = 0
    for f in a.files:
        text = read_text(f)
        new = format_behavior(text, f)
        if a.stdout:
            sys.stdout.write(new)
            continue
        if new == text:
            continue
        changed += 1
        if a.check:
            print(f"{f}: would be reformatted")
            continue
        p = Path(f)
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", dir=p.parent or Path("."))
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(new)
            os.chmod(tmp, p.stat().st_mode & 0o777)
            os.replace(tmp, p)
        except OSError as e:
            Path(tmp).unlink(missing_ok=True)
            raise UsageError(f"cannot write {f}: {e.strerror}") from None
        print(f"{f}: reformatted")
    return 1 if (a.check and changed) else 0


def cmd_reproduce(a) -> int:
    from cleansweep.reproduce import reproduce

    t0 = __import__("time").time()
    out = reproduce(a.seeds, Path(a.out), Path(a.img_dir) if a.img_dir else None, force=a.force, threads=a.threads, progress=(lambda m: None) if a.quiet else print)
    print(f"wrote {out} in {__import__('time').time() - t0:.0f} s")
    return 0


def cmd_sweep(a) -> int:
    from cleansweep.sweep import load_experiment
    from cleansweep.sweep.runner import sweep

    exp = load_experiment(a.file)
    if a.paths:
        from cleansweep import _core

        for c in {c.behavior: c for c in exp.combos}.values():
            print(f"{c.behavior}:")
            for p in _core.override_paths(c.behavior_text):
                print(f"  {p}")
        return 0
    n = len(exp.jobs())
    if not a.quiet:
        print(f"{exp.name}: {len(exp.combos)} combinations x {len(exp.seeds)} seeds = {n} runs -> {a.out}")
    r = sweep(exp, Path(a.out), executor=a.executor, workers=a.workers, address=a.address, new=a.new, quiet=a.quiet)
    if not a.quiet:
        over = r["wall_seconds"] * r["workers"] - r["run_seconds"]
        share = over / max(r["wall_seconds"] * r["workers"], 1e-9)
        print(
            f"ran {r['ran']} runs ({r['skipped']} already done) in {r['wall_seconds']:.1f} s on {r['workers']} workers "
            f"({r['ran'] / max(r['wall_seconds'], 1e-9):.0f} runs/s; executor and database overhead {share:.1%} of the workers' time)"
        )
    return 0


def cmd_report(a) -> int:
    import numpy as np

    from cleansweep.sweep.report import compare, load_frame, markdown_table, plots, summarize

    df = load_frame(Path(a.dir))
    if df.empty:
        return _fail(f"{a.dir}: no finished runs yet")
    t = summarize(df)
    out = Path(a.dir)
    md = out / "report.md"
    csv = out / "report.csv"
    t.to_csv(csv, index=False)
    files = plots(df, t, out / "plots")
    lines = [f"# Sweep report: {a.dir}", "", f"{len(df)} runs in {len(t)} combinations.", "", markdown_table(t)]
    if len(t) > 1:
        base = int(t.combo.iloc[0])
        lines += ["", f"## Against combination {base}", "", "| combination | median | baseline median | Cliff's delta | Mann-Whitney p |", "|---|---|---|---|---|"]
        from cleansweep.sweep import StoreError as _SE

        for c in t.combo.iloc[1:]:
            try:
                r = compare(df, int(c), base)
            except _SE:
                lines.append(f"| {int(c)} | - | - | - | - (no finished runs) |")
                continue
            lines.append(f"| {int(c)} | {r['median_a']:,.0f} | {r['median_b']:,.0f} | {r['cliffs_delta']:+.2f} | {r['mann_whitney_p']:.3g} |")
    lines += ["", "## Plots", ""] + [f"![{f.stem}](plots/{f.name})" for f in files]
    md.write_text("\n".join(lines) + "\n")
    if a.compare:
        r = compare(df, a.compare[0], a.compare[1])
        print(f"combination {r['a']} vs {r['b']}: medians {r['median_a']:,.0f} vs {r['median_b']:,.0f}, Cliff's delta {r['cliffs_delta']:+.2f}, Mann-Whitney p = {r['mann_whitney_p']:.3g}")
    from rich.console import Console
    from rich.table import Table

    tab = Table(title=f"{a.dir}: {len(df)} runs")
    for col in t.columns:
        tab.add_column(str(col), justify="right")
    for _, r in t.iterrows():
        tab.add_row(*[("-" if isinstance(v, float) and np.isnan(v) else f"{v:.1%}" if c == "vacuum_share" else f"{v:,.0f}" if isinstance(v, float) and abs(v) >= 100 else f"{v:.3g}" if isinstance(v, float) else str(v)) for c, v in r.items()])
    Console(width=200).print(tab)
    print(f"wrote {md}, {csv} and {len(files)} plots in {out / 'plots'}")
    return 0


def cmd_view(a) -> int:
    from cleansweep.viewer import export_html, serve

    if a.export:
        out = export_html(Path(a.run_dir), Path(a.export), force=a.force)
        print(f"wrote {out} (one self-contained page; open it in any browser)")
        return 0
    serve(Path(a.run_dir), port=a.port, open_browser=not a.no_open)
    return 0


def cmd_verify(a) -> int:
    from cleansweep.verify import verify_run_dir

    rec, bad = verify_run_dir(Path(a.run_dir))
    if bad:
        for b in bad:
            print(f"{a.run_dir}: mismatch: {b}", file=sys.stderr)
        return 1
    print(
        f"{a.run_dir}: ok: coverage {rec['coverage']:.4f}, time to clean {rec['time_to_clean']}, milestones, "
        f"time by state, path length and {rec['agents'] * (rec['steps'] + 1)} positions without overlap "
        "agree with summary.json"
    )
    return 0


def cmd_figure(a) -> int:
    from cleansweep.figure import draw_run_dir

    out = Path(a.out) if a.out else None
    target = out or Path(a.run_dir) / "figure.png"
    if target.exists() and not a.force:
        return _fail(f"{target} already exists; pass --force to replace it, or choose another --out")
    print(draw_run_dir(Path(a.run_dir), out, until=a.until))
    return 0


def _nonneg_int(name):
    def conv(v: str) -> int:
        try:
            n = int(v)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a whole number, got `{v}`") from None
        if n < 0:
            raise argparse.ArgumentTypeError(f"{name} must not be negative, got {n}")
        return n

    return conv


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Behavior-based vacuuming robots after MacKenzie & Balch, 'Making a Clean Sweep' (1993).",
    )
    p.add_argument("--version", action="version", version=f"{PROG} 0.1.0")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    r = sub.add_parser("run", help="run the paper's vacuuming task and write a run directory", description=(
        "Run the paper's vacuuming task A_vt in the paper's room (64 x 64, 15%% obstacles, generated from the seed) "
        "and write world.json, trace.csv, summary.json and figure.png into the run directory."))
    r.add_argument("--seed", type=_nonneg_int("--seed"), default=0, help="the run's seed: the room and every random draw (default 0)")
    r.add_argument("--agents", type=_nonneg_int("--agents"), default=1, help="number of identical agents (default 1)")
    r.add_argument("--max-steps", type=_nonneg_int("--max-steps"), default=100_000, help="stop after this many time units (default 100000)")
    r.add_argument("--world", default="paper", help="the world (default: paper)")
    r.add_argument("--behavior", metavar="FILE", action="append", help="a behavior file to run (default: behaviors/vacuum.sweep, the paper's task); give it once for all agents or once per agent")
    r.add_argument("--comm", action="append", metavar="NAME=VALUE", help="the message medium: range=UNITS (default infinite), delay=TIME_UNITS (default 1), loss=PROBABILITY (default 0); repeatable")
    r.add_argument("--start", action="append", metavar="X,Y", help="an agent's start position (once per agent; default: drawn from the seed)")
    r.add_argument("--live", action="store_true", help="stream the run to the browser viewer while it is computed (a WebSocket on 127.0.0.1)")
    r.add_argument("--port", type=_nonneg_int("--port"), default=0, help="with --live: the port (default: a free one)")
    r.add_argument("--no-open", action="store_true", help="with --live: do not open a browser")
    r.add_argument("--record-vectors", action="store_true", help="also write vectors.csv: every motor schema's output at every time unit (for `cleansweep view`)")
    r.add_argument("--snapshot", type=_nonneg_int("--snapshot"), metavar="T", help="also draw figure-tT.png: the run up to time T (like the paper's Figure 5)")
    r.add_argument("--preset", default="paper", help="parameter preset of the task (default: paper)")
    r.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a task parameter (see `cleansweep params`); repeatable")
    r.add_argument("--out", help="run directory to write (default runs/seed-SEED)")
    r.add_argument("--force", action="store_true", help="replace the run directory if it exists")
    r.add_argument("--no-figure", action="store_true", help="do not draw figure.png")
    r.add_argument("--no-save", action="store_true", help="write nothing; only print the summary")
    r.add_argument("--json", action="store_true", help="print summary.json instead of the table")
    r.add_argument("--quiet", action="store_true", help="print nothing")
    r.set_defaults(func=cmd_run)

    s = sub.add_parser("schemas", help="list every schema and coordination operator", description="List the registry: every perceptual and motor schema with its parameters, and every coordination operator.")
    s.add_argument("--json", action="store_true", help="as JSON")
    s.add_argument("--markdown", action="store_true", help="as the reference page docs/schemas.md")
    s.set_defaults(func=cmd_schemas)

    pa = sub.add_parser("params", help="list the vacuuming task's parameters and the paper preset", description="List the named parameters of the vacuuming task, their ranges and the paper preset's values.")
    pa.add_argument("--json", action="store_true", help="as JSON")
    pa.set_defaults(func=cmd_params)

    c = sub.add_parser("check", help="check behavior files and report every problem", description=(
        "Parse and check behavior files. Exit 0 when every file is sound; otherwise print every problem, in the "
        "compiler style (code, message, file:line:column, the source line, a hint), and exit 1."))
    c.add_argument("files", nargs="+", metavar="FILE")
    c.add_argument("--json", action="store_true", help="one JSON record per file, with structured diagnostics")
    c.set_defaults(func=cmd_check)

    sh = sub.add_parser("show", help="print a behavior's assemblage as a tree or as Graphviz dot", description=(
        "Print the assemblage a behavior file compiles to, as an indented tree, or with --dot in Graphviz's dot "
        "language (`cleansweep show behaviors/vacuum.sweep --dot | dot -Tpng > fig3.png` draws the paper's Figure 3)."))
    sh.add_argument("file", metavar="FILE")
    sh.add_argument("--dot", action="store_true", help="Graphviz dot instead of a tree")
    sh.set_defaults(func=cmd_show)

    fm = sub.add_parser("fmt", help="rewrite behavior files in the canonical layout", description=(
        "Rewrite behavior files in the canonical layout (comments kept; formatting twice changes nothing). "
        "Files with syntax errors are left untouched."))
    fm.add_argument("files", nargs="+", metavar="FILE")
    fm.add_argument("--check", action="store_true", help="change nothing; exit 1 if a file is not in the canonical layout")
    fm.add_argument("--stdout", action="store_true", help="print the formatted text instead of rewriting")
    fm.set_defaults(func=cmd_fmt)

    sw = sub.add_parser("sweep", help="run every combination and seed of an experiment file into a results database", description=(
        "Run every combination and seed of an experiment (TOML; see experiments/) in parallel, writing each finished run "
        "into DIR/results.sqlite at once. Run it again to resume: only what is missing runs. A changed experiment is "
        "refused for that DIR unless --new."))
    sw.add_argument("file", help="the experiment file (TOML)")
    sw.add_argument("--out", required=True, metavar="DIR", help="the sweep's folder")
    sw.add_argument("--executor", choices=("embedded", "ray"), default="embedded", help="embedded (threads here; default) or ray")
    sw.add_argument("--address", help="an existing Ray cluster's address (with --executor ray; default: start a local one)")
    sw.add_argument("--workers", type=_nonneg_int("--workers"), default=0, help="parallel runs (default: every core)")
    sw.add_argument("--new", action="store_true", help="keep an older experiment's results aside and start anew")
    sw.add_argument("--paths", action="store_true", help="list the override paths of the experiment's behaviors and exit")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep)

    rpt = sub.add_parser("report", help="tables and plots of a sweep's results", description=(
        "Summarize a sweep: per combination the runs, completed runs, median and mean time to clean with 95% bootstrap "
        "confidence intervals, vacuum share, coverage milestones and the ratio to the lower bound; in the terminal, as "
        "DIR/report.md and DIR/report.csv, with plots in DIR/plots. Every combination is compared with the first "
        "(Cliff's delta, Mann-Whitney U)."))
    rpt.add_argument("dir", metavar="DIR")
    rpt.add_argument("--compare", nargs=2, type=int, metavar=("A", "B"), help="compare two combinations by index")
    rpt.set_defaults(func=cmd_report)

    rp = sub.add_parser("reproduce", help="re-run the paper's experiments over many seeds and write the report", description=(
        "Run one agent, three agents without communication and at each communication level (none, state, goal), and "
        "teams of 1, 2, 3, 4, 6 and 8 at each level, over --seeds rooms; write a Markdown report with tables beside the "
        "paper's figures, confidence intervals, significance tests and figures like the paper's 4, 5 and 6."))
    rp.add_argument("--seeds", type=_nonneg_int("--seeds"), default=30, help="rooms per experiment (default 30)")
    rp.add_argument("--out", default="docs/reproduction.md", help="the report (default docs/reproduction.md)")
    rp.add_argument("--img-dir", help="where the figures go (default: img/ beside the report)")
    rp.add_argument("--threads", type=_nonneg_int("--threads"), default=0, help="worker threads (default: every core)")
    rp.add_argument("--force", action="store_true", help="replace an existing report")
    rp.add_argument("--quiet", action="store_true", help="no progress lines")
    rp.set_defaults(func=cmd_reproduce)

    vw = sub.add_parser("view", help="watch a run in the browser", description=(
        "Serve a run directory on 127.0.0.1 and open it in the browser: the room, the dirt left, each agent's path "
        "(solid while vacuuming), its state, and with --record-vectors runs each motor schema's push; play, pause, "
        "scrub, step. --export writes one self-contained HTML file instead."))
    vw.add_argument("run_dir", metavar="RUN_DIR")
    vw.add_argument("--export", metavar="FILE.html", help="write a self-contained page instead of serving")
    vw.add_argument("--force", action="store_true", help="replace the --export file if it exists")
    vw.add_argument("--port", type=_nonneg_int("--port"), default=0, help="the port (default: a free one)")
    vw.add_argument("--no-open", action="store_true", help="do not open a browser")
    vw.set_defaults(func=cmd_view)

    v = sub.add_parser("verify", help="recompute a run directory's figures from world.json and trace.csv", description=(
        "Recompute coverage, time to clean, milestones, time by state and path length from world.json and trace.csv, "
        "check that no position overlaps anything and no step exceeds the maximum speed, and compare with summary.json. "
        "Exit 0 when all agree, 1 otherwise."))
    v.add_argument("run_dir", help="a run directory written by `cleansweep run`")
    v.set_defaults(func=cmd_verify)

    f = sub.add_parser("figure", help="redraw a run directory's figure", description="Draw a run directory like the paper's Figure 4 (or its state at time --until).")
    f.add_argument("run_dir")
    f.add_argument("--out", help="PNG file to write (default RUN_DIR/figure.png)")
    f.add_argument("--until", type=_nonneg_int("--until"), help="draw the path up to this time unit")
    f.add_argument("--force", action="store_true", help="replace the PNG if it exists")
    f.set_defaults(func=cmd_figure)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    a = parser.parse_args(argv)
    try:
        return a.func(a)
    except UsageError as e:
        return _fail(str(e))
    except CleansweepError as e:
        from cleansweep.language import BehaviorFileError

        if isinstance(e, BehaviorFileError):
            # the compiler-style report of every problem, then the one-line summary
            sys.stderr.write(e.rendered)
            n = len([d for d in e.diagnostics if d.severity == "error"])
            return _fail(f"the behavior has {n} error{'s' if n != 1 else ''}")
        return _fail(str(e))
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
