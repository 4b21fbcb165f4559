//! Coverage planners on the known map: the deliberative end that AuRA pairs with its schemas. Each turns the
//! floor into a path of waypoints that sweeps it one swath at a time; `coverage_path` hands them out one by
//! one (to `plan_path` and `move_to_goal`), and what the path cannot reach is left to the reactive task.
//!
//! - **Boustrophedon** (Choset & Pignon 1997): rows of robot-centre positions one swath apart (a unit; row
//!   `j` at `y = j + 0.5` sweeps exactly the cells of row `j`), cut into the intervals where the robot fits;
//!   intervals of successive rows that overlap one to one form a cell of the decomposition, a new cell
//!   begins where the floor splits or joins (Choset's critical points, found on the rows). Each cell is
//!   swept back and forth; the cells are visited in a greedy short tour (the nearest unvisited cell's
//!   nearest corner next).
//! - **Spanning-tree coverage** (Gabriely & Rimon 2001): the floor in blocks of 2 x 2 cells; a block is free
//!   when the robot fits at its four cell centres and moves freely between them. A spanning tree of the free
//!   blocks (depth first from the robot's block) is circumnavigated counterclockwise, through every cell
//!   centre of every free block exactly once.

use super::known_map::NavGrid;
use cleansweep_world::{Vec2, World};

/// Which coverage planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planner {
    Boustrophedon = 0,
    SpanningTree = 1,
}

/// The waypoints of `kind`'s coverage path from `start`.
pub fn plan(world: &World, grid: &NavGrid, kind: Planner, start: Vec2) -> Vec<Vec2> {
    let raw = match kind {
        Planner::Boustrophedon => boustrophedon(world, grid, start),
        Planner::SpanningTree => spanning_tree(world, grid, start),
    };
    simplify(world, raw)
}

/// The length of a path through `waypoints` from `start` (what a perfect follower drives).
pub fn length(start: Vec2, waypoints: &[Vec2]) -> f64 {
    let mut at = start;
    let mut total = 0.0;
    for &w in waypoints {
        total += (w - at).norm();
        at = w;
    }
    total
}

/// Drop the waypoints that lie on the straight line between their neighbours (and repeats), where that
/// line is in plain view: a lane's end and the next cell's start on the same row, with an obstacle between
/// them, stay apart (merged, the follower would plan round the obstacle from the lane's start and miss
/// the lane).
fn simplify(world: &World, p: Vec<Vec2>) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = Vec::with_capacity(p.len());
    for q in p {
        if out.last().is_some_and(|&l| (l - q).norm2() < 1e-12) {
            continue;
        }
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            if (b - a).cross(q - b).abs() < 1e-9
                && (b - a).dot(q - b) > 0.0
                && world.sweep_clear(a, q, 0.0)
            {
                out.pop();
            }
        }
        out.push(q);
    }
    out
}

/// Whether a robot centred at `p` fits and stands on the floor every start reaches, and the planner's
/// search from there starts on it too (so every waypoint is reachable by `plan_path`).
fn floor(world: &World, grid: &NavGrid, p: Vec2) -> bool {
    world.robot_fits(p, 0.0) && grid.on_floor(p) && grid.nearest_is_floor(p)
}

/// Sampling step along a row (units).
const STEP: f64 = 0.1;

/// One row's intervals `[x0, x1]` of robot-centre positions on the floor.
fn row_intervals(world: &World, grid: &NavGrid, y: f64) -> Vec<(f64, f64)> {
    let r = world.robot_radius();
    let n = ((world.width() - 2.0 * r) / STEP).floor() as usize;
    let mut out = Vec::new();
    let mut open: Option<f64> = None;
    let mut last = r;
    for k in 0..=n {
        let x = r + k as f64 * STEP;
        let ok = floor(world, grid, Vec2::new(x, y));
        match (ok, open) {
            (true, None) => open = Some(x),
            (false, Some(a)) => {
                out.push((a, last));
                open = None;
            }
            _ => {}
        }
        if ok {
            last = x;
        }
    }
    if let Some(a) = open {
        out.push((a, last));
    }
    out
}

fn boustrophedon(world: &World, grid: &NavGrid, start: Vec2) -> Vec<Vec2> {
    let ny = world.height() as usize;
    // cells of the decomposition: lists of (y, x0, x1), one per row, in row order
    let mut cells: Vec<Vec<(f64, f64, f64)>> = Vec::new();
    // the cell each interval of the previous row belongs to
    let mut prev: Vec<((f64, f64), usize)> = Vec::new();
    for j in 0..ny {
        let y = j as f64 + 0.5;
        let row = row_intervals(world, grid, y);
        let overlaps = |a: (f64, f64), b: (f64, f64)| a.0 <= b.1 && b.0 <= a.1;
        let mut next = Vec::with_capacity(row.len());
        for &iv in &row {
            let above: Vec<usize> = (0..prev.len())
                .filter(|&k| overlaps(prev[k].0, iv))
                .collect();
            let one_to_one = above.len() == 1
                && row
                    .iter()
                    .filter(|&&o| overlaps(prev[above[0]].0, o))
                    .count()
                    == 1;
            let c = if one_to_one {
                prev[above[0]].1
            } else {
                cells.push(Vec::new());
                cells.len() - 1
            };
            cells[c].push((y, iv.0, iv.1));
            next.push((iv, c));
        }
        prev = next;
    }
    // a greedy tour: from where the robot is, the nearest corner of the nearest unvisited cell
    let corners = Corners::new(&cells);
    let mut done = vec![false; cells.len()];
    let mut at = start;
    let mut path = Vec::new();
    while let Some((c, up, mut left)) = corners.nearest(at, &done) {
        done[c] = true;
        let rows: Vec<(f64, f64, f64)> = if up {
            cells[c].clone()
        } else {
            cells[c].iter().rev().copied().collect()
        };
        for (y, x0, x1) in rows {
            let (a, b) = if left { (x0, x1) } else { (x1, x0) };
            path.push(Vec2::new(a, y));
            path.push(Vec2::new(b, y));
            left = !left;
        }
        at = *path.last().expect("a cell has a row");
    }
    path
}

/// The four corners of every cell (first or last row, left or right end), bucketed on a coarse grid, for the
/// tour's nearest-corner queries: a search costs the buckets near the robot, not the number of cells.
struct Corners {
    side: f64,
    nx: usize,
    ny: usize,
    /// Per bucket: (corner, cell, start from the first row, start at the left end).
    buckets: Vec<Vec<(Vec2, usize, bool, bool)>>,
}

impl Corners {
    const SIDE: f64 = 8.0;

    fn new(cells: &[Vec<(f64, f64, f64)>]) -> Corners {
        let mut all = Vec::new();
        for (c, rows) in cells.iter().enumerate() {
            let (first, last) = (rows[0], rows[rows.len() - 1]);
            for (up, row) in [(true, first), (false, last)] {
                for (left, x) in [(true, row.1), (false, row.2)] {
                    all.push((Vec2::new(x, row.0), c, up, left));
                }
            }
        }
        let w = all.iter().map(|a| a.0.x).fold(0.0, f64::max);
        let h = all.iter().map(|a| a.0.y).fold(0.0, f64::max);
        let (nx, ny) = ((w / Self::SIDE) as usize + 1, (h / Self::SIDE) as usize + 1);
        let mut buckets = vec![Vec::new(); nx * ny];
        for a in all {
            let (i, j) = ((a.0.x / Self::SIDE) as usize, (a.0.y / Self::SIDE) as usize);
            buckets[j.min(ny - 1) * nx + i.min(nx - 1)].push(a);
        }
        Corners {
            side: Self::SIDE,
            nx,
            ny,
            buckets,
        }
    }

    /// The nearest corner of a cell not yet done (ties to the lower cell): its cell and how to start it.
    fn nearest(&self, p: Vec2, done: &[bool]) -> Option<(usize, bool, bool)> {
        let (ci, cj) = (
            ((p.x / self.side).max(0.0) as usize).min(self.nx - 1),
            ((p.y / self.side).max(0.0) as usize).min(self.ny - 1),
        );
        let mut best: Option<(f64, usize, usize, bool, bool)> = None;
        let rings = self.nx.max(self.ny);
        for r in 0..=rings {
            // every corner in ring r is at least (r - 1) buckets away
            if best.is_some_and(|b| b.0.sqrt() < (r as f64 - 1.0) * self.side) {
                break;
            }
            for j in cj.saturating_sub(r)..=(cj + r).min(self.ny - 1) {
                for i in ci.saturating_sub(r)..=(ci + r).min(self.nx - 1) {
                    if i.abs_diff(ci) != r && j.abs_diff(cj) != r {
                        continue;
                    }
                    for &(q, c, up, left) in &self.buckets[j * self.nx + i] {
                        if done[c] {
                            continue;
                        }
                        let d = (q - p).norm2();
                        if best.is_none_or(|b| d < b.0 || (d == b.0 && c < b.1)) {
                            best = Some((d, c, c, up, left));
                        }
                    }
                }
            }
        }
        best.map(|b| (b.2, b.3, b.4))
    }
}

fn spanning_tree(world: &World, grid: &NavGrid, start: Vec2) -> Vec<Vec2> {
    let (bx, by) = (
        (world.width() / 2.0) as usize,
        (world.height() / 2.0) as usize,
    );
    // quadrants counterclockwise: SW, SE, NE, NW
    let corner = |i: usize, j: usize, q: usize| {
        let (dx, dy) = [(0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (0.5, 1.5)][q];
        Vec2::new(2.0 * i as f64 + dx, 2.0 * j as f64 + dy)
    };
    let free: Vec<bool> = (0..bx * by)
        .map(|k| {
            let (i, j) = (k % bx, k / bx);
            let c: Vec<Vec2> = (0..4).map(|q| corner(i, j, q)).collect();
            c.iter().all(|&p| floor(world, grid, p))
                && (0..4).all(|q| world.sweep_clear(c[q], c[(q + 1) % 4], 0.0))
        })
        .collect();
    // side s lies between quadrants s and s + 1; across it: south, east, north, west
    let across = |i: usize, j: usize, s: usize| -> Option<usize> {
        let (di, dj) = [(0i64, -1i64), (1, 0), (0, 1), (-1, 0)][s];
        let (a, b) = (i as i64 + di, j as i64 + dj);
        (a >= 0 && b >= 0 && (a as usize) < bx && (b as usize) < by)
            .then(|| b as usize * bx + a as usize)
    };
    // a spanning tree grown depth first from a block, with the moves between facing cells clear; returns
    // its blocks
    let grow = |root: usize, parent: &mut Vec<usize>, seen: &mut Vec<bool>| -> Vec<usize> {
        let mut stack = vec![root];
        seen[root] = true;
        let mut reached = Vec::new();
        while let Some(k) = stack.pop() {
            reached.push(k);
            let (i, j) = (k % bx, k / bx);
            for s in [1usize, 2, 3, 0] {
                if let Some(m) = across(i, j, s) {
                    if free[m]
                        && !seen[m]
                        && facing_clear(world, &corner, (i, j), (m % bx, m / bx), s)
                    {
                        seen[m] = true;
                        parent[m] = k;
                        stack.push(m);
                    }
                }
            }
        }
        reached
    };
    // the root: in the largest group of joined free blocks (a start among isolated blocks would cover
    // nothing), the block nearest the start
    let mut group = vec![usize::MAX; bx * by];
    let mut sizes = Vec::new();
    {
        let mut parent = vec![usize::MAX; bx * by];
        let mut seen = vec![false; bx * by];
        for k in 0..bx * by {
            if free[k] && !seen[k] {
                let reached = grow(k, &mut parent, &mut seen);
                for &m in &reached {
                    group[m] = sizes.len();
                }
                sizes.push(reached.len());
            }
        }
    }
    let Some(best) = (0..sizes.len()).max_by_key(|&g| (sizes[g], std::cmp::Reverse(g))) else {
        return Vec::new();
    };
    let root = (0..bx * by)
        .filter(|&k| group[k] == best)
        .min_by(|&a, &b| {
            let d = |k: usize| (corner(k % bx, k / bx, 0) + Vec2::new(0.5, 0.5) - start).norm2();
            d(a).total_cmp(&d(b)).then(a.cmp(&b))
        })
        .expect("a group has a block");
    let mut parent = vec![usize::MAX; bx * by];
    let mut seen = vec![false; bx * by];
    grow(root, &mut parent, &mut seen);
    // circumnavigate: enter a block at quadrant q_in, visit its quadrants counterclockwise; after quadrant
    // q, the side q may lead to a child (entered at quadrant q + 3, left at q + 2)
    let mut path = Vec::new();
    // (block, entry quadrant, how many quadrants done)
    let mut frames: Vec<(usize, usize, usize)> = vec![(root, 0, 0)];
    while let Some(&mut (k, q_in, ref mut n)) = frames.last_mut() {
        if *n == 4 {
            frames.pop();
            continue;
        }
        let q = (q_in + *n) % 4;
        *n += 1;
        let (i, j) = (k % bx, k / bx);
        path.push(corner(i, j, q));
        // side q, unless it is the parent's (the side before the entry quadrant)
        if k != root && q == (q_in + 3) % 4 {
            continue;
        }
        if let Some(m) = across(i, j, q) {
            if parent[m] == k {
                frames.push((m, (q + 3) % 4, 0));
            }
        }
    }
    path
}

/// Whether the moves between the facing cell centres of blocks `a` and `b` (across side `s` of `a`) are clear.
fn facing_clear(
    world: &World,
    corner: &dyn Fn(usize, usize, usize) -> Vec2,
    a: (usize, usize),
    b: (usize, usize),
    s: usize,
) -> bool {
    let (q0, q1) = (s, (s + 1) % 4);
    let (p0, p1) = ((q0 + 3) % 4, (q0 + 2) % 4);
    world.sweep_clear(corner(a.0, a.1, q0), corner(b.0, b.1, p0), 0.0)
        && world.sweep_clear(corner(a.0, a.1, q1), corner(b.0, b.1, p1), 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::shape::Wall;
    use cleansweep_world::Circle;

    fn covered(world: &World, path: &[Vec2]) -> f64 {
        // cells whose centre lies within half a unit of the path, over cells where a robot fits at the centre
        let (nx, ny) = world.cells();
        let (mut hit, mut all) = (0, 0);
        for j in 0..ny {
            for i in 0..nx {
                let c = Vec2::new(i as f64 + 0.5, j as f64 + 0.5);
                if !world.robot_fits(c, 0.0) {
                    continue;
                }
                all += 1;
                let near = path.windows(2).any(|w| {
                    cleansweep_world::geometry::segment_dist2(w[0], w[1], c) <= 0.25 + 1e-9
                });
                hit += usize::from(near);
            }
        }
        hit as f64 / all as f64
    }

    /// Every lane of the decomposition is a stretch of the path in plain view, so the follower drives it
    /// (a stretch out of view is planned round). A row with a circle in it is two cells' lanes: merged into
    /// one segment through the circle, the follower would go round by another row and miss both.
    #[test]
    fn every_lane_is_a_stretch_of_the_path_in_plain_view() {
        let circles = (0..12)
            .map(|k| Circle {
                x: 3.0 + (k % 4) as f64 * 4.5,
                y: 3.0 + (k / 4) as f64 * 4.5,
                r: 0.6 + (k % 3) as f64 * 0.3,
            })
            .collect();
        let w = World::new(18.0, 14.0, circles).unwrap();
        let g = NavGrid::build(&w, 0.5);
        let path = plan(&w, &g, Planner::Boustrophedon, Vec2::new(1.0, 1.0));
        let in_view: Vec<(f64, f64, f64)> = path
            .windows(2)
            .filter(|s| s[0].y == s[1].y && w.sweep_clear(s[0], s[1], 0.0))
            .map(|s| (s[0].y, s[0].x.min(s[1].x), s[0].x.max(s[1].x)))
            .collect();
        let mut lanes = 0;
        for j in 0..w.height() as usize {
            let y = j as f64 + 0.5;
            for (x0, x1) in row_intervals(&w, &g, y) {
                lanes += 1;
                // a lane of one point (a gap just as wide as the robot) is a waypoint
                let point =
                    x1 - x0 < 1e-9 && path.iter().any(|p| p.y == y && (p.x - x0).abs() < 1e-9);
                assert!(
                    point
                        || in_view
                            .iter()
                            .any(|&(ly, a, b)| ly == y && a <= x0 + 1e-9 && b >= x1 - 1e-9),
                    "the lane at y {y} from {x0} to {x1} is not driven in plain view"
                );
            }
        }
        assert!(lanes > 14, "{lanes} lanes");
    }

    #[test]
    fn both_planners_sweep_an_empty_room_and_the_boustrophedon_path_is_short() {
        let w = World::empty(12.0, 8.0).unwrap();
        let g = NavGrid::build(&w, 0.5);
        let start = Vec2::new(1.0, 1.0);
        let b = plan(&w, &g, Planner::Boustrophedon, start);
        assert!(covered(&w, &b) > 0.99, "{}", covered(&w, &b));
        // 8 rows of 11 units and 7 steps up: no detours
        assert!(
            length(start, &b) < 8.0 * 11.0 + 7.0 + 2.0,
            "{}",
            length(start, &b)
        );
        let s = plan(&w, &g, Planner::SpanningTree, start);
        // every cell centre of the 6 x 4 blocks, each once: 96 cells, each a unit apart
        assert!(covered(&w, &s) > 0.99, "{}", covered(&w, &s));
        assert!(length(start, &s) < 97.0, "{}", length(start, &s));
    }

    #[test]
    fn the_decomposition_goes_round_obstacles_and_through_doors() {
        let w = World::with_solids(
            20.0,
            10.0,
            vec![Circle {
                x: 5.0,
                y: 5.0,
                r: 1.5,
            }],
            vec![
                // a door 4 units wide (spanning-tree blocks of 2 x 2 need two lanes' room to pass)
                Wall {
                    points: vec![[12.0, 0.0], [12.0, 3.0]],
                    thickness: 0.3,
                },
                Wall {
                    points: vec![[12.0, 7.0], [12.0, 10.0]],
                    thickness: 0.3,
                },
            ],
            vec![],
        )
        .unwrap();
        let g = NavGrid::build(&w, 0.5);
        let b = plan(&w, &g, Planner::Boustrophedon, Vec2::new(1.0, 1.0));
        assert!(
            b.iter().all(|&p| w.robot_fits(p, 1e-9)),
            "every waypoint is where a robot fits"
        );
        assert!(covered(&w, &b) > 0.97, "{}", covered(&w, &b));
        assert!(
            b.iter().any(|p| p.x > 13.0),
            "the room beyond the door is swept"
        );
        let s = plan(&w, &g, Planner::SpanningTree, Vec2::new(1.0, 1.0));
        assert!(s.iter().any(|p| p.x > 13.0));
        // consecutive spanning-tree points are neighbours (a unit apart, never through a solid)
        for win in s.windows(2) {
            assert!(w.sweep_clear(win[0], win[1], 0.0), "{:?}", win);
        }
        assert!(covered(&w, &s) > 0.8, "{}", covered(&w, &s));
    }

    #[test]
    fn no_path_between_parts_is_answered_and_a_walled_off_start_still_covers_the_floor() {
        // a closed pocket in the lower left corner (walls all round it), the rest of the room open
        let w = World::with_solids(
            16.0,
            12.0,
            vec![],
            vec![Wall {
                points: vec![[0.0, 3.0], [3.0, 3.0], [3.0, 0.0]],
                thickness: 0.3,
            }],
            vec![],
        )
        .unwrap();
        let g = NavGrid::build(&w, 0.5);
        let mut scratch = crate::perceptual::known_map::Scratch::default();
        let inside = g.nearest_free(Vec2::new(1.2, 1.2)).unwrap();
        let outside = g.nearest_free(Vec2::new(10.0, 8.0)).unwrap();
        assert!(g.astar(&mut scratch, inside, outside).is_none());
        assert!(g
            .astar(
                &mut scratch,
                outside,
                g.nearest_free(Vec2::new(14.0, 2.0)).unwrap()
            )
            .is_some());
        // a robot asking from inside the pocket gets the open room's coverage
        let s = plan(&w, &g, Planner::SpanningTree, Vec2::new(1.2, 1.2));
        assert!(
            length(Vec2::new(1.2, 1.2), &s) > 100.0 && s.iter().all(|p| p.x > 3.0 || p.y > 3.0),
            "{}",
            s.len()
        );
        let b = plan(&w, &g, Planner::Boustrophedon, Vec2::new(1.2, 1.2));
        assert!(b.iter().all(|p| p.x > 3.0 || p.y > 3.0));
    }
}
