"""The browser viewer: `cleansweep view RUN_DIR` serves a run on 127.0.0.1, `--export FILE.html` writes one
self-contained page. The viewer only reads run directories (the simulation never imports it).

The page is plain HTML, canvas 2D and JavaScript, with no libraries and no network access: the room and the
obstacles are drawn once into an off-screen layer, the path incrementally into another, and each frame
composes them with the dirt left (from each cell's clean time, recomputed from the trace), the agents, their
states and, for runs recorded with `--record-vectors`, each motor schema's push.
"""

from __future__ import annotations

import csv
import json
import sys
import threading
import webbrowser
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np

from cleansweep._core import CleansweepError
from cleansweep.records import RunDirError, load_actors, load_battery, load_cleaning, load_run_dir


def page_template() -> str:
    """The viewer's page (package data: the same file in a checkout and in an installed wheel)."""
    from importlib.resources import files

    return (files("cleansweep.viewer") / "page.html").read_text(encoding="utf-8")


PART_ROWS = 100_000


def _round(a, k=4):
    return [round(float(v), k) for v in a]


def load_vectors(d: Path):
    p = d / "vectors.csv"
    if not p.exists():
        return None, None
    labels: list[str] = []
    cols: dict[str, list] = {"t": [], "agent": [], "schema": [], "vx": [], "vy": []}
    with p.open(newline="") as f:
        r = csv.reader(f)
        head = next(r, None)
        if head != ["t", "agent", "schema", "vx", "vy"]:
            raise RunDirError(f"{p}:1: expected the header t,agent,schema,vx,vy")
        for ln, row in enumerate(r, start=2):
            try:
                t, a, name, vx, vy = int(row[0]), int(row[1]), row[2], float(row[3]), float(row[4])
            except (ValueError, IndexError):
                raise RunDirError(f"{p}:{ln}: malformed row {','.join(row)!r}") from None
            if name not in labels:
                labels.append(name)
            for k, v in zip(cols, (t, a, labels.index(name), round(vx, 4), round(vy, 4))):
                cols[k].append(v)
    return cols, labels


def view_world(world: dict) -> dict:
    """What the page draws of a world.json: size, solids, regions and scale."""
    return {k: world.get(k, []) for k in ("width", "height", "obstacles", "walls", "polygons", "regions")} | {
        k: world[k] for k in ("metres_per_unit", "seconds_per_time_unit", "dock") if k in world
    }


#: Trace rows above which a page is too big for a browser to open comfortably: a run of 10,000 robots over
#: 1,000 time units (10 million rows) makes a page of 384 MB.
LARGE_ROWS = 2_000_000


def frame_times(steps: int, every: int) -> np.ndarray:
    """The time units a page shows with ``every``: 0, every, 2 every, ... and the run's last time unit."""
    times = np.arange(0, steps + 1, every, dtype=np.int64)
    return times if times[-1] == steps else np.append(times, steps)


def _frames_of(times: np.ndarray, t) -> np.ndarray:
    """The first frame (index into ``times``) whose time unit is ``t`` or later: where something that happens at
    ``t`` is first seen (``len(times)`` for times past the run)."""
    return np.searchsorted(times, np.asarray(t, dtype=np.int64), side="left")


def build_data(run_dir: Path, every: int = 1) -> dict:
    """Everything the page needs, from the run directory's files (errors name the file and line). With ``every`` N,
    the page's frames are every N-th time unit and the last (see `frame_times`): the robots, people and pets where
    they were then, and each cell's and clutter piece's time as the first frame that shows it."""
    if every < 1:
        raise ValueError(f"every must be at least 1, got {every}")
    rd = load_run_dir(Path(run_dir))
    cleaning = load_cleaning(Path(run_dir))
    tr = rd.trace
    steps = int(tr.t.max()) if len(tr) else 0
    times = frame_times(steps, every)
    keep = np.isin(tr.t, times) if every > 1 else np.ones(len(tr), dtype=bool)
    rows = int(np.count_nonzero(keep))
    if rows > LARGE_ROWS:
        agents = len(rd.world["start"])
        hint = -(-rows // LARGE_ROWS) * every
        shown = "" if every == 1 else f" at --every {every}"
        print(
            f"warning: {run_dir} has {rows:,} trace rows{shown} ({agents:,} agents x {len(times):,} time units), "
            f"a page of about {rows * 38 // 10**6:,} MB that a browser may take minutes to open or run out of memory on; "
            f"--every {hint} (one time unit in {hint}) makes it about {rows * every // hint * 38 // 10**6:,} MB, and "
            f"`cleansweep figure {run_dir}` draws the run as a picture",
            file=sys.stderr,
            flush=True,
        )
    total = max(sum(1 for c in cleaning["clean_time"] if c != -1), 1)
    vectors, labels = load_vectors(Path(run_dir))
    frame = _frames_of(times, tr.t[keep])
    nframes = len(times) - 1
    # -1: not cleanable; nframes + 1: never cleaned
    clean = np.array([-1 if c == -1 else steps + 1 if c is None else c for c in cleaning["clean_time"]], dtype=np.int64)
    clean_frame = np.where(clean < 0, -1, np.where(clean > steps, nframes + 1, _frames_of(times, clean)))
    counts = np.asarray(cleaning["clean_counts"], dtype=np.float64)
    data = {
        "world": view_world(rd.world),
        "agents": len(rd.world["start"]),
        "steps": nframes,
        "every": every,
        "time_units": steps,
        "states": rd.state_names,
        "summary": rd.summary,
        "clean_time": clean_frame.tolist(),
        "coverage": [round(c / total, 5) for c in counts[times].tolist()],
        "trace": {
            "t": frame.tolist(),
            "agent": tr.agent[keep].tolist(),
            "x": _round(tr.x[keep]),
            "y": _round(tr.y[keep]),
            "heading": _round(tr.heading[keep]),
            "state": tr.state[keep].tolist(),
            "vacuum": tr.vacuum[keep].astype(int).tolist(),
        },
    }
    if vectors is not None:
        if every > 1:
            vt = np.asarray(vectors["t"], dtype=np.int64)
            vk = np.isin(vt, times)
            vectors = {k: np.asarray(v)[vk].tolist() for k, v in vectors.items()}
            vectors["t"] = _frames_of(times, vt[vk]).tolist()
        data["vectors"], data["vector_labels"] = vectors, labels
    # the household: people and pets (actors.csv), the clutter with its times, each robot's battery
    track = load_actors(Path(run_dir), rd.world)
    if track is not None:
        track = track[times]
        data["actors"] = {"list": rd.world["actors"], "x": _round(track[..., 0].ravel()), "y": _round(track[..., 1].ravel())}
    clutter = rd.world.get("clutter", [])
    if every > 1:
        clutter = [
            c | {"appear": int(_frames_of(times, c["appear"])), "remove": None if c.get("remove") is None else int(_frames_of(times, c["remove"]))}
            for c in clutter
        ]
    data["clutter"] = clutter
    battery = load_battery(Path(run_dir), len(rd.world["start"]))
    if battery is not None:
        data["battery"] = _round(battery[times].ravel(), 3)
    return data


def export_html(run_dir: Path, out: Path, force: bool = False, every: int = 1) -> Path:
    out = Path(out)
    if out.exists() and not force:
        raise RunDirError(f"{out} already exists; pass --force to replace it")
    data = build_data(run_dir, every)
    page = page_template().replace("/*CLEANSWEEP_DATA*/", json.dumps(data, separators=(",", ":")).replace("</", "<\\/"))
    try:
        out.write_text(page)
    except OSError as e:
        raise RunDirError(f"cannot write {out}: {e.strerror}") from None
    return out


class ServeError(CleansweepError):
    """The viewer cannot listen where it was asked to (the port is taken, or not ours to take)."""


def listening(port: int, make):
    """``make()``, a server on 127.0.0.1:``port``, with a ServeError that says what to do if it cannot listen."""
    try:
        return make()
    except OSError as e:
        raise ServeError(f"cannot serve on 127.0.0.1:{port}: {e.strerror or e}; choose another --port (0: a free one)") from None


def tell_failure(what: str, exc: BaseException | None, ended: tuple[type[BaseException], ...] = ()) -> None:
    """A failed request or connection of a viewer's server: nothing when the page simply went away (closed or
    reloaded while something was on its way: `ended`, and the broken connections), else one line on stderr,
    never a traceback."""
    if isinstance(exc, (ConnectionError, TimeoutError, EOFError, *ended)):
        return
    why = f": {type(exc).__name__}: {exc}" if exc is not None else ""
    print(f"cleansweep: {what}{why}", file=sys.stderr, flush=True)


class QuietServer(ThreadingHTTPServer):
    """The page's server, whose failed requests are told by :func:`tell_failure`."""

    daemon_threads = True

    def handle_error(self, request, client_address) -> None:
        tell_failure(f"viewer: a request from {client_address[0]} failed", sys.exc_info()[1])


def make_server(run_dir: Path, port: int = 0, every: int = 1) -> ThreadingHTTPServer:
    """A server for one run on 127.0.0.1 (port 0: a free one). The trace goes out in parts."""
    data = build_data(run_dir, every)
    trace, vectors = data.pop("trace"), data.pop("vectors", None)
    n = len(trace["t"])
    parts = [{k: v[i : i + PART_ROWS] for k, v in trace.items()} for i in range(0, max(n, 1), PART_ROWS)]
    vparts = [] if vectors is None else [{k: v[i : i + PART_ROWS] for k, v in vectors.items()} for i in range(0, max(len(vectors["t"]), 1), PART_ROWS)]
    data["trace_parts"], data["vector_parts"] = len(parts), len(vparts)
    page = page_template().encode()
    meta = json.dumps(data).encode()

    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *args):  # quiet
            pass

        def _send(self, body: bytes, kind: str, code: int = 200):
            self.send_response(code)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def do_GET(self):
            path = self.path.split("?")[0]
            try:
                if path in ("/", "/index.html"):
                    return self._send(page, "text/html; charset=utf-8")
                if path == "/meta.json":
                    return self._send(meta, "application/json")
                for prefix, src in (("/trace/", parts), ("/vectors/", vparts)):
                    if path.startswith(prefix) and path.endswith(".json"):
                        k = int(path[len(prefix) : -5])
                        return self._send(json.dumps(src[k]).encode(), "application/json")
            except (ValueError, IndexError):
                pass
            self._send(b"not found", "text/plain", 404)

    return listening(port, lambda: QuietServer(("127.0.0.1", port), Handler))


def serve(run_dir: Path, port: int = 0, open_browser: bool = True, every: int = 1) -> None:
    import signal

    def _stop(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, _stop)
    srv = make_server(run_dir, port, every)
    url = f"http://127.0.0.1:{srv.server_address[1]}/"
    print(f"viewing {run_dir} at {url} (Ctrl-C to stop)", flush=True)
    if open_browser:
        threading.Thread(target=webbrowser.open, args=(url,), daemon=True).start()
    try:
        srv.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        srv.server_close()
