"""cleansweep: behavior-based vacuuming robots after MacKenzie & Balch (1993).

The engine (schemas, assemblages, the simulation loop) is Rust, in ``cleansweep._core``; this package
is the public face: :func:`run`, :class:`Builder`, :func:`vacuum_task`, the registry, the run
directory, the figure and the command line.

>>> import cleansweep
>>> r = cleansweep.run(seed=0)
>>> r.summary["completed"]
True
"""

from cleansweep._core import BehaviorError, CleansweepError, ConfigError, WorldError
from cleansweep.api import Run, run, run_batch
from cleansweep.builder import Behavior, Builder, Node, vacuum_task
from cleansweep.language import BehaviorFileError, check_behavior, format_behavior, load_behavior, parse_behavior
from cleansweep.registry import operators, schemas, task_parameters
from cleansweep.worlds import World, WorldFileError, check_world, import_map, load_world, parse_world

__version__ = "0.1.0"

# the learning environments register with Gymnasium when it is already loaded (importing it here would
# cost every command half a second); otherwise `import cleansweep.gym` registers them
if "gymnasium" in __import__("sys").modules:
    import cleansweep.gym  # noqa: F401

__all__ = [
    "Behavior",
    "BehaviorError",
    "BehaviorFileError",
    "Builder",
    "CleansweepError",
    "ConfigError",
    "Node",
    "Run",
    "World",
    "WorldError",
    "WorldFileError",
    "check_behavior",
    "check_world",
    "format_behavior",
    "load_behavior",
    "import_map",
    "load_world",
    "operators",
    "parse_behavior",
    "parse_world",
    "run",
    "run_batch",
    "schemas",
    "task_parameters",
    "vacuum_task",
]
