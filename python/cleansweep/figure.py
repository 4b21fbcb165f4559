"""The run drawn like the paper's Figure 4: obstacles as filled black circles, the path solid while
vacuuming and dashed while searching for or moving to dirt, one colour per agent.

matplotlib (Agg, no display needed) draws it; a LineCollection per agent and style keeps a 10,000-step
run at a few tens of milliseconds.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection, PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402
from matplotlib.patches import Polygon as MplPolygon  # noqa: E402

AGENT_COLOURS = ["#1f4e9c", "#c0392b", "#1e8449", "#8e44ad", "#d35400", "#117a8b", "#7d6608", "#5d6d7e"]


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Maximal index ranges [a, b) where mask is True."""
    if not mask.any():
        return []
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def draw_run(
    world: dict,
    trace,
    state_names,
    summary: dict,
    out: Path,
    until: int | None = None,
    dpi: int = 120,
    actors: np.ndarray | None = None,
    battery: np.ndarray | None = None,
) -> Path:
    """Draw the run (up to time ``until`` if given) into ``out`` (PNG). In a household, ``actors`` (actors.csv as
    time x actor x 2) draws where people and pets went, and world.json's clutter is drawn as it was at the end;
    with a battery, ``battery`` (time x agent) is drawn as an inset."""
    w, h = world["width"], world["height"]
    # the paper's square room is 6.4 x 6.9 inches (room and title); other rooms keep their aspect
    fig, ax = plt.subplots(figsize=(6.4, 0.5 + 6.4 * min(max(h / w, 0.25), 4.0)), dpi=dpi)
    regions = world.get("regions", [])
    per_region = summary.get("regions") or {}

    def label(reg: dict) -> str:
        r = per_region.get(reg["name"])
        if not r or not r["cleanable_cells"]:
            return f"{reg['name']} ({reg['kind']})"
        return f"{reg['name']} ({reg['kind']}): {r['clean_cells'] / r['cleanable_cells']:.0%} clean"

    _draw_regions(ax, regions, label)
    _draw_solids(ax, fig, world)
    if world.get("dock"):
        ax.plot([world["dock"]["x"]], [world["dock"]["y"]], marker="s", ms=7, color="#1e8449", label="dock" if regions else None)
    agents = int(trace.agent.max()) + 1 if len(trace) else 0
    _draw_paths(ax, trace, state_names, agents, until, regions)
    end = until if until is not None else summary["steps"]
    _draw_household(ax, world, actors, end, bool(regions))
    ax.set_xlim(-1, w + 1)
    ax.set_ylim(-1, h + 1)
    ax.set_aspect("equal")
    ax.axis("off")
    if regions:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2, fontsize=7, frameon=False)
    ttc = summary.get("time_to_clean")
    when = f"t = {until}" if until is not None else (f"clean at t = {ttc}" if ttc is not None else f"stopped at t = {summary['steps']}")
    ax.set_title(
        f"seed {summary['seed']}, {summary['agents']} agent{'s' if summary['agents'] != 1 else ''}: {when}\n"
        f"vacuum state {summary['vacuum_fraction']:.0%} of the time; solid: vacuuming, dashed: searching or moving to dirt",
        fontsize=9,
    )
    if battery is not None and len(battery):
        # room for the battery's strip below the legend
        fig.set_size_inches(fig.get_figwidth(), fig.get_figheight() + 0.9)
        fig.tight_layout(rect=(0, 0.17, 1, 0.97))
        _draw_battery(fig, battery[: end + 1])
        fig.savefig(out, bbox_inches="tight")
    else:
        fig.tight_layout()
        fig.savefig(out)
    plt.close(fig)
    return Path(out)


#: Above this many robots, the house's figure does not label each robot's mode and room (a crowd of labels).
LABELLED_AGENTS = 24


def _draw_paths(ax, trace, state_names, agents: int, until: int | None, regions: list[dict]) -> None:
    """Each agent's path, solid while vacuuming and dashed otherwise, in its colour, with where it started (a
    ring) and ended (a dot). The artists are one per style (the paths' pieces in agent order, each in its agent's
    colour, so that no colour lies over all the others) and one each for the rings and the dots, not one per agent:
    matplotlib's cost of adding an artist grows with those already added, so a swarm's figure drawn agent by agent
    took minutes."""
    # each agent's rows, in time order, found once (a stable sort by agent), not by a pass over the trace per agent
    order = np.argsort(trace.agent, kind="stable")
    if until is not None:
        order = order[trace.t[order] <= until]
    bounds = np.searchsorted(trace.agent[order], np.arange(agents + 1))
    pieces: dict[bool, list[np.ndarray]] = {True: [], False: []}
    colours: dict[bool, list[str]] = {True: [], False: []}
    starts, ends, marked = [], [], []
    for a in range(agents):
        sel = order[bounds[a] : bounds[a + 1]]
        if not len(sel):
            continue
        x, y, vac = trace.x[sel], trace.y[sel], trace.vacuum[sel]
        colour = AGENT_COLOURS[a % len(AGENT_COLOURS)]
        # segment i goes from point i to point i + 1; its style is the vacuum flag of point i + 1
        seg_vac = vac[1:]
        for on in (True, False):
            runs = _runs(seg_vac == on)
            pieces[on].extend(np.column_stack([x[a0 : b0 + 1], y[a0 : b0 + 1]]) for a0, b0 in runs)
            colours[on].extend([colour] * len(runs))
        starts.append((x[0], y[0]))
        ends.append((x[-1], y[-1]))
        marked.append(colour)
        if regions and agents <= LABELLED_AGENTS:
            # in a house: each robot's mode (its state) and room where the drawing ends
            st = state_names[int(trace.state[sel][-1])] if len(state_names) else ""
            room = _region_of(regions, float(x[-1]), float(y[-1]))
            ax.annotate(f"{st}" + (f", {room}" if room else ""), (x[-1], y[-1]), xytext=(4, 4), textcoords="offset points", fontsize=6, color=colour)
    for on, style, lw in ((True, "solid", 0.7), (False, (0, (2.5, 2.0)), 0.6)):
        if pieces[on]:
            # the limits are the room's, set after: no autoscaling over the paths
            ax.add_collection(LineCollection(pieces[on], colors=colours[on], linestyles=style, linewidths=lw), autolim=False)
    if starts:
        # a team's marks shrink as it grows, so that a swarm's paths still show between them
        ms = 5.0 * min(1.0, (50 / max(agents, 1)) ** 0.5)
        sx, sy = zip(*starts)
        ax.scatter(sx, sy, s=ms * ms, facecolors="white", edgecolors=marked, linewidths=1.5 * ms / 5, zorder=2)
        ex, ey = zip(*ends)
        ax.scatter(ex, ey, s=ms * ms, c=marked, edgecolors="none", zorder=2)


ACTOR_COLOURS = {"person": "#7d3c98", "pet": "#d35400"}


def _region_of(regions: list[dict], x: float, y: float) -> str | None:
    """The name of the first region listed that contains (x, y) (WORLDS.md), or None."""
    for reg in regions:
        pts, inside = reg["points"], False
        for i in range(len(pts)):
            (xi, yi), (xj, yj) = pts[i], pts[i - 1]
            if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
                inside = not inside
        if inside:
            return reg["name"]
    return None


def _draw_household(ax, world: dict, actors: np.ndarray | None, end: int, legend: bool) -> None:
    """People's and pets' paths (faint) and where they were at ``end``; the clutter present at ``end`` (filled)
    and what came and went before it (hollow)."""
    labelled = set()
    if actors is not None:
        for k, a in enumerate(world.get("actors", [])):
            path = actors[: end + 1, k]
            colour = ACTOR_COLOURS.get(a["kind"], "#555555")
            ax.plot(path[:, 0], path[:, 1], color=colour, lw=0.4, alpha=0.35)
            name = "people" if a["kind"] == "person" else "pets"
            ax.add_patch(Circle(tuple(path[-1]), a["radius"], color=colour, alpha=0.85, lw=0, label=name if legend and name not in labelled else None))
            labelled.add(name)
            ax.annotate(a["name"], tuple(path[-1]), fontsize=5, ha="center", va="center", color="white")
    for c in world.get("clutter", []):
        if c["appear"] > end:
            continue
        present = c["remove"] is None or end < c["remove"]
        ax.add_patch(
            Circle(
                (c["x"], c["y"]),
                c["r"],
                fill=present,
                color="#6e2c00",
                lw=0.8,
                alpha=0.9 if present else 0.4,
                label="clutter" if legend and present and "clutter" not in labelled else None,
            )
        )
        if present:
            labelled.add("clutter")


def _draw_battery(fig, battery: np.ndarray) -> None:
    """An inset of each robot's charge over time."""
    inset = fig.add_axes((0.1, 0.035, 0.85, 0.07))
    for a in range(battery.shape[1]):
        inset.plot(battery[:, a], lw=0.8, color=AGENT_COLOURS[a % len(AGENT_COLOURS)])
    inset.set_ylim(0, 1.05)
    inset.set_yticks([0, 0.5, 1])
    inset.tick_params(labelsize=5)
    inset.set_ylabel("battery", fontsize=6)
    inset.set_xlabel("time units", fontsize=6, labelpad=1)


def draw_run_dir(run_dir: Path, out: Path | None = None, until: int | None = None) -> Path:
    """Redraw a run directory's figure from its files."""
    from cleansweep.records import load_actors, load_battery, load_run_dir

    d = Path(run_dir)
    rd = load_run_dir(d)
    agents = len(rd.world["start"])
    return draw_run(
        rd.world, rd.trace, rd.state_names, rd.summary, out or d / "figure.png", until=until, actors=load_actors(d, rd.world), battery=load_battery(d, agents)
    )


REGION_COLOURS = ("#8dd3c7", "#fdb462", "#bebada", "#fb8072", "#80b1d3", "#b3de69", "#fccde5", "#ffffb3")


def _draw_regions(ax, regions: list[dict], label) -> None:
    """The regions as translucent colours under everything, each with its legend label."""
    for k, reg in enumerate(regions):
        ax.add_patch(MplPolygon(reg["points"], closed=True, color=REGION_COLOURS[k % len(REGION_COLOURS)], alpha=0.45, lw=0, label=label(reg)))


def _draw_solids(ax, fig, world: dict) -> None:
    """The room's outline, its circles and polygons filled black, its walls as thick black lines."""
    ax.add_patch(Rectangle((0, 0), world["width"], world["height"], fill=False, lw=1.5, color="black"))
    # one collection for all the circles and one for all the polygons: a patch apiece costs matplotlib more for
    # every patch before it (the paper's density in a 1024 x 1024 room is 16,585 circles)
    if world["obstacles"]:
        xyr = np.array([(o["x"], o["y"], o["r"]) for o in world["obstacles"]], dtype=float)
        ax.add_collection(
            EllipseCollection(
                2 * xyr[:, 2],
                2 * xyr[:, 2],
                0.0,
                units="xy",
                offsets=xyr[:, :2],
                offset_transform=ax.transData,
                facecolors="black",
                edgecolors="none",
                linewidths=0,
            ),
            autolim=False,
        )
    polygons = [MplPolygon(poly["points"], closed=True) for poly in world.get("polygons", [])]
    if polygons:
        ax.add_collection(PatchCollection(polygons, facecolor="black", edgecolor="none", linewidths=0), autolim=False)
    for wall in world.get("walls", []):
        xs, ys = zip(*wall["points"])
        # a wall's thickness in data units, as a line width in points
        width_pt = wall["thickness"] * ax.get_window_extent().width / max(world["width"], 1) * 72 / fig.dpi
        ax.plot(xs, ys, color="black", lw=width_pt, solid_capstyle="round")


def draw_world(world: dict, regions: list[dict], out: Path, title: str = "", dpi: int = 120) -> Path:
    """A world before any run: its regions coloured (with a legend), its solids black, the cells no robot
    can clean grey, the starts marked (``cleansweep world show``)."""
    w, h = world["width"], world["height"]
    fig, ax = plt.subplots(figsize=(6.4, 0.8 + 6.4 * min(max(h / w, 0.25), 4.0)), dpi=dpi)
    _draw_regions(ax, regions, lambda reg: f"{reg['name']} ({reg['kind']})")
    mask = np.array([[c == "1" for c in row] for row in world["cleanable"]], dtype=float)
    # the cells no robot from the starts can clean, in grey (under the solids too, which cover them)
    ax.imshow(np.ma.masked_where(mask == 1, 1 - mask), extent=(0, w, 0, h), origin="lower", cmap="Greys", vmin=0, vmax=2.5, interpolation="nearest")
    ax.add_patch(Rectangle((0, 0), 0, 0, color="#b0b0b0", label="not cleanable"))
    _draw_solids(ax, fig, world)
    for k, (x, y) in enumerate(world["start"]):
        ax.plot([x], [y], marker="o", ms=8, mfc="white", mec="#c0392b", mew=2, label="start" if k == 0 else None)
    cleanable = int(mask.sum())
    ax.set_title(f"{title}{w:g} x {h:g} units, {cleanable:,} cleanable cells", fontsize=10)
    ax.set_xlim(-0.5, w + 0.5)
    ax.set_ylim(-0.5, h + 0.5)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if regions or world["start"]:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.02), ncol=3, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return Path(out)
