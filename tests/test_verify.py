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
