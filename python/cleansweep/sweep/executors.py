"""Executors: where a sweep's jobs run. Each implements one protocol, :class:`Executor`:
``map_unordered(fn, args)`` yields ``(index, result)`` as each call finishes, in any order, keeping a
bounded window of calls in flight. The embedded executor is a thread pool in this process (each run is
Rust with the GIL released); the Ray executor (:mod:`.ray_executor`) sends the same calls to Ray tasks.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from typing import Any, Protocol

from cleansweep import _core


class Executor(Protocol):
    def map_unordered(self, fn: Callable[..., Any], args: Iterable[tuple]) -> Iterator[tuple[int, Any]]:
        """``fn(*a)`` for each ``a`` in ``args``: ``(index of a, result)`` as each finishes."""
        ...

    def __enter__(self) -> Executor: ...

    def __exit__(self, *exc: object) -> None: ...


def windowed(
    submit: Callable[[tuple], Any], wait_any: Callable[[list], list], result: Callable[[Any], Any], args: Iterable[tuple], window: int
) -> Iterator[tuple[int, Any]]:
    """The shared loop of every executor: keep `window` calls in flight, yield each as it finishes."""
    it = enumerate(args)
    pending: dict[Any, int] = {}

    def top_up() -> None:
        while len(pending) < window:
            nxt = next(it, None)
            if nxt is None:
                return
            k, a = nxt
            pending[submit(a)] = k

    top_up()
    while pending:
        for handle in wait_any(list(pending)):
            k = pending.pop(handle)
            yield k, result(handle)
        top_up()


class EmbeddedExecutor:
    """A thread pool here: each job is a whole run in Rust with the GIL released."""

    def __init__(self, workers: int):
        self.workers = max(1, workers)
        self.pool: ThreadPoolExecutor | None = None

    def __enter__(self) -> EmbeddedExecutor:
        self.pool = ThreadPoolExecutor(max_workers=self.workers)
        return self

    def __exit__(self, *exc: object) -> None:
        if self.pool is None:
            return
        # interrupted (Ctrl-C reaches only this thread): the runs on the pool's threads stop at once
        # instead of running to their ends
        stopping = exc[0] is not None
        if stopping:
            _core.stop_runs(True)
        try:
            self.pool.shutdown(wait=True, cancel_futures=True)
        finally:
            self.pool = None
            if stopping:
                _core.stop_runs(False)

    def map_unordered(self, fn: Callable[..., Any], args: Iterable[tuple]) -> Iterator[tuple[int, Any]]:
        pool = self.pool
        assert pool is not None, "use the executor in a `with` block"
        return windowed(
            lambda a: pool.submit(fn, *a),
            lambda fs: list(wait(fs, return_when=FIRST_COMPLETED)[0]),
            lambda f: f.result(),
            args,
            self.workers * 2,
        )
