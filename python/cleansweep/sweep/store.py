"""The results database: SQLite, one row per finished run, each written in its own transaction.

SQLite (Python's standard library) because a sweep is many small appends and a few big reads, from one
writer: WAL journaling lets a reader (`cleansweep report`) work during a sweep, and every committed row
survives a killed process. `synchronous=NORMAL` in WAL mode keeps the database valid through a power cut
(the last few commits may be lost, never half-written); FULL would fsync every run, which at 5 ms per run
costs more than the run.
"""

from __future__ import annotations

import json
import os
import socket
import sqlite3
import time
from pathlib import Path

from cleansweep._core import CleansweepError

FORMAT = "cleansweep-sweep/1"
DB_NAME = "results.sqlite"
#: held (an advisory lock, released when the sweep ends or its process dies) by the one sweep writing into a folder
LOCK_NAME = ".sweep.lock"


class StoreError(CleansweepError):
    """A results database that is not ours, corrupt, or from another experiment."""


SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS combos (combo TEXT PRIMARY KEY, idx INTEGER NOT NULL, settings TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs (
    combo TEXT NOT NULL REFERENCES combos(combo),
    seed INTEGER NOT NULL,
    summary TEXT NOT NULL,
    curve TEXT NOT NULL,
    seconds REAL NOT NULL,
    PRIMARY KEY (combo, seed)
);
"""


def _connect(path: Path) -> sqlite3.Connection:
    con = sqlite3.connect(path, timeout=30, isolation_level=None)
    con.execute("PRAGMA journal_mode=WAL")
    con.execute("PRAGMA synchronous=NORMAL")
    return con


def check_ours(path: Path) -> sqlite3.Connection:
    """Open an existing database, refusing one that is corrupt or not a cleansweep sweep."""
    with open(path, "rb") as f:
        head = f.read(16)
    if head != b"SQLite format 3\x00":
        raise StoreError(f"{path} is not a SQLite database; refusing to touch it")
    try:
        con = _connect(path)
        ok = con.execute("PRAGMA quick_check").fetchone()[0]
        if ok != "ok":
            raise StoreError(f"{path} is corrupt ({ok}); refusing to write into it")
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if not {"meta", "combos", "runs"} <= tables:
            raise StoreError(f"{path} is a SQLite database but not a cleansweep sweep (no meta/combos/runs tables); refusing to touch it")
        fmt = con.execute("SELECT value FROM meta WHERE key='format'").fetchone()
        if not fmt or fmt[0] != FORMAT:
            raise StoreError(f"{path} is not a {FORMAT} database (format {fmt[0] if fmt else 'missing'}); refusing to touch it")
        return con
    except sqlite3.DatabaseError as e:
        raise StoreError(f"{path} is corrupt or not a database ({e}); refusing to touch it") from None


def _lock(out: Path):
    """Hold ``out``'s sweep lock, or refuse: a second sweep into the same folder would run the same runs again (and
    ``--new`` would move the database aside under the first). The lock is the operating system's (``flock``): it
    goes with the process, so a killed sweep leaves none behind. Where there is no ``fcntl`` (Windows) or the
    filesystem has no locks, nothing is locked."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not on the platforms the wheels are built for
        return None
    path = out / LOCK_NAME
    try:
        f = open(path, "a+", encoding="utf-8")
    except OSError as e:
        raise StoreError(f"cannot create {path}: {e.strerror}") from None
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        who = f.read().strip() or "another process"
        f.close()
        raise StoreError(
            f"{out}: another sweep is writing into this folder ({who}); wait for it to finish, or stop it, or give another output folder"
        ) from None
    except OSError:
        # a filesystem without locks (some network mounts): the sweep goes on unlocked, as before there was a lock
        f.close()
        return None
    f.seek(0)
    f.truncate()
    f.write(f"pid {os.getpid()} on {socket.gethostname()}, since {time.strftime('%Y-%m-%d %H:%M:%S')}\n")
    f.flush()
    return f


class Store:
    def __init__(self, con: sqlite3.Connection, path: Path, lock=None):
        self.con = con
        self.path = path
        self._lock = lock

    @staticmethod
    def open(out: Path, exp, new: bool = False) -> Store:
        out = Path(out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise StoreError(f"cannot create {out}: {e.strerror}") from None
        lock = _lock(out)
        try:
            return Store._open(out, exp, new, lock)
        except BaseException:
            if lock is not None:
                lock.close()
            raise

    @staticmethod
    def _open(out: Path, exp, new: bool, lock) -> Store:
        path = out / DB_NAME
        if path.exists():
            con = check_ours(path)
            sha = con.execute("SELECT value FROM meta WHERE key='experiment_sha'").fetchone()
            if sha and sha[0] != exp.sha:
                if not new:
                    con.close()
                    raise StoreError(
                        f"{path} holds results of a different experiment (the experiment file, or a behavior file it names, changed); "
                        "pass --new to keep those results aside and start anew"
                    )
                con.close()
                aside = out / f"results-{time.strftime('%Y%m%d-%H%M%S')}.sqlite"
                for suffix in ("", "-wal", "-shm"):
                    p = Path(str(path) + suffix)
                    if p.exists():
                        p.rename(Path(str(aside) + suffix))
                con = _connect(path)
        else:
            con = _connect(path)
        con.executescript(SCHEMA)
        con.execute("BEGIN")
        con.execute("INSERT OR IGNORE INTO meta VALUES ('format', ?)", (FORMAT,))
        con.execute("INSERT OR IGNORE INTO meta VALUES ('experiment_sha', ?)", (exp.sha,))
        con.execute("INSERT OR IGNORE INTO meta VALUES ('experiment_text', ?)", (exp.text,))
        con.execute("INSERT OR IGNORE INTO meta VALUES ('experiment_name', ?)", (exp.name,))
        for i, c in enumerate(exp.combos):
            con.execute("INSERT OR IGNORE INTO combos VALUES (?, ?, ?)", (c.id, i, json.dumps(c.settings(), sort_keys=True)))
        con.execute("COMMIT")
        return Store(con, path, lock)

    def done(self) -> set[tuple[str, int]]:
        return {(c, s) for c, s in self.con.execute("SELECT combo, seed FROM runs")}

    def add(self, combo: str, seed: int, summary: dict, curve: list, seconds: float) -> None:
        # one transaction per finished run
        self.con.execute("INSERT OR IGNORE INTO runs VALUES (?, ?, ?, ?, ?)", (combo, seed, json.dumps(summary), json.dumps(curve), seconds))

    def close(self):
        self.con.close()
        if self._lock is not None:
            self._lock.close()
            self._lock = None
