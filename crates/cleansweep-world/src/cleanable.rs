//! Which dirt cells can ever be cleaned, and from where.
//!
//! `SIMULATION.md`: a cell is *cleanable* when its centre lies outside every obstacle and within
//! `swath_width / 2 - 0.05` of some robot position reachable from the start. For each cleanable cell
//! we also keep the nearest such position, its **approach point**: driving the robot's centre there
//! cleans the cell, and detect-dirt gives it to move-to-goal as the goal (a cell centre itself may lie
//! inside an obstacle's inflated radius, where no robot can go).
//!
//! The nearest point of the robot's free space `C` (the wall box shrunk by the robot radius, minus the
//! obstacles grown by it) to a cell centre is exact: it is the centre itself, its projection onto one
//! boundary arc or wall line, or a corner where two boundary pieces meet; we try all of them.
//! Reachability from the start is a flood fill of `C` on a fine grid ([`Reach`]).

use crate::geometry::{circle_axis_line, circle_circle, Vec2};
use crate::world::World;
use fixedbitset::FixedBitSet;
use std::sync::Arc;

/// Tolerance of the cleanable test (`SIMULATION.md`): `swath_width / 2 - CLEANABLE_TOLERANCE`.
pub const CLEANABLE_TOLERANCE: f64 = 0.05;
const SLACK: f64 = 1e-9;

/// The positions reachable by the robot's centre from the starts, sampled on a grid of spacing `h`.
///
/// Free samples come from rasterising the grown obstacles (cost: their area, not samples x obstacles);
/// the fill links 4-neighbouring free samples. At `h = 0.125` a chord between neighbours strays at most
/// 0.002 units into a grown circle of radius 1, far below the generator's gaps. A sample is a bit (the
/// largest room, 4096 units square, has a billion), and the fill goes a row's run at a time.
#[derive(Clone, Debug)]
pub struct Reach {
    h: f64,
    nx: usize,
    ny: usize,
    free: FixedBitSet,
    mask: FixedBitSet,
    /// Every free position is reachable (a world connected by construction: no fill needed).
    everywhere: bool,
}

fn segment_free(local: &[(Vec2, f64)], a: Vec2, b: Vec2) -> bool {
    local.iter().all(|&(c, big_r)| {
        let reach = big_r - SLACK;
        crate::geometry::segment_dist2(a, b, c) >= reach * reach
    })
}

/// Whether the robot's centre can go straight from `a` to `b` (at most a couple of units apart)
/// without touching a circle of `local` or a wall's or polygon's edge.
fn path_clear(world: &World, local: &[(Vec2, f64)], a: Vec2, b: Vec2) -> bool {
    segment_free(local, a, b)
        && (world.edges().is_empty()
            || world
                .near_edges(a, (b - a).norm() + world.robot_radius())
                .all(|e| {
                    let reach = e.half + world.robot_radius() - SLACK;
                    e.dist2_to_segment(a, b) >= reach * reach
                }))
}

impl Reach {
    /// Flood fill of the free space from every start, on a grid of spacing `h`.
    pub fn from_starts(world: &World, starts: &[Vec2], h: f64) -> Reach {
        let nx = (world.width() / h).ceil() as usize;
        let ny = (world.height() / h).ceil() as usize;
        let (lo, hi) = world.centre_box();
        let at = |i: usize, j: usize| Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
        // the samples inside the box of centres: a run of columns in a run of rows
        let inside = |v: f64, lo: f64, hi: f64| v >= lo && v <= hi;
        let col_inside = |i: usize| inside(at(i, 0).x, lo.x, hi.x);
        let mut free = FixedBitSet::with_capacity(nx * ny);
        if let (Some(c0), Some(c1)) = ((0..nx).position(col_inside), (0..nx).rposition(col_inside))
        {
            for j in (0..ny).filter(|&j| inside(at(0, j).y, lo.y, hi.y)) {
                free.insert_range(j * nx + c0..j * nx + c1 + 1);
            }
        }
        let rr = world.robot_radius();
        for o in world.obstacles() {
            let big_r = o.r + rr;
            let i0 = (((o.x - big_r) / h).floor().max(0.0)) as usize;
            let j0 = (((o.y - big_r) / h).floor().max(0.0)) as usize;
            let i1 = ((((o.x + big_r) / h).ceil()) as usize).min(nx);
            let j1 = ((((o.y + big_r) / h).ceil()) as usize).min(ny);
            for j in j0..j1 {
                for i in i0..i1 {
                    if (at(i, j) - o.centre()).norm2() < big_r * big_r {
                        free.set(j * nx + i, false);
                    }
                }
            }
        }
        // walls' and polygons' edges grown by the robot radius, and the polygons' insides
        for e in world.edges() {
            let g = e.half + rr;
            let i0 = (((e.a.x.min(e.b.x) - g) / h).floor().max(0.0)) as usize;
            let j0 = (((e.a.y.min(e.b.y) - g) / h).floor().max(0.0)) as usize;
            let i1 = ((((e.a.x.max(e.b.x) + g) / h).ceil()) as usize).min(nx);
            let j1 = ((((e.a.y.max(e.b.y) + g) / h).ceil()) as usize).min(ny);
            for j in j0..j1 {
                for i in i0..i1 {
                    if e.dist2(at(i, j)) < g * g {
                        free.set(j * nx + i, false);
                    }
                }
            }
        }
        for poly in world.polygons() {
            let (lo, hi) = poly.bounds();
            let (x0, y0, x1, y1) = (lo.x, lo.y, hi.x, hi.y);
            for j in ((y0 / h).floor().max(0.0) as usize)..(((y1 / h).ceil() as usize).min(ny)) {
                for i in ((x0 / h).floor().max(0.0) as usize)..(((x1 / h).ceil() as usize).min(nx))
                {
                    if poly.contains(at(i, j)) {
                        free.set(j * nx + i, false);
                    }
                }
            }
        }
        let mut reach = Reach {
            h,
            nx,
            ny,
            free,
            mask: FixedBitSet::with_capacity(nx * ny),
            everywhere: false,
        };
        // the samples near each start that it sees directly, then every free sample joined to them
        let mut seeds = Vec::new();
        for &s in starts {
            let local = local_obstacles(world, s, 1.0);
            for (i, j) in reach.near(s) {
                if reach.free.contains(j * nx + i) && path_clear(world, &local, s, at(i, j)) {
                    seeds.push(j * nx + i);
                }
            }
        }
        reach.fill(seeds);
        reach
    }

    /// Mark every free sample 4-joined to a seed: each seed's run along its row at once, then the runs
    /// it touches in the rows above and below (the same samples as a fill one sample at a time, with a
    /// stack of a run per row touched instead of a sample per sample).
    fn fill(&mut self, mut stack: Vec<usize>) {
        let nx = self.nx;
        let open = |r: &Reach, k: usize| r.free.contains(k) && !r.mask.contains(k);
        while let Some(k) = stack.pop() {
            if !open(self, k) {
                continue;
            }
            let row = k - k % nx;
            let (mut l, mut r) = (k, k);
            while l > row && open(self, l - 1) {
                l -= 1;
            }
            while r + 1 < row + nx && open(self, r + 1) {
                r += 1;
            }
            self.mask.insert_range(l..r + 1);
            let rows = [
                (row >= nx).then(|| row - nx),
                (row + nx < self.free.len()).then_some(row + nx),
            ];
            for other in rows.into_iter().flatten() {
                let mut i = l;
                while i <= r {
                    let at = other + (i - row);
                    if open(self, at) {
                        stack.push(at);
                        // the rest of this run is filled from it
                        while i <= r && open(self, other + (i - row)) {
                            i += 1;
                        }
                    } else {
                        i += 1;
                    }
                }
            }
        }
    }

    /// For a world whose free space is connected by construction (the paper-room generator's rooms):
    /// every free position counts as reachable.
    pub fn everywhere() -> Reach {
        Reach {
            h: 1.0,
            nx: 0,
            ny: 0,
            free: FixedBitSet::new(),
            mask: FixedBitSet::new(),
            everywhere: true,
        }
    }

    /// Grid samples within two spacings of `p`.
    fn near(&self, p: Vec2) -> impl Iterator<Item = (usize, usize)> + '_ {
        let ci = (p.x / self.h - 0.5).round() as i64;
        let cj = (p.y / self.h - 0.5).round() as i64;
        (-2..=2i64)
            .flat_map(move |dj| (-2..=2i64).map(move |di| (ci + di, cj + dj)))
            .filter_map(move |(i, j)| {
                (i >= 0 && j >= 0 && (i as usize) < self.nx && (j as usize) < self.ny)
                    .then_some((i as usize, j as usize))
            })
    }

    /// Whether a position `p` is free and connected to a start (through a reachable sample it can see).
    /// `local` holds the grown obstacles near `p` (see [`local_obstacles`]).
    pub fn reaches(&self, world: &World, local: &[(Vec2, f64)], p: Vec2) -> bool {
        if !world.robot_fits(p, SLACK) {
            return false;
        }
        if self.everywhere {
            return true;
        }
        self.near(p).any(|(i, j)| {
            let s = Vec2::new((i as f64 + 0.5) * self.h, (j as f64 + 0.5) * self.h);
            self.mask.contains(j * self.nx + i) && path_clear(world, local, p, s)
        })
    }

    /// The reachable samples within `within` of `p`, in grid order.
    fn samples_near(&self, p: Vec2, within: f64) -> Vec<Vec2> {
        if self.everywhere {
            return Vec::new();
        }
        let h = self.h;
        let i0 = ((p.x - within) / h).floor().max(0.0) as usize;
        let j0 = ((p.y - within) / h).floor().max(0.0) as usize;
        let i1 = (((p.x + within) / h).ceil() as usize).min(self.nx);
        let j1 = (((p.y + within) / h).ceil() as usize).min(self.ny);
        let mut out = Vec::new();
        for j in j0..j1 {
            for i in i0..i1 {
                let s = Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
                if self.mask.contains(j * self.nx + i) && (s - p).norm() <= within {
                    out.push(s);
                }
            }
        }
        out
    }

    /// Number of reachable samples and of free samples (equal when the free space is connected).
    pub fn counts(&self) -> (usize, usize) {
        (self.mask.count_ones(..), self.free.count_ones(..))
    }
}

/// Whether a point lies inside a wall (within half its thickness of its line) or a solid polygon.
pub fn inside_wall_or_polygon(world: &World, p: Vec2) -> bool {
    !world.edges().is_empty()
        && (world
            .near_edges(p, 0.0)
            .any(|e| e.half > 0.0 && e.dist2(p) <= e.half * e.half)
            || world.inside_polygon(p))
}

/// The obstacles grown by the robot radius, as `(centre, grown radius)`, whose surface is within `within` of `p`.
pub fn local_obstacles(world: &World, p: Vec2, within: f64) -> Vec<(Vec2, f64)> {
    let rr = world.robot_radius();
    // (the short list of `p`'s unit square, when the reach is short enough for it: the same circles, in
    // the same order, as the room's x-strip gives after the test)
    world
        .near(p, rr + within)
        .filter(|o| (p - o.centre()).norm() < o.r + rr + within)
        .map(|o| (o.centre(), o.r + rr))
        .collect()
}

/// Where a robot's centre should go to clean the cell centred at `c` (the centre itself when it can stand
/// there; else the nearest reachable place within half a swath), or `None`: the cell is under a solid or
/// cannot be cleaned. `cands` is scratch room for the candidate places.
fn approach_point(world: &World, reach: &Reach, c: Vec2, cands: &mut Vec<Vec2>) -> Option<Vec2> {
    let limit = world.swath_width() / 2.0 - CLEANABLE_TOLERANCE;
    let (lo, hi) = world.centre_box();
    // (the short list of the cell's unit square holds every circle over its centre)
    if world
        .near(c, 0.0)
        .any(|o| (c - o.centre()).norm2() <= o.r * o.r)
        || inside_wall_or_polygon(world, c)
    {
        return None;
    }
    // most cells: the robot can stand on the centre itself
    let local_c = if reach.everywhere {
        Vec::new()
    } else {
        local_obstacles(world, c, 0.5)
    };
    if reach.reaches(world, &local_c, c) {
        return Some(c);
    }
    cands.clear();
    cands.push(c);
    cands.push(Vec2::new(c.x.clamp(lo.x, hi.x), c.y.clamp(lo.y, hi.y)));
    for corner in [lo, hi, Vec2::new(lo.x, hi.y), Vec2::new(hi.x, lo.y)] {
        cands.push(corner);
    }
    let near = local_obstacles(world, c, limit + 0.5);
    for (k, &(oc, big_r)) in near.iter().enumerate() {
        let d = c - oc;
        if d.norm2() > 0.0 {
            cands.push(oc + d.unit() * big_r);
        }
        for (v, vertical) in [(lo.x, true), (hi.x, true), (lo.y, false), (hi.y, false)] {
            cands.extend(circle_axis_line(oc, big_r, v, vertical));
        }
        for &(oc2, r2) in &near[k + 1..] {
            cands.extend(circle_circle(oc, big_r, oc2, r2));
        }
    }
    // walls' and polygons' edges: the nearest point of each grown edge, its grown ends'
    // crossings with the box lines, and (their boundary pieces being lines too) the free
    // samples of the reachability grid near the cell
    if !world.edges().is_empty() {
        let rr = world.robot_radius();
        for e in world.near_edges(c, limit + rr) {
            let q = e.nearest(c);
            let d = c - q;
            if d.norm2() > 0.0 {
                cands.push(q + d.unit() * (e.half + rr));
            }
            for end in [e.a, e.b] {
                for (v, vertical) in [(lo.x, true), (hi.x, true), (lo.y, false), (hi.y, false)] {
                    cands.extend(circle_axis_line(end, e.half + rr, v, vertical));
                }
            }
        }
        cands.extend(reach.samples_near(c, limit));
    }
    // nearest first; ties keep the earlier candidate, so the choice is deterministic
    let mut order: Vec<(f64, usize)> = cands
        .iter()
        .enumerate()
        .map(|(k, p)| ((*p - c).norm(), k))
        .filter(|(d, _)| *d <= limit)
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    order
        .iter()
        .map(|&(_, k)| cands[k])
        .find(|&p| reach.reaches(world, &near, p))
}

/// The cleanable cells of a world for a robot starting at `starts`, with each cell's approach point.
#[derive(Clone, Debug)]
pub struct Cleanable {
    pub nx: usize,
    pub ny: usize,
    /// Where the robot's centre should go to clean each cell (`None`: not cleanable). Shared with the
    /// run's dirt grid, which reads it too.
    pub approach: Approaches,
}

/// Each cell's approach point (`j * nx + i` for cell `(i, j)`), in 4 bytes a cell: most cells are cleaned
/// from their own centre, and only the points of the cells that hug a solid are kept as points. (As a
/// point per cell it took 24 bytes a cell, 25 MB in a 1024 x 1024 room.)
#[derive(Clone, Debug, PartialEq)]
pub struct Approaches {
    nx: usize,
    /// Per cell: [`Approaches::NONE`], [`Approaches::CENTRE`] or an index into `displaced`.
    code: Arc<[u32]>,
    displaced: Arc<[Vec2]>,
}

impl Approaches {
    /// Not cleanable.
    const NONE: u32 = u32::MAX;
    /// Cleaned from the cell's centre.
    const CENTRE: u32 = u32::MAX - 1;

    /// The approach points of the cells of a grid `nx` cells wide, in cell order.
    pub fn from_points(nx: usize, points: impl IntoIterator<Item = Option<Vec2>>) -> Approaches {
        let mut displaced = Vec::new();
        let code = points
            .into_iter()
            .enumerate()
            .map(|(k, a)| {
                let c = centre(nx, k);
                match a {
                    None => Approaches::NONE,
                    // (to the bit: a point that equals the centre is the centre)
                    Some(p) if [p.x.to_bits(), p.y.to_bits()] == [c.x.to_bits(), c.y.to_bits()] => {
                        Approaches::CENTRE
                    }
                    Some(p) => {
                        displaced.push(p);
                        u32::try_from(displaced.len() - 1)
                            .ok()
                            .filter(|&d| d < Approaches::CENTRE)
                            .expect("fewer displaced points than a grid has cells")
                    }
                }
            })
            .collect();
        Approaches {
            nx,
            code,
            displaced: displaced.into(),
        }
    }

    /// Where the robot's centre should go to clean `cell`, or `None` if it is not cleanable.
    #[inline]
    pub fn get(&self, cell: usize) -> Option<Vec2> {
        match self.code[cell] {
            Approaches::NONE => None,
            Approaches::CENTRE => Some(centre(self.nx, cell)),
            d => Some(self.displaced[d as usize]),
        }
    }

    #[inline]
    pub fn is_cleanable(&self, cell: usize) -> bool {
        self.code[cell] != Approaches::NONE
    }

    /// Cells, cleanable or not.
    pub fn len(&self) -> usize {
        self.code.len()
    }

    pub fn is_empty(&self) -> bool {
        self.code.is_empty()
    }

    /// Every cell's approach point, in cell order.
    pub fn iter(&self) -> impl Iterator<Item = Option<Vec2>> + '_ {
        (0..self.len()).map(|k| self.get(k))
    }

    /// Whether `other` is this very list, shared (not merely equal).
    pub fn is_shared_with(&self, other: &Approaches) -> bool {
        Arc::ptr_eq(&self.code, &other.code)
    }

    /// The heap bytes the list takes.
    pub fn bytes(&self) -> usize {
        self.code.len() * std::mem::size_of::<u32>()
            + self.displaced.len() * std::mem::size_of::<Vec2>()
    }
}

/// The centre of cell `k` of a grid `nx` cells wide (through `u32`: a grid has fewer than 2^32 cells, and
/// a 32-bit division is the quicker).
#[inline]
fn centre(nx: usize, k: usize) -> Vec2 {
    let (k, nx) = (k as u32, nx as u32);
    Vec2::new(f64::from(k % nx) + 0.5, f64::from(k / nx) + 0.5)
}

impl Cleanable {
    /// Cleanable cells for robots starting at `starts` (reachability by flood fill).
    pub fn compute(world: &World, starts: &[Vec2]) -> Cleanable {
        Cleanable::compute_with(world, &Reach::from_starts(world, starts, 0.125))
    }

    /// Cleanable cells given a reachability.
    pub fn compute_with(world: &World, reach: &Reach) -> Cleanable {
        let (nx, ny) = world.cells();
        let mut cands: Vec<Vec2> = Vec::new();
        let approach = Approaches::from_points(
            nx,
            (0..nx * ny).map(|k| approach_point(world, reach, centre(nx, k), &mut cands)),
        );
        Cleanable { nx, ny, approach }
    }

    #[inline]
    pub fn is_cleanable(&self, i: usize, j: usize) -> bool {
        self.approach.is_cleanable(j * self.nx + i)
    }

    pub fn count(&self) -> usize {
        (0..self.approach.len())
            .filter(|&k| self.approach.is_cleanable(k))
            .count()
    }

    /// Rows of `'1'`/`'0'` as in `world.json`: row `j` is the cells with `y` in `[j, j+1)`.
    pub fn rows(&self) -> Vec<String> {
        (0..self.ny)
            .map(|j| {
                (0..self.nx)
                    .map(|i| if self.is_cleanable(i, j) { '1' } else { '0' })
                    .collect()
            })
            .collect()
    }
}

/// The cleanable cells of the last few (world, starts) a process ran in, so that the runs of a sweep, an
/// environment's episodes or a loop of `cleansweep.run` in one world file compute them once. The flood
/// fill and the approach points are most of a run's set-up: in the `flat_busy`, about 5.4 M instructions of
/// the 6.2 M that building a run takes, against about 27 M for the time units of a `household` run.
///
/// A pure memo: an entry is served only for a world equal to its own (every field, its index included)
/// and the same starts to the bit, so a run gets the cells it would compute. Worlds of more than
/// [`Recent::MAX_CELLS`] cells are not kept (an entry holds its whole world, and a 1024 x 1024 room's
/// lists take tens of megabytes).
#[derive(Debug)]
pub struct Recent {
    /// Most recently used first.
    entries: Vec<(World, Vec<[u64; 2]>, Cleanable)>,
    capacity: usize,
}

impl Recent {
    /// The largest world (in cells) whose cells are kept: 256 x 256 units.
    pub const MAX_CELLS: usize = 1 << 16;

    pub const fn new(capacity: usize) -> Recent {
        Recent {
            entries: Vec::new(),
            capacity,
        }
    }

    /// The kept cells of `world` and `starts`, if any (moved to the front).
    pub fn recall(&mut self, world: &World, starts: &[Vec2]) -> Option<Cleanable> {
        let k = self.find(world, &bits(starts))?;
        let entry = self.entries.remove(k);
        let c = entry.2.clone();
        self.entries.insert(0, entry);
        Some(c)
    }

    /// Keep `c` as the cells of `world` and `starts` (the least recently used entry makes room; an entry of
    /// the same world and starts, kept by a run on another thread meanwhile, is replaced).
    pub fn keep(&mut self, world: &World, starts: &[Vec2], c: &Cleanable) {
        let (nx, ny) = world.cells();
        if self.capacity == 0 || nx * ny > Self::MAX_CELLS {
            return;
        }
        let key = bits(starts);
        if let Some(k) = self.find(world, &key) {
            self.entries.remove(k);
        }
        self.entries.truncate(self.capacity - 1);
        self.entries.insert(0, (world.clone(), key, c.clone()));
    }

    /// The entry of `world` and the starts `key`, if kept.
    fn find(&self, world: &World, key: &[[u64; 2]]) -> Option<usize> {
        self.entries
            .iter()
            .position(|(w, s, _)| s == key && w == world)
    }

    /// How many entries are kept.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// Starts as bits, so that two lists are the same only when every coordinate is the same double.
fn bits(starts: &[Vec2]) -> Vec<[u64; 2]> {
    starts
        .iter()
        .map(|s| [s.x.to_bits(), s.y.to_bits()])
        .collect()
}

/// The process's [`Recent`] (four entries), behind a lock: runs on several threads share it. The lock is
/// held to look up and to keep, never while computing.
static RECENT: std::sync::Mutex<Recent> = std::sync::Mutex::new(Recent::new(4));

impl Cleanable {
    /// [`Cleanable::compute`] through the process's memo of recent worlds (the same cells).
    pub fn compute_recalled(world: &World, starts: &[Vec2]) -> Cleanable {
        // (a lock poisoned by a panic elsewhere still holds a consistent list: entries are whole)
        let recalled = RECENT
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .recall(world, starts);
        if let Some(c) = recalled {
            return c;
        }
        let c = Cleanable::compute(world, starts);
        RECENT
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .keep(world, starts, &c);
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::paper_room;
    use crate::world::Circle;

    /// A room with one circle at `x`.
    fn room_with_circle_at(x: f64) -> World {
        World::new(12.0, 8.0, vec![Circle { x, y: 4.0, r: 1.5 }]).unwrap()
    }

    #[test]
    fn recent_serves_the_cells_of_the_same_world_and_starts_only() {
        let mut recent = Recent::new(2);
        let (w, s) = (room_with_circle_at(6.0), [Vec2::new(2.0, 2.0)]);
        assert!(recent.recall(&w, &s).is_none());
        let c = Cleanable::compute(&w, &s);
        recent.keep(&w, &s, &c);
        let again = recent
            .recall(&w.clone(), &s)
            .expect("the same world and starts");
        assert!(again.approach.is_shared_with(&c.approach));
        // another start (even in the same free space), or a world one circle apart, is not served
        assert!(recent.recall(&w, &[Vec2::new(2.0, 2.5)]).is_none());
        assert!(recent.recall(&w, &[Vec2::new(2.0, 2.0); 2]).is_none());
        let moved = room_with_circle_at(7.0);
        assert!(recent.recall(&moved, &s).is_none());
        // -0.0 and 0.0 are different starts to the memo (another double, possibly other cells)
        let zero = [Vec2::new(0.0, 2.0)];
        let minus_zero = [Vec2::new(-0.0, 2.0)];
        recent.keep(&w, &zero, &Cleanable::compute(&w, &zero));
        assert!(recent.recall(&w, &minus_zero).is_none());
    }

    #[test]
    fn recent_forgets_the_least_recently_used_and_keeps_no_big_world() {
        let mut recent = Recent::new(2);
        let s = [Vec2::new(2.0, 2.0)];
        let worlds: Vec<World> = [4.0, 6.0, 8.0].map(room_with_circle_at).into();
        for w in &worlds[..2] {
            recent.keep(w, &s, &Cleanable::compute(w, &s));
        }
        // keeping the same world and starts again replaces the entry
        recent.keep(&worlds[1], &s, &Cleanable::compute(&worlds[1], &s));
        assert_eq!(recent.len(), 2);
        // the first is used again, so the second is the one the third replaces
        assert!(recent.recall(&worlds[0], &s).is_some());
        recent.keep(&worlds[2], &s, &Cleanable::compute(&worlds[2], &s));
        assert_eq!(recent.len(), 2);
        assert!(recent.recall(&worlds[0], &s).is_some());
        assert!(recent.recall(&worlds[1], &s).is_none());
        assert!(recent.recall(&worlds[2], &s).is_some());
        // a room of more than MAX_CELLS cells is computed but not kept
        let big = World::empty(300.0, 300.0).unwrap();
        let at = [Vec2::new(5.0, 5.0)];
        let c = Cleanable::compute_with(&big, &Reach::everywhere());
        let mut fresh = Recent::new(2);
        fresh.keep(&big, &at, &c);
        assert!(fresh.is_empty());
        let mut none = Recent::new(0);
        none.keep(&worlds[0], &s, &Cleanable::compute(&worlds[0], &s));
        assert!(none.is_empty());
    }

    #[test]
    fn the_recalled_cells_are_the_computed_ones() {
        let w = room_with_circle_at(5.0);
        let s = [Vec2::new(1.0, 1.0)];
        let want = Cleanable::compute(&w, &s);
        for _ in 0..3 {
            let got = Cleanable::compute_recalled(&w, &s);
            assert_eq!((got.nx, got.ny), (want.nx, want.ny));
            assert_eq!(got.approach, want.approach);
        }
    }

    #[test]
    fn empty_room_is_all_cleanable() {
        let w = World::empty(8.0, 6.0).unwrap();
        let c = Cleanable::compute(&w, &[Vec2::new(4.0, 3.0)]);
        assert_eq!(c.count(), 48);
        // a corner cell is cleaned from the corner of the centre box
        assert_eq!(c.approach.get(0), Some(Vec2::new(0.5, 0.5)));
    }

    #[test]
    fn approaches_give_back_every_point_to_the_bit_in_four_bytes_a_cell() {
        // a room with circles and walls: cells under solids, cells cleaned from their centre, and cells
        // that hug a solid, cleaned from a displaced point
        let w = World::with_solids(
            20.0,
            12.0,
            vec![
                Circle {
                    x: 5.0,
                    y: 5.0,
                    r: 1.2,
                },
                Circle {
                    x: 14.3,
                    y: 7.7,
                    r: 2.1,
                },
            ],
            vec![crate::shape::Wall {
                points: vec![[9.0, 0.0], [9.0, 8.0]],
                thickness: 0.3,
            }],
            Vec::new(),
        )
        .unwrap();
        let c = Cleanable::compute(&w, &[Vec2::new(1.0, 1.0)]);
        let (nx, ny) = w.cells();
        let reach = Reach::from_starts(&w, &[Vec2::new(1.0, 1.0)], 0.125);
        let mut cands = Vec::new();
        let points: Vec<Option<Vec2>> = (0..nx * ny)
            .map(|k| approach_point(&w, &reach, centre(nx, k), &mut cands))
            .collect();
        let back: Vec<Option<Vec2>> = c.approach.iter().collect();
        let bits = |v: &[Option<Vec2>]| -> Vec<Option<[u64; 2]>> {
            v.iter()
                .map(|a| a.map(|p| [p.x.to_bits(), p.y.to_bits()]))
                .collect()
        };
        assert_eq!(bits(&back), bits(&points));
        let none = points.iter().filter(|a| a.is_none()).count();
        let displaced = points
            .iter()
            .enumerate()
            .filter(|(k, a)| a.is_some_and(|p| p != centre(nx, *k)))
            .count();
        assert!(
            none > 0 && displaced > 0 && displaced < nx * ny / 4,
            "{none} {displaced}"
        );
        assert_eq!(c.approach.bytes(), 4 * nx * ny + 16 * displaced);
        assert_eq!(c.count(), nx * ny - none);
    }

    #[test]
    fn cells_inside_and_hugging_obstacles() {
        let w = World::new(
            10.0,
            10.0,
            vec![Circle {
                x: 5.0,
                y: 5.0,
                r: 1.2,
            }],
        )
        .unwrap();
        let c = Cleanable::compute(&w, &[Vec2::new(1.0, 1.0)]);
        // centre (5.5, 5.5) is inside the obstacle
        assert!(!c.is_cleanable(5, 5));
        // centre (6.5, 5.5): 1.58 from the obstacle's centre, the robot can get to 1.7: 0.12 away
        assert!(c.is_cleanable(6, 5));
        let p = c.approach.get(5 * 10 + 6).unwrap();
        assert!(((p - Vec2::new(5.0, 5.0)).norm() - 1.7).abs() < 1e-9);
    }

    #[test]
    fn walled_off_pocket_is_not_cleanable() {
        // two big circles seal the left column of a thin room
        let w = World::new(
            12.0,
            3.0,
            vec![
                Circle {
                    x: 3.0,
                    y: 0.0,
                    r: 1.6,
                },
                Circle {
                    x: 3.0,
                    y: 3.0,
                    r: 1.6,
                },
            ],
        )
        .unwrap();
        let c = Cleanable::compute(&w, &[Vec2::new(9.0, 1.5)]);
        assert!(!c.is_cleanable(0, 1));
        assert!(c.is_cleanable(8, 1));
        let c2 = Cleanable::compute(&w, &[Vec2::new(0.8, 1.5)]);
        assert!(c2.is_cleanable(0, 1));
        assert!(!c2.is_cleanable(8, 1));
    }

    /// The fill a run at a time marks exactly the samples a fill one sample at a time does: rooms of
    /// random circles (pockets cut off, several parts), from one start and from two.
    #[test]
    fn the_fill_by_runs_marks_what_a_fill_by_samples_does() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut cut_off = 0;
        for round in 0..12 {
            let circles = (0..40)
                .map(|_| Circle {
                    x: rng.random_range(0.0..24.0),
                    y: rng.random_range(0.0..16.0),
                    r: rng.random_range(0.2..2.0),
                })
                .collect();
            let w = World::new(24.0, 16.0, circles).unwrap();
            let starts: Vec<Vec2> = (0..1 + round % 2)
                .map(|_| loop {
                    let p = Vec2::new(rng.random_range(1.0..23.0), rng.random_range(1.0..15.0));
                    if w.robot_fits(p, SLACK) {
                        break p;
                    }
                })
                .collect();
            let reach = Reach::from_starts(&w, &starts, 0.125);
            // the plain fill, from the same seeds (the runs' fill's marks near each start that it sees)
            let (nx, ny) = (reach.nx, reach.ny);
            let mut mask = vec![false; nx * ny];
            let mut stack: Vec<usize> = Vec::new();
            for &s in &starts {
                let local = local_obstacles(&w, s, 1.0);
                for (i, j) in reach.near(s) {
                    let p = Vec2::new((i as f64 + 0.5) * 0.125, (j as f64 + 0.5) * 0.125);
                    if reach.free.contains(j * nx + i) && path_clear(&w, &local, s, p) {
                        stack.push(j * nx + i);
                    }
                }
            }
            while let Some(k) = stack.pop() {
                if mask[k] || !reach.free.contains(k) {
                    continue;
                }
                mask[k] = true;
                let (i, j) = (k % nx, k / nx);
                if i > 0 {
                    stack.push(k - 1);
                }
                if i + 1 < nx {
                    stack.push(k + 1);
                }
                if j > 0 {
                    stack.push(k - nx);
                }
                if j + 1 < ny {
                    stack.push(k + nx);
                }
            }
            let by_runs: Vec<bool> = (0..nx * ny).map(|k| reach.mask.contains(k)).collect();
            assert_eq!(by_runs, mask, "round {round}");
            let (reached, free) = reach.counts();
            assert!(
                reached > 0 && reached <= free,
                "round {round}: {reached} of {free}"
            );
            cut_off += usize::from(reached < free);
        }
        assert!(
            cut_off >= 3,
            "only {cut_off} rooms with free samples cut off from the starts"
        );
    }

    #[test]
    fn connected_shortcut_agrees_with_the_fill_on_paper_rooms() {
        for seed in 0..5 {
            let w = paper_room(seed);
            let filled = Cleanable::compute(&w, &[Vec2::new(0.5 + 1e-6, 0.5 + 1e-6)]);
            let assumed = Cleanable::compute_with(&w, &Reach::everywhere());
            assert_eq!(filled.approach, assumed.approach, "seed {seed}");
        }
    }

    #[test]
    fn paper_rooms_are_connected() {
        for seed in 0..10 {
            let w = paper_room(seed);
            let r = Reach::from_starts(&w, &[Vec2::new(0.5 + 1e-6, 0.5 + 1e-6)], 0.125);
            let (reached, free) = r.counts();
            assert_eq!(reached, free, "seed {seed}");
        }
    }
}
