"""The run's figure: a swarm's is drawn with as many artists as a pair's (per colour and style, not per agent)."""

import numpy as np
import pytest

import cleansweep
from cleansweep.figure import AGENT_COLOURS, _draw_paths, _draw_solids, draw_run
from cleansweep.records import Trace


def swarm_trace(agents: int, steps: int, seed: int = 0) -> Trace:
    """A made-up trace: every agent wanders, vacuuming now and then."""
    rng = np.random.default_rng(seed)
    t = np.repeat(np.arange(steps + 1, dtype=np.uint32), agents)
    agent = np.tile(np.arange(agents, dtype=np.uint32), steps + 1)
    x = 5 + np.cumsum(rng.normal(0, 0.3, (steps + 1, agents)), axis=0).ravel()
    y = 5 + np.cumsum(rng.normal(0, 0.3, (steps + 1, agents)), axis=0).ravel()
    return Trace(t=t, agent=agent, x=x, y=y, heading=np.zeros(len(t)), state=np.zeros(len(t), dtype=np.uint16), vacuum=rng.random(len(t)) < 0.5)


@pytest.mark.parametrize("agents", [3, 40, 3000])
def test_a_teams_paths_are_drawn_with_a_few_artists_whatever_its_size(agents):
    import matplotlib.pyplot as plt
    from matplotlib.colors import to_hex

    fig, ax = plt.subplots()
    try:
        _draw_paths(ax, swarm_trace(agents, 30), ["forage"], agents, None, [])
        # a solid and a dashed collection, and the rings and the dots where the agents started and ended
        assert len(ax.collections) == 4 and not ax.lines
        solid, dashed, rings, dots = ax.collections
        # every agent's every step is in the paths: 30 segments an agent, solid or dashed
        assert sum(len(piece) - 1 for c in (solid, dashed) for piece in c.get_segments()) == 30 * agents
        assert len(rings.get_offsets()) == len(dots.get_offsets()) == agents
        # each agent in its colour: the dots cycle through the colours in agent order
        want = [AGENT_COLOURS[a % len(AGENT_COLOURS)] for a in range(agents)]
        assert [to_hex(c) for c in dots.get_facecolors()] == want
    finally:
        plt.close(fig)


def test_a_rooms_circles_and_polygons_are_two_collections():
    import matplotlib.pyplot as plt

    world = {
        "width": 100,
        "height": 100,
        "obstacles": [{"x": 1.0 + k % 90, "y": 1.0 + k // 90, "r": 0.3} for k in range(5000)],
        "polygons": [{"points": [[10, 10], [12, 10], [11, 12]]}],
        "walls": [],
    }
    fig, ax = plt.subplots()
    try:
        _draw_solids(ax, fig, world)
        assert len(ax.collections) == 2 and len(ax.patches) == 1, "circles, polygons, and the room's outline"
        assert len(ax.collections[0].get_offsets()) == 5000
    finally:
        plt.close(fig)


def test_a_large_teams_figure_is_drawn_and_shows_its_paths(tmp_path):
    r = cleansweep.run(seed=0, agents=400, max_steps=40)
    out = draw_run(r.world, r.trace, r.state_names, r.summary, tmp_path / "swarm.png")
    from PIL import Image

    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    # the agents' colours are all over the room, not only white floor and black obstacles
    coloured = (img.max(axis=2) - img.min(axis=2)) > 60
    assert coloured.mean() > 0.05, coloured.mean()
