//! The known map: what AuRA's deliberative layer reasons over, built once per run and shared by every
//! schema and agent that asks (the planner, detect-dirt's search by path). It is a pure function of the
//! world (and of the run's cleanable cells), so sharing it changes no result.
//!
//! - [`NavGrid`]: the positions a robot's centre fits, on a grid, with A* between two of them and a
//!   Dijkstra search for the nearest cell that satisfies a test; integer step costs (1000 straight, 1414
//!   diagonal) keep both the same on every machine.
//! - [`DirtIndex`]: for each grid cell, the dirt cells whose approach point is nearest to it, so that a
//!   search over the grid finds dirt by the length of the path to it.

use cleansweep_world::{DirtGrid, Vec2, World};
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::{Arc, Mutex};

/// How far a grid's free cell keeps from every solid, beyond the robot's radius (units).
pub const MARGIN: f64 = 0.05;
/// The finest grid [`KnownMap::floor_grid`] tries: the cleanable mask's spacing.
pub const FINEST: f64 = 0.125;
/// The most cells of a grid [`KnownMap::floor_grid`] builds finer than asked (a 512 x 512 room at 0.25).
pub const MAX_FLOOR_CELLS: f64 = (1u64 << 22) as f64;

/// Whether `cut` cleanable cells out of `cleanable` cut off by a grid are a room's worth, not slivers:
/// more than 8 cells (a closet of 2 m² at the default scale is 17), and more than a thousandth of the
/// floor (a 1024 x 1024 paper room has a few hundred slivers).
pub fn cuts_off_a_room(cut: usize, cleanable: usize) -> bool {
    cut > 8 && cut * 1000 > cleanable
}

/// The run's known map: nav grids per spacing and their dirt indexes, and the coverage planners' paths,
/// made on first use.
#[derive(Debug, Default)]
pub struct KnownMap {
    grids: Mutex<Vec<(u64, Arc<NavGrid>)>>,
    /// The grids the planner and detect-dirt search, by the spacing asked for ([`KnownMap::floor_grid`]).
    floors: Mutex<Vec<(u64, Arc<NavGrid>)>>,
    dirt: Mutex<Vec<(u64, Arc<DirtIndex>)>>,
    coverage: Mutex<Vec<(u64, Arc<Vec<Vec2>>)>>,
    /// Where the coverage paths start: the first robot's start, so that the path does not depend on which
    /// robot (or thread) asks first.
    anchor: Option<Vec2>,
}

impl KnownMap {
    /// A known map whose coverage paths are planned from `anchor` (a run's first start).
    pub fn anchored(anchor: Vec2) -> KnownMap {
        KnownMap {
            anchor: Some(anchor),
            ..KnownMap::default()
        }
    }

    /// The nav grid of `world` at `spacing`.
    pub fn grid(&self, world: &World, spacing: f64) -> Arc<NavGrid> {
        let key = spacing.to_bits();
        let mut g = self
            .grids
            .lock()
            .expect("the known map's lock is never poisoned");
        if let Some((_, grid)) = g.iter().find(|(k, _)| *k == key) {
            return grid.clone();
        }
        let grid = Arc::new(NavGrid::build(world, spacing));
        g.push((key, grid.clone()));
        grid
    }

    /// The nav grid the planner and detect-dirt search, at `spacing`: [`KnownMap::grid`], unless that grid
    /// cuts a room off the floor the robots reach. Its cells keep a margin from every solid and lie
    /// `spacing` apart, so a door or gap that a robot passes with less room than that (a narrow door in a
    /// thick wall) may have no free cell in it, and a room beyond it is cleanable (the cleanable mask
    /// samples exact fits eight to a unit) but out of every plan's reach. So the cleanable cells whose
    /// approach point (`dirt`) lies by no free cell of the grid's largest part are counted; when they are
    /// a room's worth ([`cuts_off_a_room`]), grids of half the spacing with no margin are tried, down to the
    /// mask's own spacing ([`FINEST`]) and at most [`MAX_FLOOR_CELLS`] cells, until one is not. A few
    /// slivers between obstacles do not count (the paper's room has one or two; detect-dirt's straight
    /// search still finds their dirt). Most worlds keep the grid at `spacing`, so their runs are those
    /// of [`KnownMap::grid`].
    pub fn floor_grid(&self, world: &World, dirt: &DirtGrid, spacing: f64) -> Arc<NavGrid> {
        let key = spacing.to_bits();
        let mut floors = self
            .floors
            .lock()
            .expect("the known map's lock is never poisoned");
        if let Some((_, grid)) = floors.iter().find(|(k, _)| *k == key) {
            return grid.clone();
        }
        let mut grid = self.grid(world, spacing);
        let mut h = spacing;
        while h > FINEST && cuts_off_a_room(grid.cut_off(dirt), dirt.cleanable_cells()) {
            let finer = (h / 2.0).max(FINEST);
            let cells = (world.width() / finer) * (world.height() / finer);
            if cells > MAX_FLOOR_CELLS {
                break;
            }
            h = finer;
            grid = Arc::new(NavGrid::build_with(world, h, world.robot_radius(), 0.0));
        }
        floors.push((key, grid.clone()));
        grid
    }

    /// The coverage path of planner `kind` (see [`super::coverage`]), planned on first use from the anchor
    /// (without one, from `start`, the asker's place): one path per run, which every robot that asks
    /// follows.
    pub fn coverage(
        &self,
        world: &World,
        kind: super::coverage::Planner,
        start: Vec2,
    ) -> Arc<Vec<Vec2>> {
        let key = kind as u64;
        let mut c = self
            .coverage
            .lock()
            .expect("the known map's lock is never poisoned");
        if let Some((_, p)) = c.iter().find(|(k, _)| *k == key) {
            return p.clone();
        }
        let grid = self.grid(world, 0.5);
        let from = self.anchor.unwrap_or(start);
        let path = Arc::new(super::coverage::plan(world, &grid, kind, from));
        c.push((key, path.clone()));
        path
    }

    /// Which grid cell each dirt cell is cleaned from, at `spacing`.
    pub fn dirt_index(&self, world: &World, dirt: &DirtGrid, spacing: f64) -> Arc<DirtIndex> {
        let key = spacing.to_bits();
        {
            let d = self
                .dirt
                .lock()
                .expect("the known map's lock is never poisoned");
            if let Some((_, idx)) = d.iter().find(|(k, _)| *k == key) {
                return idx.clone();
            }
        }
        let grid = self.floor_grid(world, dirt, spacing);
        let idx = Arc::new(DirtIndex::build(&grid, dirt));
        self.dirt
            .lock()
            .expect("the known map's lock is never poisoned")
            .push((key, idx.clone()));
        idx
    }
}

/// Working memory of the searches over a [`NavGrid`], so that a search costs what it visits, not the
/// grid's size: a cell's cost and parent are valid only when its stamp is the current search's. What a
/// search finds never depends on what an earlier one left, so the robots of a thread share one per grid
/// size ([`with_scratch`]) rather than each keeping a grid's worth.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    /// By cell, together so that a step's look at a cell reads one line of memory.
    cells: Vec<Seen>,
    now: u32,
    /// The open list of [`NavGrid::nearest_by_path`], kept for its memory.
    open: BinaryHeap<Reverse<Packed>>,
}

/// A cell as a search has seen it: its cost and parent, valid when `stamp` is the search's.
#[derive(Clone, Copy, Debug)]
struct Seen {
    g: u64,
    came: u32,
    stamp: u32,
}

thread_local! {
    /// Each thread's scratches, by the number of cells of the grid they search, the latest used last.
    static SCRATCH: RefCell<Vec<(usize, Scratch)>> = const { RefCell::new(Vec::new()) };
}

/// How many grid sizes a thread keeps a scratch for (a run searches one or two; a process running many
/// worlds one after another keeps only the latest).
const SCRATCH_SIZES: usize = 3;

/// Run `f` with this thread's scratch for searches of `grid` (one search at a time on a thread).
pub fn with_scratch<R>(grid: &NavGrid, f: impl FnOnce(&mut Scratch) -> R) -> R {
    let n = grid.nx * grid.ny;
    SCRATCH.with(|all| {
        let mut all = all.borrow_mut();
        if all.last().is_none_or(|(m, _)| *m != n) {
            let kept = match all.iter().position(|(m, _)| *m == n) {
                Some(k) => all.remove(k),
                None => {
                    if all.len() == SCRATCH_SIZES {
                        all.remove(0);
                    }
                    (n, Scratch::default())
                }
            };
            all.push(kept);
        }
        let (_, scratch) = all.last_mut().expect("just kept");
        f(scratch)
    })
}

impl Scratch {
    /// Start a search over `n` cells.
    fn begin(&mut self, n: usize) {
        if self.cells.len() != n || self.now == u32::MAX {
            let unseen = Seen {
                g: u64::MAX,
                came: u32::MAX,
                stamp: 0,
            };
            self.cells = vec![unseen; n];
            self.now = 0;
        }
        self.now += 1;
    }
    #[inline]
    fn g(&self, k: usize) -> u64 {
        let c = self.cells[k];
        if c.stamp == self.now {
            c.g
        } else {
            u64::MAX
        }
    }
    #[inline]
    fn set(&mut self, k: usize, g: u64, came: usize) {
        self.cells[k] = Seen {
            g,
            came: came as u32,
            stamp: self.now,
        };
    }
}

/// Per nav-grid cell, the dirt cells whose approach point lies nearest to it (compressed rows:
/// `start[k]..start[k + 1]` indexes `cells`, in increasing cell order).
#[derive(Debug)]
pub struct DirtIndex {
    start: Vec<u32>,
    cells: Vec<u32>,
}

impl DirtIndex {
    fn build(grid: &NavGrid, dirt: &DirtGrid) -> DirtIndex {
        let n = grid.nx * grid.ny;
        let (nx, ny) = dirt.size();
        let mut node_of: Vec<(u32, u32)> = Vec::new();
        for cell in 0..nx * ny {
            if let Some(a) = dirt.approach(cell) {
                if let Some(k) = grid.nearest_on_floor(a) {
                    node_of.push((k as u32, cell as u32));
                }
            }
        }
        node_of.sort_unstable();
        let mut start = vec![0u32; n + 1];
        for &(k, _) in &node_of {
            start[k as usize + 1] += 1;
        }
        for k in 0..n {
            start[k + 1] += start[k];
        }
        DirtIndex {
            start,
            cells: node_of.into_iter().map(|(_, c)| c).collect(),
        }
    }

    /// The dirt cells cleaned from grid cell `k`, in increasing order.
    pub fn cells(&self, k: usize) -> &[u32] {
        &self.cells[self.start[k] as usize..self.start[k + 1] as usize]
    }
}

/// The positions a robot's centre fits, on a grid of spacing `h` (cell `(i, j)` centred at
/// `((i + 0.5) h, (j + 0.5) h)`).
#[derive(Debug)]
pub struct NavGrid {
    h: f64,
    nx: usize,
    ny: usize,
    free: Vec<bool>,
    /// Each cell's steps to its neighbours, worked out once: bit `b` is set when the step [`STEPS`]`[b]`
    /// leads to a free cell (a diagonal only where both cells beside it are free too). The searches
    /// step through these bits instead of testing the grid's edges and cells at every step.
    ways: Vec<u8>,
    /// Each free cell's connected part (8-connected as the searches step), `u32::MAX` for the others,
    /// and the largest part: the floor, apart from slivers the grid's sampling cuts off.
    part: Vec<u32>,
    main: u32,
}

impl NavGrid {
    pub fn build(world: &World, h: f64) -> NavGrid {
        Self::build_for(world, h, world.robot_radius())
    }

    /// The grid of the positions where a disc of radius `r` fits with [`MARGIN`] to spare (people and pets
    /// plan on one).
    pub fn build_for(world: &World, h: f64, r: f64) -> NavGrid {
        Self::build_with(world, h, r, MARGIN)
    }

    /// The grid of the positions where a disc of radius `r` fits with `margin` to spare.
    pub fn build_with(world: &World, h: f64, r: f64, margin: f64) -> NavGrid {
        let nx = (world.width() / h).floor() as usize;
        let ny = (world.height() / h).floor() as usize;
        let free = world.fits_grid(h, r, -margin);
        let mut g = NavGrid {
            h,
            nx,
            ny,
            ways: ways(nx, ny, &free),
            free,
            part: vec![u32::MAX; nx * ny],
            main: 0,
        };
        g.label_parts();
        g
    }

    /// Label the connected parts of the free cells and find the largest (the lowest label of equals).
    fn label_parts(&mut self) {
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        let mut part = std::mem::take(&mut self.part);
        for start in 0..self.nx * self.ny {
            if !self.free[start] || part[start] != u32::MAX {
                continue;
            }
            let label = sizes.len() as u32;
            let mut size = 0usize;
            part[start] = label;
            stack.push(start);
            // a diagonal step needs both cells beside it free, so the parts are those of the four
            // straight steps (the low four bits of a cell's ways)
            let (nx, ways) = (self.nx as isize, &self.ways);
            while let Some(k) = stack.pop() {
                size += 1;
                let mut straight = ways[k] & 0b1111;
                while straight != 0 {
                    let (di, dj, _) = STEPS[straight.trailing_zeros() as usize];
                    straight &= straight - 1;
                    let m = (k as isize + di as isize + dj as isize * nx) as usize;
                    if part[m] == u32::MAX {
                        part[m] = label;
                        stack.push(m);
                    }
                }
            }
            sizes.push(size);
        }
        self.part = part;
        self.main = (0..sizes.len())
            .max_by_key(|&l| (sizes[l], std::cmp::Reverse(l)))
            .unwrap_or(0) as u32;
    }

    /// [`NavGrid::nearest_free`] among the cells of the largest part (any free cell when none is near).
    pub fn nearest_on_floor(&self, p: Vec2) -> Option<usize> {
        self.nearest_where(p, |k| self.part[k] == self.main)
            .or_else(|| self.nearest_free(p))
    }

    /// Whether `p` is on the floor every start reaches: a free cell of the largest part has its centre within
    /// one spacing of it (a robot against a wall stands between cell centres).
    pub fn on_floor(&self, p: Vec2) -> bool {
        let (ci, cj) = self.cell(p);
        (-1i64..=1).any(|dj| {
            (-1i64..=1).any(|di| {
                let (i, j) = (ci as i64 + di, cj as i64 + dj);
                if i < 0 || j < 0 || i as usize >= self.nx || j as usize >= self.ny {
                    return false;
                }
                let k = j as usize * self.nx + i as usize;
                self.free[k]
                    && self.part[k] == self.main
                    && (Self::at(self.h, i as usize, j as usize) - p).norm2() <= self.h * self.h
            })
        })
    }

    /// How many cleanable cells have an approach point (a place a robot reaches, `dirt`) that is not on
    /// the floor and whose nearest free cell is not there either: the floor the grid cuts off.
    pub fn cut_off(&self, dirt: &DirtGrid) -> usize {
        let (nx, ny) = dirt.size();
        (0..nx * ny)
            .filter(|&cell| {
                dirt.approach(cell)
                    .is_some_and(|a| !(self.on_floor(a) || self.nearest_is_floor(a)))
            })
            .count()
    }

    /// Whether the free cell nearest to `p` (the one a search from or to `p` starts at) is on the floor:
    /// then a path joins `p` to every other such point.
    pub fn nearest_is_floor(&self, p: Vec2) -> bool {
        self.nearest_free(p)
            .is_some_and(|k| self.part[k] == self.main)
    }

    pub fn at(h: f64, i: usize, j: usize) -> Vec2 {
        Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h)
    }

    pub fn cell(&self, p: Vec2) -> (usize, usize) {
        let i = ((p.x / self.h) as usize).min(self.nx.saturating_sub(1));
        let j = ((p.y / self.h) as usize).min(self.ny.saturating_sub(1));
        (i, j)
    }

    /// The free cell nearest to `p` (rings of growing size; ties go to the lower index).
    pub fn nearest_free(&self, p: Vec2) -> Option<usize> {
        self.nearest_where(p, |k| self.free[k])
    }

    /// The cell nearest to `p` (within 8 rings) that `ok` accepts; ties go to the lower index.
    fn nearest_where(&self, p: Vec2, ok: impl Fn(usize) -> bool) -> Option<usize> {
        let (ci, cj) = self.cell(p);
        for r in 0..8i64 {
            let mut best: Option<(f64, usize)> = None;
            for dj in -r..=r {
                for di in -r..=r {
                    if di.abs() != r && dj.abs() != r {
                        continue;
                    }
                    let (i, j) = (ci as i64 + di, cj as i64 + dj);
                    if i < 0 || j < 0 || i as usize >= self.nx || j as usize >= self.ny {
                        continue;
                    }
                    let k = j as usize * self.nx + i as usize;
                    if ok(k) {
                        let d = (Self::at(self.h, i as usize, j as usize) - p).norm2();
                        if best.is_none_or(|(bd, bk)| d < bd || (d == bd && k < bk)) {
                            best = Some((d, k));
                        }
                    }
                }
            }
            if let Some((_, k)) = best {
                return Some(k);
            }
        }
        None
    }

    /// A shortest 8-connected path of free cells from `from` to `to` (diagonal steps only where both
    /// orthogonal neighbours are free), as cell centres; integer costs keep it the same on every machine.
    pub fn astar(&self, scratch: &mut Scratch, from: usize, to: usize) -> Option<Vec<Vec2>> {
        // free cells of different parts (labelled by the same steps) have no path between them: say so
        // without searching the whole part (the same answer, at once)
        let (pa, pb) = (self.part[from], self.part[to]);
        if pa != u32::MAX && pb != u32::MAX && pa != pb {
            return None;
        }
        let (tx, ty) = ((to % self.nx) as i64, (to / self.nx) as i64);
        let h = |k: usize| {
            let (dx, dy) = (
                ((k % self.nx) as i64 - tx).abs(),
                ((k / self.nx) as i64 - ty).abs(),
            );
            (1000 * dx.max(dy) + 414 * dx.min(dy)) as u64
        };
        scratch.begin(self.nx * self.ny);
        let mut open = BinaryHeap::new();
        scratch.set(from, 0, usize::MAX);
        open.push(Reverse((h(from), 0u64, from)));
        while let Some(Reverse((_, gk, k))) = open.pop() {
            if k == to {
                let mut path = vec![k];
                while path[path.len() - 1] != from {
                    path.push(scratch.cells[path[path.len() - 1]].came as usize);
                }
                path.reverse();
                return Some(
                    path.iter()
                        .map(|&c| Self::at(self.h, c % self.nx, c / self.nx))
                        .collect(),
                );
            }
            if gk > scratch.g(k) {
                continue;
            }
            for (m, cost) in self.steps(k) {
                let gm = gk + cost;
                if gm < scratch.g(m) {
                    scratch.set(m, gm, k);
                    open.push(Reverse((gm + h(m), gm, m)));
                }
            }
        }
        None
    }
}

impl NavGrid {
    /// The free cell nearest to `from` by path (Dijkstra, 8-connected as [`NavGrid::astar`]) that `found`
    /// accepts, searching no farther than `limit` units; ties go to the lower cell index. With it, whether
    /// the limit cut the search short (`false`: every cell reachable from `from` was looked at).
    pub fn nearest_by_path(
        &self,
        scratch: &mut Scratch,
        from: usize,
        limit: f64,
        found: impl FnMut(usize) -> bool,
    ) -> (Option<usize>, bool) {
        if self.nx * self.ny <= 1 << Packed::CELL_BITS {
            let mut open = std::mem::take(&mut scratch.open);
            open.clear();
            let answer = self.nearest_by_path_with(scratch, &mut open, from, limit, found);
            scratch.open = open;
            answer
        } else {
            self.nearest_by_path_with::<(u64, usize)>(
                scratch,
                &mut BinaryHeap::new(),
                from,
                limit,
                found,
            )
        }
    }

    /// [`NavGrid::nearest_by_path`] with the open list's entries of type `E`.
    fn nearest_by_path_with<E: Open>(
        &self,
        scratch: &mut Scratch,
        open: &mut BinaryHeap<Reverse<E>>,
        from: usize,
        limit: f64,
        mut found: impl FnMut(usize) -> bool,
    ) -> (Option<usize>, bool) {
        let most = (limit / self.h * 1000.0).min(u64::MAX as f64 / 2.0) as u64;
        scratch.begin(self.nx * self.ny);
        let mut cut = false;
        scratch.set(from, 0, usize::MAX);
        open.push(Reverse(E::of(0, from)));
        while let Some(Reverse(e)) = open.pop() {
            let (gk, k) = e.parts();
            if gk > scratch.g(k) {
                continue;
            }
            if found(k) {
                return (Some(k), cut);
            }
            for (m, cost) in self.steps(k) {
                let gm = gk + cost;
                if gm < scratch.g(m) {
                    if gm > most {
                        cut = true;
                        continue;
                    }
                    scratch.set(m, gm, k);
                    open.push(Reverse(E::of(gm, m)));
                }
            }
        }
        (None, cut)
    }

    /// The free neighbours of cell `k` and the cost of the step to each (diagonal steps only where both
    /// orthogonal neighbours are free), in the order of [`STEPS`].
    #[inline]
    fn steps(&self, k: usize) -> impl Iterator<Item = (usize, u64)> {
        let mut w = self.ways[k];
        let nx = self.nx as isize;
        std::iter::from_fn(move || {
            if w == 0 {
                return None;
            }
            let b = w.trailing_zeros() as usize;
            w &= w - 1;
            let (di, dj, cost) = STEPS[b];
            Some(((k as isize + di as isize + dj as isize * nx) as usize, cost))
        })
    }
}

/// The eight steps from a cell, `(di, dj, cost)`, in the order the searches take them (the costs in
/// thousandths of the spacing, integers so that every machine finds the same paths).
const STEPS: [(i8, i8, u64); 8] = [
    (1, 0, 1000),
    (-1, 0, 1000),
    (0, 1, 1000),
    (0, -1, 1000),
    (1, 1, 1414),
    (1, -1, 1414),
    (-1, 1, 1414),
    (-1, -1, 1414),
];

/// An entry of a search's open list: a path cost and a cell, ordered by the cost, then by the cell (the
/// lower index first among equals, which is what makes the searches' answers the same everywhere).
trait Open: Ord + Copy {
    fn of(g: u64, k: usize) -> Self;
    fn parts(self) -> (u64, usize);
}

impl Open for (u64, usize) {
    #[inline]
    fn of(g: u64, k: usize) -> Self {
        (g, k)
    }
    #[inline]
    fn parts(self) -> (u64, usize) {
        self
    }
}

/// The cost and the cell in one word, the cost above the cell's [`Packed::CELL_BITS`] bits: ordered as
/// the pair `(cost, cell)`, and compared in one instruction. For grids of at most `2^CELL_BITS` cells,
/// where every cost a search holds stays below `2^(64 - CELL_BITS)`: a shortest path visits each cell
/// at most once at 1,414 a step, so it costs less than `1414 * 2^26 < 2^37`, and a cost held is at most
/// one step more than one found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Packed(u64);

impl Packed {
    const CELL_BITS: u32 = 26;
}

impl Open for Packed {
    #[inline]
    fn of(g: u64, k: usize) -> Self {
        Packed(g << Self::CELL_BITS | k as u64)
    }
    #[inline]
    fn parts(self) -> (u64, usize) {
        (
            self.0 >> Self::CELL_BITS,
            (self.0 & ((1 << Self::CELL_BITS) - 1)) as usize,
        )
    }
}

/// Every cell's steps (see `NavGrid::ways`): within the grid, to a free cell, and diagonally only
/// where both orthogonal neighbours are free (so a diagonal's bounds follow from theirs). Read from a
/// copy of the grid with a border of blocked cells, so that every cell's neighbours are there to read.
fn ways(nx: usize, ny: usize, free: &[bool]) -> Vec<u8> {
    if nx == 0 || ny == 0 {
        return Vec::new();
    }
    let w = nx + 2;
    let mut padded = vec![0u8; w * (ny + 2)];
    for (row, cells) in padded
        .chunks_exact_mut(w)
        .skip(1)
        .zip(free.chunks_exact(nx))
    {
        for (p, &f) in row[1..=nx].iter_mut().zip(cells) {
            *p = u8::from(f);
        }
    }
    let mut ways = vec![0u8; nx * ny];
    for (j, out) in ways.chunks_exact_mut(nx).enumerate() {
        let s = &padded[j * w..(j + 1) * w];
        let c = &padded[(j + 1) * w..(j + 2) * w];
        let n = &padded[(j + 2) * w..(j + 3) * w];
        for (i, o) in out.iter_mut().enumerate() {
            let (east, west, north, south) = (c[i + 2], c[i], n[i + 1], s[i + 1]);
            // bit b for the step STEPS[b]
            *o = east
                | west << 1
                | north << 2
                | south << 3
                | (east & north & n[i + 2]) << 4
                | (east & south & s[i + 2]) << 5
                | (west & north & n[i]) << 6
                | (west & south & s[i]) << 7;
        }
    }
    ways
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The robot's grid (spacing 0.5) of a `width` x `height` room with one circle (`[x, y, r]`) and one
    /// wall along `wall`.
    fn grid_with(width: f64, height: f64, circle: [f64; 3], wall: Vec<[f64; 2]>) -> NavGrid {
        let [x, y, r] = circle;
        let world = World::with_solids(
            width,
            height,
            vec![cleansweep_world::Circle { x, y, r }],
            vec![cleansweep_world::shape::Wall {
                points: wall,
                thickness: 0.2,
            }],
            Vec::new(),
        )
        .unwrap();
        NavGrid::build(&world, 0.5)
    }

    /// Two rooms split by a wall of `thickness` from x = 10, with a door from y = 4 to 4 + `door`.
    fn two_rooms(door: f64, thickness: f64) -> World {
        let wall = |y0: f64, y1: f64| cleansweep_world::shape::Wall {
            points: vec![[10.0, y0], [10.0, y1]],
            thickness,
        };
        World::with_solids(
            20.0,
            10.0,
            Vec::new(),
            vec![wall(0.0, 4.0), wall(4.0 + door, 10.0)],
            Vec::new(),
        )
        .unwrap()
    }

    fn floor_of(world: &World) -> (Arc<NavGrid>, Arc<NavGrid>, DirtGrid) {
        let cleanable =
            cleansweep_world::cleanable::Cleanable::compute(world, &[Vec2::new(2.0, 2.0)]);
        let dirt = DirtGrid::new(&cleanable);
        let map = KnownMap::default();
        let floor = map.floor_grid(world, &dirt, 0.5);
        (map.grid(world, 0.5), floor, dirt)
    }

    /// A door the robot passes with less room than the grid's margin and spacing allow (1.64 units in a
    /// wall 0.5 thick: 0.07 to spare on each side) leaves the far room cleanable but out of the plain
    /// grid's reach; the floor grid is finer, and a path goes through the door. A wide door keeps the
    /// plain grid itself.
    #[test]
    fn the_floor_grid_reaches_every_room_the_robot_reaches() {
        let narrow = two_rooms(1.64, 0.5);
        let (plain, floor, dirt) = floor_of(&narrow);
        let (here, there) = (Vec2::new(5.0, 2.0), Vec2::new(15.0, 2.0));
        assert!(dirt.cleanable_cells() > 150, "both rooms are cleanable");
        assert!(
            cuts_off_a_room(plain.cut_off(&dirt), dirt.cleanable_cells()),
            "the plain grid has no cell in the door: {} cut off",
            plain.cut_off(&dirt)
        );
        let (a, b) = (
            plain.nearest_free(here).unwrap(),
            plain.nearest_free(there).unwrap(),
        );
        assert!(plain.astar(&mut Scratch::default(), a, b).is_none());
        assert_eq!(floor.cut_off(&dirt), 0);
        assert!(floor.h < 0.5);
        let (a, b) = (
            floor.nearest_free(here).unwrap(),
            floor.nearest_free(there).unwrap(),
        );
        let path = floor
            .astar(&mut Scratch::default(), a, b)
            .expect("a path through the door");
        assert!(path
            .iter()
            .any(|p| (p.x - 10.0).abs() < 0.2 && p.y > 4.0 && p.y < 5.64));

        let wide = two_rooms(2.5, 0.3);
        let (plain, floor, dirt) = floor_of(&wide);
        assert_eq!(plain.cut_off(&dirt), 0);
        assert!(Arc::ptr_eq(&plain, &floor), "the plain grid, not a copy");
        assert!(
            !cuts_off_a_room(8, 100) && !cuts_off_a_room(400, 900_000) && cuts_off_a_room(26, 643)
        );
    }

    /// The open list's one-word entries sort as the pairs they hold (costs up to the bound the packing
    /// is for, cells up to the largest it takes, ties in cost included), and a search through them
    /// finds what a search through the pairs finds, from every start of a grid with walls.
    #[test]
    fn packed_entries_order_and_search_as_the_pairs() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let top_cell = (1usize << Packed::CELL_BITS) - 1;
        let top_cost = 1414u64 << Packed::CELL_BITS;
        let mut pairs: Vec<(u64, usize)> = (0..4000)
            .map(|i| {
                let g = if i % 4 == 0 {
                    rng.random_range(0..8) * 1000
                } else {
                    rng.random_range(0..=top_cost)
                };
                let k = if i % 5 == 0 {
                    top_cell - rng.random_range(0..3)
                } else {
                    rng.random_range(0..=top_cell)
                };
                (g, k)
            })
            .collect();
        pairs.extend([(0, 0), (top_cost, top_cell), (top_cost, 0), (0, top_cell)]);
        for &(g, k) in &pairs {
            assert_eq!(Packed::of(g, k).parts(), (g, k));
        }
        for w in pairs.windows(2) {
            let (a, b) = (w[0], w[1]);
            assert_eq!(
                Packed::of(a.0, a.1).cmp(&Packed::of(b.0, b.1)),
                a.cmp(&b),
                "{a:?} {b:?}"
            );
        }
        let g = grid_with(12.0, 9.0, [4.0, 4.0, 1.5], vec![[8.0, 0.0], [8.0, 6.5]]);
        let n = g.nx * g.ny;
        for from in (0..n).filter(|&k| g.free[k]).step_by(7) {
            for (limit, every) in [(3.0, 11), (100.0, 13), (100.0, n + 1)] {
                let target = |k: usize| k % every == every - 1;
                let packed = g.nearest_by_path(&mut Scratch::default(), from, limit, target);
                let pairs = g.nearest_by_path_with::<(u64, usize)>(
                    &mut Scratch::default(),
                    &mut BinaryHeap::new(),
                    from,
                    limit,
                    target,
                );
                assert_eq!(packed, pairs, "from {from}, limit {limit}, every {every}");
            }
        }
    }

    /// The steps read from each cell's bits are the steps the grid allows, in the order of [`STEPS`]:
    /// every cell of a grid with walls, corners, diagonal gaps and the grid's edges, each neighbour
    /// tested afresh.
    #[test]
    fn the_steps_read_from_the_bits_are_the_steps_the_grid_allows() {
        let g = grid_with(
            9.0,
            7.0,
            [3.0, 3.5, 1.1],
            vec![[6.0, 0.0], [6.0, 4.0], [8.0, 6.0]],
        );
        let (nx, ny) = (g.nx as i64, g.ny as i64);
        assert!(g.free.iter().any(|&f| f) && g.free.iter().any(|&f| !f));
        let free =
            |i: i64, j: i64| i >= 0 && j >= 0 && i < nx && j < ny && g.free[(j * nx + i) as usize];
        let mut diagonals_cut = 0;
        for k in 0..g.nx * g.ny {
            let (i, j) = ((k % g.nx) as i64, (k / g.nx) as i64);
            let mut want = Vec::new();
            for &(di, dj, cost) in &STEPS {
                let (a, b) = (i + i64::from(di), j + i64::from(dj));
                if !free(a, b) {
                    continue;
                }
                if di != 0 && dj != 0 && !(free(a, j) && free(i, b)) {
                    diagonals_cut += 1;
                    continue;
                }
                want.push(((b * nx + a) as usize, cost));
            }
            assert_eq!(g.steps(k).collect::<Vec<_>>(), want, "cell ({i}, {j})");
        }
        assert!(
            diagonals_cut > 0,
            "the grid has diagonal steps past a corner to refuse"
        );
    }

    /// A thread keeps the scratches of its latest few grid sizes, not one for every world it ever ran, and a
    /// search through a kept scratch finds what a fresh one finds.
    #[test]
    fn a_thread_keeps_the_scratches_of_its_latest_grids() {
        let grids: Vec<NavGrid> = [8.0, 10.0, 12.0, 14.0]
            .iter()
            .map(|&side| NavGrid::build(&World::new(side, side, Vec::new()).unwrap(), 0.5))
            .collect();
        let path = |g: &NavGrid, scratch: &mut Scratch| {
            let (a, b) = (
                g.nearest_free(Vec2::new(1.0, 1.0)).unwrap(),
                g.nearest_free(Vec2::new(6.0, 5.0)).unwrap(),
            );
            g.astar(scratch, a, b)
        };
        for g in grids.iter().chain(grids.iter().take(2)) {
            let fresh = path(g, &mut Scratch::default());
            assert!(fresh.is_some());
            assert_eq!(with_scratch(g, |s| path(g, s)), fresh);
        }
        SCRATCH.with(|all| {
            let sizes: Vec<usize> = all.borrow().iter().map(|(n, _)| *n).collect();
            let n = |g: &NavGrid| g.nx * g.ny;
            // the three used last: the fourth grid, then the first and the second again (latest last)
            assert_eq!(sizes, vec![n(&grids[3]), n(&grids[0]), n(&grids[1])]);
        });
    }
}
