//! The dirt grid: `width x height` cells of side 1; cell `(i, j)` spans `[i, i+1) x [j, j+1)`.
//!
//! Only cleanable cells start dirty. A block index (8 x 8 cells per block, with a count of dirty cells)
//! lets detect-dirt skip clean parts of the room when it looks for the nearest dirt.

use crate::cleanable::{Approaches, Cleanable};
use crate::geometry::{segment_dist2, Vec2};

/// Side of an index block, in cells.
pub const BLOCK: usize = 8;
/// Side of a super-block, in blocks: a count of the dirty cells of each lets a search step over eight
/// clean blocks at once.
pub const SUPER: usize = 8;

#[derive(Clone, Debug)]
pub struct DirtGrid {
    pub nx: usize,
    pub ny: usize,
    dirty: Vec<bool>,
    /// The cleanable mask's approach points, shared with it.
    approach: Approaches,
    cleanable: usize,
    cleaned: usize,
    bx: usize,
    by: usize,
    /// One bit per cell of each 8 x 8 block (bit `(j % 8) * 8 + i % 8`), set while the cell is dirty.
    block_bits: Vec<u64>,
    /// The same bits by row: row `j` is `words` 64-bit words, bit `i % 64` of word `i / 64`. Range tests
    /// over a row become a few word operations instead of a branch per cell.
    row_bits: Vec<u64>,
    words: usize,
    /// Dirty cells (not under clutter) per super-block of `SUPER x SUPER` blocks, row-major.
    super_dirty: Vec<u32>,
    sbx: usize,
    /// Cells mopped after they were vacuumed (the mop-floor state, beyond the paper).
    mopped: Vec<bool>,
    mopped_count: usize,
    /// The time unit at which each cell was cleaned (`u32::MAX` while dirty or never cleanable).
    clean_time: Vec<u32>,
    /// The current time unit, stamped on the cells cleaned now (set by the simulation loop).
    pub now: u32,
    /// When set, every cell cleaned is appended here (for live viewing).
    pub cleaned_log: Option<Vec<u32>>,
    /// Per cell, how many pieces of clutter lie on it (empty until the first does): dirt under clutter is
    /// out of every search and cannot be cleaned until the piece is taken away.
    covered: Vec<u8>,
    /// Dirty cells under clutter now.
    occluded: usize,
}

impl DirtGrid {
    /// All cleanable cells dirty.
    pub fn new(cleanable: &Cleanable) -> DirtGrid {
        let (nx, ny) = (cleanable.nx, cleanable.ny);
        let bx = nx.div_ceil(BLOCK);
        let by = ny.div_ceil(BLOCK);
        let mut g = DirtGrid {
            nx,
            ny,
            dirty: (0..nx * ny)
                .map(|k| cleanable.approach.is_cleanable(k))
                .collect(),
            approach: cleanable.approach.clone(),
            cleanable: cleanable.count(),
            cleaned: 0,
            bx,
            by,
            block_bits: vec![0; bx * by],
            row_bits: vec![0; ny * nx.div_ceil(64)],
            words: nx.div_ceil(64),
            super_dirty: vec![0; bx.div_ceil(SUPER) * by.div_ceil(SUPER)],
            sbx: bx.div_ceil(SUPER),
            mopped: vec![false; nx * ny],
            mopped_count: 0,
            clean_time: vec![u32::MAX; nx * ny],
            now: 0,
            cleaned_log: None,
            covered: Vec::new(),
            occluded: 0,
        };
        for j in 0..ny {
            for i in 0..nx {
                if g.dirty[j * nx + i] {
                    g.block_bits[(j / BLOCK) * bx + i / BLOCK] |= Self::bit(i, j);
                    g.row_bits[j * g.words + i / 64] |= 1 << (i % 64);
                    let sb = g.super_of(i, j);
                    g.super_dirty[sb] += 1;
                }
            }
        }
        g
    }

    #[inline]
    fn bit(i: usize, j: usize) -> u64 {
        1u64 << ((j % BLOCK) * BLOCK + i % BLOCK)
    }

    /// Whether the cell is dirty and can be seen (not under clutter).
    #[inline]
    pub fn is_dirty(&self, cell: usize) -> bool {
        self.dirty[cell] && (self.covered.is_empty() || self.covered[cell] == 0)
    }

    /// A piece of clutter now lies on `cell`: its dirt, if any, leaves the searches until [`Self::uncover`].
    pub fn cover(&mut self, cell: usize) {
        if self.covered.is_empty() {
            self.covered = vec![0; self.nx * self.ny];
        }
        self.covered[cell] += 1;
        if self.covered[cell] == 1 && self.dirty[cell] {
            self.occluded += 1;
            self.set_bits(cell, false);
        }
    }

    /// A piece of clutter on `cell` is taken away.
    pub fn uncover(&mut self, cell: usize) {
        self.covered[cell] -= 1;
        if self.covered[cell] == 0 && self.dirty[cell] {
            self.occluded -= 1;
            self.set_bits(cell, true);
        }
    }

    /// Dirty cells under clutter now.
    pub fn occluded_cells(&self) -> usize {
        self.occluded
    }

    /// Dirty cells not under clutter: what the robots' searches can find.
    pub fn visible_dirty_cells(&self) -> usize {
        self.cleanable - self.cleaned - self.occluded
    }

    /// The super-block of cell `(i, j)`.
    #[inline]
    fn super_of(&self, i: usize, j: usize) -> usize {
        (j / (BLOCK * SUPER)) * self.sbx + i / (BLOCK * SUPER)
    }

    fn set_bits(&mut self, cell: usize, on: bool) {
        let (i, j) = (cell % self.nx, cell / self.nx);
        let sb = self.super_of(i, j);
        let b = &mut self.block_bits[(j / BLOCK) * self.bx + i / BLOCK];
        let was = *b & Self::bit(i, j) != 0;
        if was != on {
            if on {
                self.super_dirty[sb] += 1;
            } else {
                self.super_dirty[sb] -= 1;
            }
        }
        let r = &mut self.row_bits[j * self.words + i / 64];
        if on {
            *b |= Self::bit(i, j);
            *r |= 1 << (i % 64);
        } else {
            *b &= !Self::bit(i, j);
            *r &= !(1 << (i % 64));
        }
    }
    /// Read the words of dirt round `p` that a robot there reads first (its block and the blocks above
    /// and below, its row and the rows beside it), so that they are in the caches when it senses: a
    /// hint, changing nothing.
    #[inline]
    pub fn touch(&self, p: Vec2) {
        if !(p.x >= 0.0 && p.y >= 0.0) || self.nx == 0 || self.ny == 0 {
            return;
        }
        let (i, j) = (
            (p.x as usize).min(self.nx - 1),
            (p.y as usize).min(self.ny - 1),
        );
        let (bi, bj) = (i / BLOCK, j / BLOCK);
        let mut word = 0;
        for b in bj.saturating_sub(1)..(bj + 2).min(self.by) {
            word ^= self.block_bits[b * self.bx + bi];
        }
        for r in j.saturating_sub(1)..(j + 2).min(self.ny) {
            word ^= self.row_bits[r * self.words + i / 64];
        }
        std::hint::black_box(word);
    }

    /// Cells along x and y.
    #[inline]
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }
    #[inline]
    pub fn approach(&self, cell: usize) -> Option<Vec2> {
        self.approach.get(cell)
    }
    #[inline]
    pub fn centre(&self, cell: usize) -> Vec2 {
        Self::centre_of(cell % self.nx, cell / self.nx)
    }
    /// The centre of the cell in column `i` and row `j`: for loops that know both, so that they need
    /// no division (a 64-bit one takes a dozen cycles or more, and they test many cells a tick).
    // (through `u32`: a grid is at most 4096 cells a side, and a `u32` becomes a float in one
    // instruction where a `usize` takes several)
    #[inline(always)]
    pub fn centre_of(i: usize, j: usize) -> Vec2 {
        debug_assert!(i <= u32::MAX as usize && j <= u32::MAX as usize);
        Vec2::new(f64::from(i as u32) + 0.5, f64::from(j as u32) + 0.5)
    }
    pub fn cleanable_cells(&self) -> usize {
        self.cleanable
    }
    pub fn clean_cells(&self) -> usize {
        self.cleaned
    }
    /// Clean cleanable cells over all cleanable cells (1.0 for a room with none).
    pub fn coverage(&self) -> f64 {
        if self.cleanable == 0 {
            1.0
        } else {
            self.cleaned as f64 / self.cleanable as f64
        }
    }
    /// Every cleanable cell clean, or under clutter (WORLDS.md: the run is complete).
    pub fn all_clean(&self) -> bool {
        self.cleaned + self.occluded == self.cleanable
    }

    /// Clean every dirty cell whose centre lies within `half` of the segment `a`-`b`; returns how many.
    pub fn clean_segment(&mut self, a: Vec2, b: Vec2, half: f64) -> usize {
        // the walk of `visit_dirty_near_segment`, cleaning as it goes (it could not borrow the grid
        // to clean while walking it)
        let (i0, i1, j0, j1) = cell_range(self.nx, self.ny, a, b, half);
        if i0 >= i1 {
            return 0;
        }
        let h2 = half * half;
        let mut n = 0;
        let span = Span::new(i0, i1);
        for j in j0..j1 {
            for w in span.w0..span.w1 {
                // a copy of the word's bits: cleaning cells below does not disturb the walk
                let mut bits = self.row_bits[j * self.words + w] & span.mask(w);
                while bits != 0 {
                    let i = w * 64 + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if segment_dist2(a, b, Self::centre_of(i, j)) <= h2 {
                        self.clean_cell(i, j);
                        n += 1;
                    }
                }
            }
        }
        n
    }

    /// The dirty cells whose centres lie within `half` of the segment `a`-`b`, pushed onto `out` in
    /// the order [`DirtGrid::clean_segment`] cleans them: what it would clean now, found without
    /// cleaning (a team's robots look on several threads, then clean one after another, [`DirtGrid::
    /// clean_listed`]).
    pub fn dirty_near_segment_into(&self, a: Vec2, b: Vec2, half: f64, out: &mut Vec<u32>) {
        let nx = self.nx;
        self.visit_dirty_near_segment(a, b, half, |i, j| {
            out.push((j * nx + i) as u32);
            true
        });
    }

    /// Clean those of `cells` (from [`DirtGrid::dirty_near_segment_into`]) that are still dirty, in
    /// order; returns how many. Listed from the dirt as it was before some earlier robots cleaned,
    /// this cleans exactly what [`DirtGrid::clean_segment`] would clean now, since cleaning only ever
    /// takes dirt away.
    pub fn clean_listed(&mut self, cells: &[u32]) -> usize {
        let mut n = 0;
        for &k in cells {
            let k = k as usize;
            if self.dirty[k] {
                self.clean_cell(k % self.nx, k / self.nx);
                n += 1;
            }
        }
        n
    }

    /// Call `found(i, j)` for each dirty cell whose centre lies within `half` of the segment `a`-`b`
    /// (rows up, words and bits left to right), while it returns true.
    #[inline(always)]
    fn visit_dirty_near_segment(
        &self,
        a: Vec2,
        b: Vec2,
        half: f64,
        mut found: impl FnMut(usize, usize) -> bool,
    ) {
        let (i0, i1, j0, j1) = cell_range(self.nx, self.ny, a, b, half);
        if i0 >= i1 {
            return;
        }
        let h2 = half * half;
        let span = Span::new(i0, i1);
        for j in j0..j1 {
            for w in span.w0..span.w1 {
                let mut bits = self.row_bits[j * self.words + w] & span.mask(w);
                while bits != 0 {
                    let i = w * 64 + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if segment_dist2(a, b, Self::centre_of(i, j)) <= h2 && !found(i, j) {
                        return;
                    }
                }
            }
        }
    }

    /// Clean the dirty cell `(i, j)`.
    #[inline(always)]
    fn clean_cell(&mut self, i: usize, j: usize) {
        let k = j * self.nx + i;
        self.dirty[k] = false;
        self.clean_time[k] = self.now;
        if let Some(log) = &mut self.cleaned_log {
            log.push(k as u32);
        }
        self.block_bits[(j / BLOCK) * self.bx + i / BLOCK] &= !Self::bit(i, j);
        self.row_bits[j * self.words + i / 64] &= !(1 << (i % 64));
        let sb = self.super_of(i, j);
        self.super_dirty[sb] -= 1;
        self.cleaned += 1;
    }

    /// Whether any dirty cell's centre lies within `half` of the segment `a`-`b`.
    pub fn any_dirty_near_segment(&self, a: Vec2, b: Vec2, half: f64) -> bool {
        let mut any = false;
        self.visit_dirty_near_segment(a, b, half, |_, _| {
            any = true;
            false
        });
        any
    }

    /// How far along the look from `p` in the unit direction `u` (at most `len`) some dirty cell's centre
    /// comes within `half` of the look: `Some(0.0)` for one within `half` of `p`; `None` exactly when no
    /// dirty cell lies within `half` of the whole look. The rows and the cells of a row are taken in the
    /// look's direction and the first cell that comes near answers, so the answer is the first dirt along
    /// the look or not far beyond it.
    pub fn first_dirty_along(&self, p: Vec2, u: Vec2, len: f64, half: f64) -> Option<f64> {
        let (i0, i1, j0, j1) = cell_range(self.nx, self.ny, p, p + u * len, half);
        if i0 >= i1 {
            return None;
        }
        let span = Span::new(i0, i1);
        let (up, right) = (u.y >= 0.0, u.x >= 0.0);
        // the dirty cells of word `w` of row `j`, in the look's direction, until one is near the look
        let walk = |mut bits: u64, w: usize, j: usize| {
            while bits != 0 {
                let b = if right {
                    bits.trailing_zeros()
                } else {
                    63 - bits.leading_zeros()
                };
                bits &= !(1u64 << b);
                if let Some(t) = look_meets(p, u, len, half, w * 64 + b as usize, j) {
                    return Some(t);
                }
            }
            None
        };
        let row = |k: usize| if up { j0 + k } else { j1 - 1 - k };
        if span.w1 == span.w0 + 1 {
            // within one word of each row (every look in a room up to 64 cells wide, most in a bigger
            // one): one mask for every row
            let (w, mask) = (span.w0, span.mask(span.w0));
            return (0..j1 - j0).find_map(|k| {
                let j = row(k);
                walk(self.row_bits[j * self.words + w] & mask, w, j)
            });
        }
        (0..j1 - j0).find_map(|k| {
            let j = row(k);
            (0..span.w1 - span.w0).find_map(|step| {
                let w = if right {
                    span.w0 + step
                } else {
                    span.w1 - 1 - step
                };
                walk(self.row_bits[j * self.words + w] & span.mask(w), w, j)
            })
        })
    }

    /// Mop every clean, cleanable, not yet mopped cell whose centre lies within `half` of `a`-`b`.
    pub fn mop_segment(&mut self, a: Vec2, b: Vec2, half: f64) -> usize {
        let (i0, i1, j0, j1) = cell_range(self.nx, self.ny, a, b, half);
        let mut n = 0;
        for j in j0..j1 {
            for i in i0..i1 {
                let k = j * self.nx + i;
                if self.approach.is_cleanable(k)
                    && !self.dirty[k]
                    && !self.mopped[k]
                    && segment_dist2(a, b, Self::centre_of(i, j)) <= half * half
                {
                    self.mopped[k] = true;
                    n += 1;
                }
            }
        }
        self.mopped_count += n;
        n
    }

    /// Whether a vacuumed but unmopped cell's centre lies within `half` of the segment `a`-`b`.
    pub fn any_unmopped_near_segment(&self, a: Vec2, b: Vec2, half: f64) -> bool {
        let (i0, i1, j0, j1) = cell_range(self.nx, self.ny, a, b, half);
        (j0..j1).any(|j| {
            (i0..i1).any(|i| {
                let k = j * self.nx + i;
                self.approach.is_cleanable(k)
                    && !self.dirty[k]
                    && !self.mopped[k]
                    && segment_dist2(a, b, Self::centre_of(i, j)) <= half * half
            })
        })
    }

    /// When each cell was cleaned (`u32::MAX`: not cleaned).
    pub fn clean_times(&self) -> &[u32] {
        &self.clean_time
    }

    /// Cells mopped so far.
    pub fn mopped_cells(&self) -> usize {
        self.mopped_count
    }

    /// Number of index blocks along x and y.
    pub fn blocks(&self) -> (usize, usize) {
        (self.bx, self.by)
    }

    /// Whether the super-block holding index block `(bx, by)` holds dirt (if not, neither does any of its
    /// `SUPER x SUPER` blocks).
    #[inline]
    pub fn super_has_dirt(&self, bx: usize, by: usize) -> bool {
        self.super_dirty[(by / SUPER) * self.sbx + bx / SUPER] != 0
    }

    /// Whether index block `(bx, by)` holds dirt.
    #[inline]
    pub fn block_has_dirt(&self, bx: usize, by: usize) -> bool {
        self.block_bits[by * self.bx + bx] != 0
    }

    /// The index blocks that hold dirt, as `(lower bound of the distance from p to any cell centre in it,
    /// block index)`, in block order (unsorted: callers that visit them nearest first heapify).
    pub fn dirty_blocks(&self, p: Vec2, out: &mut Vec<(f64, usize)>) {
        out.clear();
        for by in 0..self.by {
            for bx in 0..self.bx {
                let b = by * self.bx + bx;
                if self.block_bits[b] == 0 {
                    continue;
                }
                // centres lie in [x0 + 0.5, x1 - 0.5]
                let x0 = (bx * BLOCK) as f64 + 0.5;
                let x1 = (((bx + 1) * BLOCK).min(self.nx)) as f64 - 0.5;
                let y0 = (by * BLOCK) as f64 + 0.5;
                let y1 = (((by + 1) * BLOCK).min(self.ny)) as f64 - 0.5;
                let dx = (x0 - p.x).max(0.0).max(p.x - x1);
                let dy = (y0 - p.y).max(0.0).max(p.y - y1);
                out.push(((dx * dx + dy * dy).sqrt(), b));
            }
        }
    }

    /// The dirty cells of index block `(bx, by)`, in index order, each with its centre (visits only the
    /// set bits).
    pub fn dirty_in_block(&self, bx: usize, by: usize) -> impl Iterator<Item = (usize, Vec2)> + '_ {
        let (i0, j0) = (bx * BLOCK, by * BLOCK);
        let mut bits = self.block_bits[by * self.bx + bx];
        std::iter::from_fn(move || {
            if bits == 0 {
                return None;
            }
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let (i, j) = (i0 + k % BLOCK, j0 + k / BLOCK);
            Some((j * self.nx + i, Self::centre_of(i, j)))
        })
    }

    /// The dirty map as rows of `'1'` (dirty) and `'0'`.
    pub fn rows(&self) -> Vec<String> {
        (0..self.ny)
            .map(|j| {
                (0..self.nx)
                    .map(|i| {
                        if self.dirty[j * self.nx + i] {
                            '1'
                        } else {
                            '0'
                        }
                    })
                    .collect()
            })
            .collect()
    }
}

/// Columns `i0..i1` of a row as its words `w0..w1` of 64 cells, the first and last masked to the columns.
#[derive(Clone, Copy)]
struct Span {
    w0: usize,
    w1: usize,
    first: u64,
    last: u64,
}

impl Span {
    #[inline(always)]
    fn new(i0: usize, i1: usize) -> Span {
        let (w0, w1) = (i0 / 64, i1.div_ceil(64));
        Span {
            w0,
            w1,
            first: u64::MAX << (i0 % 64),
            last: u64::MAX >> ((64 - i1 % 64) % 64),
        }
    }

    /// The bits of word `w` (one of `w0..w1`) that are columns of the span.
    #[inline(always)]
    fn mask(&self, w: usize) -> u64 {
        let first = if w == self.w0 { self.first } else { u64::MAX };
        let last = if w + 1 == self.w1 {
            self.last
        } else {
            u64::MAX
        };
        first & last
    }
}

/// Whether the look from `p` along the unit vector `u`, `len` long, comes within `half` of cell `(i,
/// j)`'s centre: `Some(0.0)` when the centre is within `half` of `p`, else `Some(t)` with `t` how far
/// along the look it first does; `None` when it never does.
#[inline(always)]
fn look_meets(p: Vec2, u: Vec2, len: f64, half: f64, i: usize, j: usize) -> Option<f64> {
    let h2 = half * half;
    let off = DirtGrid::centre_of(i, j) - p;
    let d2 = off.norm2();
    if d2 <= h2 {
        return Some(0.0);
    }
    // how far along the look comes within `half` of the centre (never, if it passes wider or the
    // centre is behind)
    let along = off.dot(u);
    let perp2 = d2 - along * along;
    if along > 0.0 && perp2 <= h2 {
        let t = along - (h2 - perp2).sqrt();
        if t <= len {
            return Some(t);
        }
    }
    None
}

/// Index range of cells whose centres may lie within `half` of the segment `a`-`b`.
#[inline(always)]
fn cell_range(nx: usize, ny: usize, a: Vec2, b: Vec2, half: f64) -> (usize, usize, usize, usize) {
    // floor via truncation, one below for negatives: cheaper than the libm call in this hot path
    let floor = |v: f64| {
        let t = v as i64;
        if (t as f64) > v {
            t - 1
        } else {
            t
        }
    };
    let lo = |v: f64, n: usize| floor(v - half - 0.5).clamp(0, n as i64) as usize;
    let hi = |v: f64, n: usize| (floor(v + half - 0.5) + 2).clamp(0, n as i64) as usize;
    (
        lo(a.x.min(b.x), nx),
        hi(a.x.max(b.x), nx),
        lo(a.y.min(b.y), ny),
        hi(a.y.max(b.y), ny),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::World;

    fn grid() -> DirtGrid {
        let w = World::empty(10.0, 10.0).unwrap();
        DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 5.0)]))
    }

    #[test]
    fn standing_still_cleans_around_the_point() {
        let mut g = grid();
        // at a cell centre: only that cell's centre is within 0.5
        assert_eq!(
            g.clean_segment(Vec2::new(2.5, 2.5), Vec2::new(2.5, 2.5), 0.5),
            1
        );
        // at a cell corner: the four centres are 0.707 away: none
        assert_eq!(
            g.clean_segment(Vec2::new(4.0, 4.0), Vec2::new(4.0, 4.0), 0.5),
            0
        );
        // on an edge between two centres: both at exactly 0.5 are cleaned
        assert_eq!(
            g.clean_segment(Vec2::new(6.0, 6.5), Vec2::new(6.0, 6.5), 0.5),
            2
        );
    }

    /// The engine's cache hints read round any place a robot may be, even at or beyond the room's edge
    /// (or a position gone wrong), and change nothing.
    #[test]
    fn touching_round_any_place_reads_in_bounds_and_changes_nothing() {
        let w = World::empty(100.0, 20.0).unwrap();
        let g = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 5.0)]));
        let before = (g.clean_cells(), g.coverage().to_bits());
        for p in [
            Vec2::new(0.0, 0.0),
            Vec2::new(99.999, 19.999),
            Vec2::new(100.0, 20.0),
            Vec2::new(150.0, -3.0),
            Vec2::new(f64::NAN, 4.0),
            Vec2::new(63.9, 7.9),
        ] {
            g.touch(p);
            w.touch(p, false);
            w.touch(p, true);
        }
        assert_eq!((g.clean_cells(), g.coverage().to_bits()), before);
    }

    #[test]
    fn a_sweep_cleans_a_row_and_counts_once() {
        let mut g = grid();
        assert_eq!(
            g.clean_segment(Vec2::new(0.5, 0.5), Vec2::new(9.5, 0.5), 0.5),
            10
        );
        assert_eq!(
            g.clean_segment(Vec2::new(0.5, 0.5), Vec2::new(9.5, 0.5), 0.5),
            0
        );
        assert_eq!(g.clean_cells(), 10);
        assert!((g.coverage() - 0.1).abs() < 1e-12);
        assert!(!g.any_dirty_near_segment(Vec2::new(0.5, 0.5), Vec2::new(9.5, 0.5), 0.5));
        assert!(g.any_dirty_near_segment(Vec2::new(0.5, 1.0), Vec2::new(0.5, 1.0), 0.5));
    }

    #[test]
    fn long_segments_and_wide_rooms() {
        // a room wider than one 64-bit word per row, swept along its whole length
        let w = World::empty(100.0, 4.0).unwrap();
        let mut g = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 2.0)]));
        assert!(g.any_dirty_near_segment(Vec2::new(70.0, 1.5), Vec2::new(70.0, 1.5), 0.5));
        assert_eq!(
            g.clean_segment(Vec2::new(0.5, 1.5), Vec2::new(99.5, 1.5), 0.5),
            100
        );
        assert!(!g.any_dirty_near_segment(Vec2::new(0.5, 1.5), Vec2::new(99.5, 1.5), 0.5));
        // a long diagonal: the cleaned cells are exactly the dirty ones a brute-force scan finds
        let (a, b) = (Vec2::new(60.0, 0.5), Vec2::new(70.0, 3.5));
        let brute = (0..400)
            .filter(|&k| g.is_dirty(k) && segment_dist2(a, b, g.centre(k)) <= 0.25)
            .count();
        assert!(brute > 5);
        assert_eq!(g.clean_segment(a, b, 0.5), brute);
        assert_eq!(g.clean_cells(), 100 + brute);
        let dirty_now = g
            .rows()
            .iter()
            .map(|r| r.matches('1').count())
            .sum::<usize>();
        assert_eq!(dirty_now, 400 - 100 - brute);
        assert!((0..400).all(|k| !g.is_dirty(k) || segment_dist2(a, b, g.centre(k)) > 0.25));
    }

    #[test]
    fn mopping_counts_only_vacuumed_floor() {
        let mut g = grid();
        let (a, b) = (Vec2::new(0.5, 0.5), Vec2::new(9.5, 0.5));
        assert_eq!(g.mop_segment(a, b, 0.5), 0, "dirty floor is not mopped");
        assert!(!g.any_unmopped_near_segment(a, b, 0.5));
        g.clean_segment(Vec2::new(0.5, 0.5), Vec2::new(4.5, 0.5), 0.5);
        assert!(g.any_unmopped_near_segment(a, b, 0.5));
        assert_eq!(g.mop_segment(a, b, 0.5), 5);
        assert_eq!(g.mop_segment(a, b, 0.5), 0);
        assert_eq!(g.mopped_cells(), 5);
        assert!(!g.any_unmopped_near_segment(a, b, 0.5));
    }

    #[test]
    fn block_index_tracks_dirt() {
        let mut g = grid();
        let mut blocks = Vec::new();
        g.dirty_blocks(Vec2::new(0.0, 0.0), &mut blocks);
        assert_eq!(blocks.len(), 4);
        assert_eq!(blocks[0], (0.5f64.hypot(0.5), 0));
        assert_eq!(blocks[3], (8.5f64.hypot(8.5), 3));
        for j in 0..8 {
            g.clean_segment(
                Vec2::new(0.5, j as f64 + 0.5),
                Vec2::new(7.5, j as f64 + 0.5),
                0.5,
            );
        }
        g.dirty_blocks(Vec2::new(0.0, 0.0), &mut blocks);
        assert_eq!(blocks.len(), 3);
        assert_eq!(g.dirty_in_block(0, 0).count(), 0);
        assert_eq!(g.dirty_in_block(1, 0).count(), 16);
        // every cell comes with its own centre
        for (bx, by) in [(1, 0), (0, 1), (1, 1)] {
            for (k, c) in g.dirty_in_block(bx, by) {
                assert!(g.is_dirty(k));
                assert_eq!(c, g.centre(k));
            }
        }
    }

    #[test]
    fn super_blocks_say_whether_any_of_their_blocks_holds_dirt() {
        use rand::{Rng, SeedableRng};
        let w = World::empty(150.0, 90.0).unwrap();
        let mut g = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 5.0)]));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (nbx, nby) = g.blocks();
        let agree = |g: &DirtGrid| {
            for by in 0..nby {
                for bx in 0..nbx {
                    let sx = bx / SUPER * SUPER;
                    let sy = by / SUPER * SUPER;
                    let any = (sy..(sy + SUPER).min(nby))
                        .any(|y| (sx..(sx + SUPER).min(nbx)).any(|x| g.block_has_dirt(x, y)));
                    assert_eq!(g.super_has_dirt(bx, by), any, "block ({bx}, {by})");
                }
            }
        };
        agree(&g);
        for k in 0..400 {
            let a = Vec2::new(rng.random_range(0.0..150.0), rng.random_range(0.0..90.0));
            let b = a + Vec2::new(rng.random_range(-9.0..9.0), rng.random_range(-9.0..9.0));
            g.clean_segment(a, b, 3.0);
            let cell = rng.random_range(0..150 * 90);
            if k % 3 == 0 {
                g.cover(cell);
            } else if k % 3 == 1 && !g.covered.is_empty() && g.covered[cell] > 0 {
                g.uncover(cell);
            }
            if k % 40 == 0 {
                agree(&g);
            }
        }
        agree(&g);
    }

    proptest::proptest! {
        /// The first dirt along a look is found exactly when some dirty cell lies within half a swath
        /// of the look, and a cell is within half a swath of the look cut just beyond it.
        #[test]
        fn the_first_dirt_along_a_look_is_on_the_look(
            cleaned in proptest::collection::vec((0.0f64..10.0, 0.0f64..10.0, 0.0f64..6.3, 0.0f64..6.0), 0..12),
            x in 0.0f64..10.0, y in 0.0f64..10.0, angle in 0.0f64..6.3, len in 0.0f64..8.0,
            half in proptest::sample::select(vec![0.5, 0.75, 1.0]),
        ) {
            use proptest::prelude::*;
            let mut g = grid();
            for (cx, cy, ca, cl) in cleaned {
                let a = Vec2::new(cx, cy);
                g.clean_segment(a, a + Vec2::from_angle(ca) * cl, 1.0);
            }
            let (p, u) = (Vec2::new(x, y), Vec2::from_angle(angle));
            let first = g.first_dirty_along(p, u, len, half);
            prop_assert_eq!(first.is_some(), g.any_dirty_near_segment(p, p + u * len, half));
            if let Some(t) = first {
                prop_assert!((0.0..=len).contains(&t));
                prop_assert!(g.any_dirty_near_segment(p, p + u * (t + 1e-9), half));
            }
        }

        /// The first dirt along a look is the first cell of the look's box, rows and then cells taken in
        /// the look's direction, that is dirty and near the look: on a floor three words wide, with looks
        /// within one word of each row and across two.
        #[test]
        fn the_first_dirt_along_a_look_is_the_first_in_the_box(
            cleaned in proptest::collection::vec((40.0f64..90.0, 0.0f64..12.0, 0.0f64..6.3, 0.0f64..9.0), 0..30),
            x in 40.0f64..90.0, y in 0.0f64..12.0, angle in 0.0f64..6.3, len in 0.0f64..8.0,
            half in proptest::sample::select(vec![0.5, 0.75, 1.0]),
        ) {
            use proptest::prelude::*;
            let w = World::empty(150.0, 12.0).unwrap();
            let mut g = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 5.0)]));
            for (cx, cy, ca, cl) in cleaned {
                let a = Vec2::new(cx, cy);
                g.clean_segment(a, a + Vec2::from_angle(ca) * cl, 1.0);
            }
            let (p, u) = (Vec2::new(x, y), Vec2::from_angle(angle));
            let (i0, i1, j0, j1) = cell_range(g.nx, g.ny, p, p + u * len, half);
            let rows: Vec<usize> = if u.y >= 0.0 { (j0..j1).collect() } else { (j0..j1).rev().collect() };
            let cols: Vec<usize> = if u.x >= 0.0 { (i0..i1).collect() } else { (i0..i1).rev().collect() };
            let expected = rows.iter().find_map(|&j| {
                cols.iter().find_map(|&i| {
                    if g.is_dirty(j * g.nx + i) { look_meets(p, u, len, half, i, j) } else { None }
                })
            });
            prop_assert_eq!(g.first_dirty_along(p, u, len, half), expected);
        }

        /// Robots that list their cells first, from the dirt before any of them cleans, and then
        /// clean what is still dirty of their lists one after another, clean what cleaning one robot
        /// after another cleans: the same cells, by the same robots, in the same order, at the same
        /// times, leaving the same dirt (a team's phase 6 on several threads).
        #[test]
        fn cells_listed_then_cleaned_are_the_cells_cleaned_in_turn(
            before in proptest::collection::vec((0.0f64..10.0, 0.0f64..10.0, 0.0f64..6.3, 0.0f64..4.0), 0..6),
            paths in proptest::collection::vec((0.0f64..10.0, 0.0f64..10.0, 0.0f64..6.3, 0.0f64..2.0), 1..16),
            half in proptest::sample::select(vec![0.5, 0.75, 1.0]),
        ) {
            use proptest::prelude::*;
            let mut g = grid();
            for (cx, cy, ca, cl) in before {
                let a = Vec2::new(cx, cy);
                g.clean_segment(a, a + Vec2::from_angle(ca) * cl, half);
            }
            g.now = 7;
            g.cleaned_log = Some(Vec::new());
            let segments: Vec<(Vec2, Vec2)> = paths
                .iter()
                .map(|&(x, y, a, l)| (Vec2::new(x, y), Vec2::new(x, y) + Vec2::from_angle(a) * l))
                .collect();
            let (mut in_turn, mut listed) = (g.clone(), g);
            let counts: Vec<usize> = segments.iter().map(|&(a, b)| in_turn.clean_segment(a, b, half)).collect();
            let lists: Vec<Vec<u32>> = segments
                .iter()
                .map(|&(a, b)| {
                    let mut cells = Vec::new();
                    listed.dirty_near_segment_into(a, b, half, &mut cells);
                    cells
                })
                .collect();
            let got: Vec<usize> = lists.iter().map(|cells| listed.clean_listed(cells)).collect();
            prop_assert_eq!(counts, got);
            prop_assert_eq!(&in_turn.cleaned_log, &listed.cleaned_log);
            prop_assert_eq!(in_turn.clean_times(), listed.clean_times());
            prop_assert_eq!(in_turn.clean_cells(), listed.clean_cells());
            for (bx, by) in (0..2).flat_map(|x| (0..2).map(move |y| (x, y))) {
                prop_assert_eq!(in_turn.block_has_dirt(bx, by), listed.block_has_dirt(bx, by));
                prop_assert_eq!(in_turn.super_has_dirt(bx, by), listed.super_has_dirt(bx, by));
            }
            let every = (Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0));
            prop_assert_eq!(
                in_turn.any_dirty_near_segment(every.0, every.1, 20.0),
                listed.any_dirty_near_segment(every.0, every.1, 20.0)
            );
        }
    }
}
