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
