"""The Ray executor: the same jobs as remote tasks, on a local Ray instance or an existing cluster
(`--address`). Ray is an optional extra: `pip install 'cleansweep[ray]'`. Each task runs one whole run in
Rust on a worker; the driver writes every result into the same database, with the same resume rules.
It implements the executors' one protocol (:class:`cleansweep.sweep.executors.Executor`)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import Any

from cleansweep._core import CleansweepError
from cleansweep.sweep.executors import windowed


def _ray():
    try:
        import ray
    except ImportError:
        raise CleansweepError("the Ray executor needs Ray: pip install 'cleansweep[ray]'") from None
    return ray


class RayExecutor:
    """Jobs as Ray tasks; a local Ray is started (and stopped) unless `address` names a cluster."""

    def __init__(self, address: str | None = None, workers: int = 0):
        self.address = address
        self.workers = workers
        self.started = False
        self.ray: Any = None

    def __enter__(self) -> RayExecutor:
        ray = self.ray = _ray()
        if not ray.is_initialized():
            kw: dict[str, object] = {"include_dashboard": False, "log_to_driver": False, "configure_logging": False}
            if self.address:
                kw["address"] = self.address
            elif self.workers:
                kw["num_cpus"] = self.workers
            try:
                ray.init(**kw)
            except Exception as e:  # a bad address, no cluster there, no room to start one
                raise CleansweepError(f"cannot start or reach Ray{' at ' + self.address if self.address else ''}: {e}") from None
            self.started = True
        return self

    def __exit__(self, *exc: object) -> None:
        if self.started:
            self.ray.shutdown()
            self.started = False

    def map_unordered(self, fn: Callable[..., Any], args: Iterable[tuple]) -> Iterator[tuple[int, Any]]:
        ray = self.ray
        task = ray.remote(num_cpus=1)(fn)
        window = max(4, int(ray.cluster_resources().get("CPU", 1)) * 4)
        return windowed(
            lambda a: task.remote(*a),
            lambda refs: ray.wait(refs, num_returns=1)[0],
            ray.get,
            args,
            window,
        )
