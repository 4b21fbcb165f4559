"""The Ray executor: the same jobs as remote tasks, on a local Ray instance or an existing cluster
(`--address`). Ray is an optional extra: `pip install 'cleansweep[ray]'`. Each task runs one whole run in
Rust on a worker; the driver writes every result into the same database, with the same resume rules."""

from __future__ import annotations

import json

from cleansweep._core import CleansweepError


def _ray():
    try:
        import ray
    except ImportError:
        raise CleansweepError("the Ray executor needs Ray: pip install 'cleansweep[ray]'") from None
    return ray


def run_on_ray(jobs, sink, address: str | None = None, workers: int = 0) -> None:
    ray = _ray()
    started = False
    if not ray.is_initialized():
        kw: dict[str, object] = {"include_dashboard": False, "log_to_driver": False, "configure_logging": False}
        if address:
            kw["address"] = address
        elif workers:
            kw["num_cpus"] = workers
        try:
            ray.init(**kw)
        except Exception as e:  # a bad address, no cluster there, no room to start one
            raise CleansweepError(f"cannot start or reach Ray{' at ' + address if address else ''}: {e}") from None
        started = True
    try:
        from cleansweep.sweep.runner import run_job

        task = ray.remote(num_cpus=1)(run_job)
        window = max(4, int(ray.cluster_resources().get("CPU", 1)) * 4)
        it = iter(jobs)
        pending = {}
        for _ in range(window):
            j = next(it, None)
            if j is None:
                break
            pending[task.remote(json.dumps(j[0].settings()), j[0].behavior_text, j[1])] = j
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                c, s = pending.pop(ref)
                summary, cv, dt = ray.get(ref)
                sink(c, s, summary, cv, dt)
                j = next(it, None)
                if j is not None:
                    pending[task.remote(json.dumps(j[0].settings()), j[0].behavior_text, j[1])] = j
    finally:
        if started:
            ray.shutdown()
