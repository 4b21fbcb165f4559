"""cleansweep verify at scale: the overlap counts through a k-d tree equal the direct counts."""


def test_the_overlap_counts_of_big_runs_are_the_direct_counts():
    """Many circles or many robots: the k-d tree proposes, the direct test decides; the counts are the same."""
    import numpy as np

    from cleansweep.verify import _obstacle_overlaps, _robot_overlaps

    rng = np.random.default_rng(5)
    X, Y = rng.uniform(0, 40, (30, 60)), rng.uniform(0, 40, (30, 60))
    obstacles = [{"x": float(x), "y": float(y), "r": float(r)} for x, y, r in rng.uniform([0, 0, 0.2], [40, 40, 1.5], (200, 3))]
    r, tol = 0.5, 1e-9
    direct = sum(int((np.hypot(X - o["x"], Y - o["y"]) < o["r"] + r - tol).sum()) for o in obstacles)
    assert direct > 100 and _obstacle_overlaps(X, Y, obstacles, r, tol) == direct
    pairs = sum(int((np.hypot(X[:, a] - X[:, b], Y[:, a] - Y[:, b]) < 2 * r - tol).sum()) for a in range(60) for b in range(a + 1, 60))
    assert pairs > 10 and _robot_overlaps(X, Y, r, tol) == pairs


def test_the_first_overlap_is_the_same_through_the_tree_and_directly(monkeypatch):
    """The first overlapping position (earliest time unit, then lowest agent) and what it overlaps are the same
    whether the k-d tree proposes the candidates or every circle and pair is tested."""
    import numpy as np

    import cleansweep.verify as v

    rng = np.random.default_rng(7)
    X, Y = rng.uniform(0, 40, (30, 60)), rng.uniform(0, 40, (30, 60))
    obstacles = [{"x": float(x), "y": float(y), "r": float(r)} for x, y, r in rng.uniform([0, 0, 0.2], [40, 40, 1.5], (200, 3))]
    tree_o, tree_r = v.Overlaps(), v.Overlaps()
    v._obstacle_overlaps(X, Y, obstacles, 0.5, 1e-9, tree_o)
    v._robot_overlaps(X, Y, 0.5, 1e-9, tree_r)
    monkeypatch.setattr(v, "_kd_tree", lambda: None)
    direct_o, direct_r = v.Overlaps(), v.Overlaps()
    v._obstacle_overlaps(X, Y, obstacles, 0.5, 1e-9, direct_o)
    v._robot_overlaps(X, Y, 0.5, 1e-9, direct_r)
    for tree, direct in ((tree_o, direct_o), (tree_r, direct_r)):
        assert tree.count == direct.count > 0
        assert tree.first[:3] == direct.first[:3] and abs(tree.first[3] - direct.first[3]) < 1e-12
    t, a, what, depth = tree_o.first
    # nothing earlier overlaps any circle
    for o in obstacles:
        gap = np.hypot(X - o["x"], Y - o["y"]) - o["r"] - 0.5
        hit = np.argwhere(gap < -1e-9)
        assert not len(hit) or tuple(hit[0]) >= (t, a)
    assert what.startswith("obstacle ") and depth > 0


def _replay_one_move_at_a_time(world, X, Y, V):
    """The cleaning replayed as the engine does it, one move and one cell at a time (the reference)."""
    import math

    W, H = world["width"], world["height"]
    half = world["swath_width"] / 2.0
    steps, agents = X.shape[0] - 1, X.shape[1]
    first = [-1 if world["cleanable"][j][i] != "1" else steps + 1 for j in range(H) for i in range(W)]
    for t in range(1, steps + 1):
        for a in range(agents):
            if not V[t, a]:
                continue
            ax, ay, bx, by = float(X[t - 1, a]), float(Y[t - 1, a]), float(X[t, a]), float(Y[t, a])
            for j in range(max(math.floor(min(ay, by) - half - 0.5), 0), min(math.ceil(max(ay, by) + half - 0.5) + 1, H)):
                for i in range(max(math.floor(min(ax, bx) - half - 0.5), 0), min(math.ceil(max(ax, bx) + half - 0.5) + 1, W)):
                    cx, cy = i + 0.5, j + 0.5
                    dx, dy = bx - ax, by - ay
                    l2 = dx * dx + dy * dy
                    s = min(max(((cx - ax) * dx + (cy - ay) * dy) / l2, 0.0), 1.0) if l2 > 0.0 else 0.0
                    px, py = ax + s * dx - cx, ay + s * dy - cy
                    if px * px + py * py <= half * half and first[j * W + i] == steps + 1:
                        first[j * W + i] = t
    return first


def test_the_cleaning_replayed_in_blocks_is_the_cleaning_move_by_move(monkeypatch):
    """Moves of every kind (standing still, along a wall, past the room's edge, long and short, many robots on one
    cell at once), tested in blocks of arrays, some split for size, give the clean times of the move-by-move replay."""
    import numpy as np

    import cleansweep.verify as v

    rng = np.random.default_rng(11)
    W, H, steps, agents = 17, 11, 60, 9
    cleanable = ["".join("1" if rng.random() < 0.85 else "0" for _ in range(W)) for _ in range(H)]
    world = {"width": W, "height": H, "swath_width": 0.94, "cleanable": cleanable}
    X = np.clip(np.cumsum(rng.normal(0, 0.6, (steps + 1, agents)), axis=0) + W / 2, 0.2, W - 0.2)
    Y = np.clip(np.cumsum(rng.normal(0, 0.6, (steps + 1, agents)), axis=0) + H / 2, 0.2, H - 0.2)
    X[20:26, 0] = X[19, 0]  # standing still with the vacuum on
    Y[20:26, 0] = Y[19, 0]
    X[30:40, 1:4] = X[30, 1]  # three robots on one spot at once
    Y[30:40, 1:4] = Y[30, 1]
    X[45, 5] = W - 0.01  # a long move to the room's edge
    V = rng.random((steps + 1, agents)) < 0.7
    want = _replay_one_move_at_a_time(world, X, Y, V)
    for limit in (v.CANDIDATES, 64):  # one block, and blocks split again and again
        monkeypatch.setattr(v, "CANDIDATES", limit)
        first, counts = v._cleaning(world, X, Y, V)
        assert first.tolist() == want
        assert counts.tolist() == [sum(1 for c in want if 1 <= c <= t) for t in range(steps + 1)]
    assert 0 < sum(1 for c in want if 1 <= c <= steps) < sum(row.count("1") for row in cleanable)
    # robots standing at the swath's edge from a cell's centre: a hair nearer cleans it, a hair further does not
    world = {"width": 10, "height": 10, "swath_width": 0.94, "cleanable": ["1" * 10] * 10}
    cells = [(i, j) for j in range(0, 10, 2) for i in range(0, 10, 2)]
    d = np.linspace(0.466, 0.474, len(cells))
    X = np.tile([i + 0.5 + dk for (i, _), dk in zip(cells, d)], (3, 1))
    Y = np.tile([j + 0.5 for _, j in cells], (3, 1))
    V = np.ones_like(X, dtype=bool)
    want = _replay_one_move_at_a_time(world, X, Y, V)
    first, _ = v._cleaning(world, X, Y, V)
    assert first.tolist() == want
    edge = [want[j * 10 + i] for i, j in cells]
    assert 1 in edge and 3 in edge, "some cells cleaned, some not"


def test_the_tree_gives_the_same_overlaps_a_block_of_positions_at_a_time(monkeypatch):
    """The positions go to the k-d tree in blocks (one call for ten million took gigabytes): any block size gives
    the same count and the same first overlap, whose time unit and agent count from the run's start."""
    import numpy as np

    import cleansweep.verify as v

    rng = np.random.default_rng(11)
    X, Y = rng.uniform(0, 40, (30, 60)), rng.uniform(0, 40, (30, 60))
    obstacles = [{"x": float(x), "y": float(y), "r": float(r)} for x, y, r in rng.uniform([0, 0, 0.2], [40, 40, 1.5], (200, 3))]
    whole = v.Overlaps()
    v._obstacle_overlaps(X, Y, obstacles, 0.5, 1e-9, whole)
    assert X.size <= v.KD_BLOCK and whole.count > 100
    for block in (1, 7, 61, 1000):
        monkeypatch.setattr(v, "KD_BLOCK", block)
        parts = v.Overlaps()
        v._obstacle_overlaps(X, Y, obstacles, 0.5, 1e-9, parts)
        assert (parts.count, parts.first) == (whole.count, whole.first), block
