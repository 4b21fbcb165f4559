"""Experiments at scale: sweeps over parameters and seeds, stored in SQLite, resumable, reported.

```python
from cleansweep import sweep
exp = sweep.load_experiment("paper_gains")   # a bundled example by name, or a TOML file's path
sweep.run(exp, "runs/gains")                 # resumable: run it again and only what is missing runs
df = sweep.load("runs/gains")                # a pandas DataFrame (needs the `report` extra)
```
"""

from __future__ import annotations

from pathlib import Path

from cleansweep.sweep.experiment import Combination, Experiment, ExperimentError
from cleansweep.sweep.experiment import load as load_experiment
from cleansweep.sweep.experiment import parse as parse_experiment
from cleansweep.sweep.store import StoreError


def run(experiment, out, executor: str = "embedded", workers: int = 0, address: str | None = None, new: bool = False, quiet: bool = True) -> dict:
    """Run an experiment (an `Experiment`, or the path of a TOML file) into the folder `out`."""
    from cleansweep.sweep.runner import sweep

    exp = experiment if isinstance(experiment, Experiment) else load_experiment(experiment)
    return sweep(exp, Path(out), executor=executor, workers=workers, address=address, new=new, quiet=quiet)


def load(out):
    """A sweep's results as a pandas DataFrame: one row per run, with the combination's settings."""
    from cleansweep.sweep.report import load_frame

    return load_frame(Path(out))


__all__ = ["Combination", "Experiment", "ExperimentError", "StoreError", "load", "load_experiment", "parse_experiment", "run"]
