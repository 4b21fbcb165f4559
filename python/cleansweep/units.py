"""The engine's units in metres and minutes (WORLDS.md, Units): 1 unit is the robot's diameter, ``metres_per_unit``
metres (0.34 by default, a household robot vacuum); a time unit is ``seconds_per_time_unit`` seconds (by default the
time a vacuum at 0.3 m/s takes to cross one unit). Reports show both, the engine's first."""

from __future__ import annotations

DEFAULT_METRES_PER_UNIT = 0.34


def scale(world: dict) -> tuple[float, float]:
    """(metres per unit, seconds per time unit) of a world.json."""
    m = float(world.get("metres_per_unit", DEFAULT_METRES_PER_UNIT))
    return m, float(world.get("seconds_per_time_unit", m / 0.3))


def duration(time_units: float, world: dict) -> str:
    """A number of time units as hours and minutes (``2 h 05 min``), or minutes and seconds under an hour."""
    s = time_units * scale(world)[1]
    if s >= 3600:
        h, m = divmod(round(s / 60), 60)
        return f"{h} h {m:02d} min"
    if s >= 60:
        m, sec = divmod(round(s), 60)
        return f"{m} min {sec:02d} s"
    return f"{s:.1f} s"


def distance(units: float, world: dict) -> str:
    """A length in units as metres (or kilometres from 1 km)."""
    m = units * scale(world)[0]
    return f"{m / 1000:.2f} km" if m >= 1000 else f"{m:,.1f} m"


def area(cells: float, world: dict) -> str:
    """A number of unit cells as square metres."""
    return f"{cells * scale(world)[0] ** 2:,.1f} m²"
