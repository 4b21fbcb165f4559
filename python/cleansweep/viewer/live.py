"""Live viewing: `cleansweep run --live` computes the run in a Rust thread and streams it to the viewer's page
over a WebSocket on 127.0.0.1 (the `websockets` library), in batches at up to 30 a second, as fast as the page
takes them. The simulation never waits for the page: it writes frames into a buffer that the server reads, so a
run that no one watches goes at full speed.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from typing import Any

from cleansweep.viewer import listening, page_template, tell_failure, view_world


class _ConnectionLog(logging.Handler):
    """What the WebSocket library says of a connection, told by :func:`tell_failure`: a connection that simply
    ended (the page closed or reloaded, sometimes mid-message) is not worth a word."""

    def emit(self, record: logging.LogRecord) -> None:
        if record.levelno < logging.ERROR:
            return
        from websockets.exceptions import ConnectionClosed

        exc = record.exc_info[1] if record.exc_info else None
        tell_failure(f"live viewer connection: {record.getMessage()}", exc, ended=(OSError, ConnectionClosed))


def _connection_logger() -> logging.Logger:
    log = logging.getLogger("cleansweep.viewer.live.connections")
    if not log.handlers:
        log.addHandler(_ConnectionLog())
        log.propagate = False
    return log


# The most robot positions (robots times time units) in one message to the page.
BATCH_ROWS = 200_000


def serve_live(live, world: dict, seed: int, max_steps: int, port: int = 0):
    """Start the page and WebSocket server in a thread; returns (server, url)."""
    from websockets.datastructures import Headers
    from websockets.exceptions import ConnectionClosed
    from websockets.http11 import Response
    from websockets.sync.server import serve

    data = {"live": True, "seed": seed, "max_steps": max_steps, "world": view_world(world)}
    page = page_template().replace("/*CLEANSWEEP_DATA*/", json.dumps(data)).encode()
    state: dict[str, Any] = {"summary": None, "stopping": threading.Event(), "connections": set()}

    def process_request(connection, request):
        if request.path == "/live":
            return None  # upgrade to a WebSocket
        if request.path in ("/", "/index.html"):
            return Response(200, "OK", Headers([("Content-Type", "text/html; charset=utf-8"), ("Content-Length", str(len(page)))]), page)
        return connection.respond(404, "not found\n")

    def handler(ws):
        state["connections"].add(ws)
        try:
            stream(ws)
        except ConnectionClosed:
            pass  # the page went away (closed, reloaded): nothing to tell anyone
        finally:
            state["connections"].discard(ws)

    def stream(ws):
        stopping = state["stopping"]
        while live.meta() is None and not stopping.is_set():
            time.sleep(0.01)
        if stopping.is_set():
            return
        meta = json.loads(live.meta())
        ws.send(json.dumps({"meta": meta}))
        # a message holds at most about BATCH_ROWS robot positions (a few MB of JSON): a swarm's backlog goes
        # out in many messages that the page takes one after another, not in one it chokes on
        most = max(1, BATCH_ROWS // max(meta["agents"], 1))
        sent, told_full = 0, False
        # past the frames kept: the newest time unit sent, and how many of the cells cleaned since then
        now_t, cells_seen = None, 0

        def send_newest():
            nonlocal now_t, cells_seen
            newest = live.newest(now_t, cells_seen)
            if newest is not None:
                frame, now_t, cells_seen = newest
                ws.send('{"now":' + frame + "}")

        while not stopping.is_set():
            frames, done, full_at = live.frames(sent, most)
            if frames:
                sent += len(frames)
                ws.send('{"frames":[' + ",".join(frames) + "]}")
                if len(frames) == most:
                    continue  # more are waiting
            if full_at is not None and not told_full and not frames:
                # every frame kept has gone: from now on the page is sent the newest time unit only
                ws.send(json.dumps({"full": {"at": full_at, "agents": meta["agents"]}}))
                told_full = True
            if told_full:
                send_newest()  # (when `done` was read, the run's last time unit is the newest)
            if done and not frames:
                while state["summary"] is None and not stopping.is_set():
                    time.sleep(0.01)
                ws.send(json.dumps({"done": True, "summary": state["summary"]}))
                break
            time.sleep(1 / 30)
        if stopping.is_set():
            return
        # keep the connection until the page goes, or the server stops
        while not stopping.is_set():
            try:
                ws.recv(timeout=0.25)
            except TimeoutError:
                continue
            except Exception:
                return

    srv = listening(port, lambda: serve(handler, "127.0.0.1", port, process_request=process_request, close_timeout=1, logger=_connection_logger()))
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{srv.socket.getsockname()[1]}/"
    return srv, url, state


def stop(srv, state) -> None:
    """Stop serving: end every connection's loop, close them, stop the server."""
    state["stopping"].set()
    for ws in list(state["connections"]):
        # closing waits for the page's reply (at most close_timeout): do it beside, not in the way
        threading.Thread(target=_close_quietly, args=(ws,), daemon=True).start()
    srv.shutdown()


def _close_quietly(ws) -> None:
    try:
        ws.close()
    except Exception:
        pass
