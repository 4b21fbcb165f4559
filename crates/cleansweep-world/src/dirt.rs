//! The dirt grid: `width x height` cells of side 1; cell `(i, j)` spans `[i, i+1) x [j, j+1)`.
//!
//! Only cleanable cells start dirty. A block index (8 x 8 cells per block, with a count of dirty cells)
//! lets detect-dirt skip clean parts of the room when it looks for the nearest dirt.

use crate::cleanable::Cleanable;
use crate::geometry::{segment_dist2, Vec2};

/// Side of an index block, in cells.
pub const BLOCK: usize = 8;

#[derive(Clone, Debug)]
pub struct DirtGrid {
    pub nx: usize,
    pub ny: usize,
    dirty: Vec<bool>,
    approach: Vec<Option<Vec2>>,
    cleanable: usize,
    cleaned: usize,
    bx: usize,
    by: usize,
    /// One bit per cell of each 8 x 8 block (bit `(j % 8) * 8 + i % 8`), set while the cell is dirty.
    block_bits: Vec<u64>,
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
            dirty: cleanable.approach.iter().map(|a| a.is_some()).collect(),
            approach: cleanable.approach.clone(),
            cleanable: cleanable.count(),
            cleaned: 0,
            bx,
            by,
            block_bits: vec![0; bx * by],
        };
        for j in 0..ny {
            for i in 0..nx {
                if g.dirty[j * nx + i] {
                    g.block_bits[(j / BLOCK) * bx + i / BLOCK] |= Self::bit(i, j);
                }
            }
        }
        g
    }

    #[inline]
    fn bit(i: usize, j: usize) -> u64 {
        1u64 << ((j % BLOCK) * BLOCK + i % BLOCK)
    }

    #[inline]
    pub fn is_dirty(&self, cell: usize) -> bool {
        self.dirty[cell]
    }
    #[inline]
    pub fn approach(&self, cell: usize) -> Option<Vec2> {
        self.approach[cell]
    }
    #[inline]
    pub fn centre(&self, cell: usize) -> Vec2 {
        Vec2::new((cell % self.nx) as f64 + 0.5, (cell / self.nx) as f64 + 0.5)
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
    pub fn all_clean(&self) -> bool {
        self.cleaned == self.cleanable
    }

    /// Clean every dirty cell whose centre lies within `half` of the segment `a`-`b`; returns how many.
    pub fn clean_segment(&mut self, a: Vec2, b: Vec2, half: f64) -> usize {
        let h2 = half * half;
        let mut n = 0;
        let (i0, i1, j0, j1) = cell_range(self.nx, self.ny, a, b, half);
        for j in j0..j1 {
            for i in i0..i1 {
                let k = j * self.nx + i;
                if self.dirty[k] && segment_dist2(a, b, self.centre(k)) <= h2 {
                    self.dirty[k] = false;
                    self.block_bits[(j / BLOCK) * self.bx + i / BLOCK] &= !Self::bit(i, j);
                    n += 1;
                }
            }
        }
        self.cleaned += n;
        n
    }

    /// Whether any dirty cell's centre lies within `half` of the segment `a`-`b`.
    pub fn any_dirty_near_segment(&self, a: Vec2, b: Vec2, half: f64) -> bool {
        let h2 = half * half;
        let (i0, i1, j0, j1) = cell_range(self.nx, self.ny, a, b, half);
        (j0..j1).any(|j| {
            (i0..i1).any(|i| {
                let k = j * self.nx + i;
                self.dirty[k] && segment_dist2(a, b, self.centre(k)) <= h2
            })
        })
    }

    /// Number of index blocks along x and y.
    pub fn blocks(&self) -> (usize, usize) {
        (self.bx, self.by)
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

    /// The dirty cells of index block `b`, in index order (visits only the set bits).
    pub fn dirty_in_block(&self, b: usize) -> impl Iterator<Item = usize> + '_ {
        let (i0, j0) = ((b % self.bx) * BLOCK, (b / self.bx) * BLOCK);
        let mut bits = self.block_bits[b];
        std::iter::from_fn(move || {
            if bits == 0 {
                return None;
            }
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            Some((j0 + k / BLOCK) * self.nx + i0 + k % BLOCK)
        })
    }

    /// The dirty map as rows of `'1'` (dirty) and `'0'`.
    pub fn rows(&self) -> Vec<String> {
        (0..self.ny).map(|j| (0..self.nx).map(|i| if self.dirty[j * self.nx + i] { '1' } else { '0' }).collect()).collect()
    }
}

/// Index range of cells whose centres may lie within `half` of the segment `a`-`b`.
#[inline]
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
    (lo(a.x.min(b.x), nx), hi(a.x.max(b.x), nx), lo(a.y.min(b.y), ny), hi(a.y.max(b.y), ny))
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
        assert_eq!(g.clean_segment(Vec2::new(2.5, 2.5), Vec2::new(2.5, 2.5), 0.5), 1);
        // at a cell corner: the four centres are 0.707 away: none
        assert_eq!(g.clean_segment(Vec2::new(4.0, 4.0), Vec2::new(4.0, 4.0), 0.5), 0);
        // on an edge between two centres: both at exactly 0.5 are cleaned
        assert_eq!(g.clean_segment(Vec2::new(6.0, 6.5), Vec2::new(6.0, 6.5), 0.5), 2);
    }

    #[test]
    fn a_sweep_cleans_a_row_and_counts_once() {
        let mut g = grid();
        assert_eq!(g.clean_segment(Vec2::new(0.5, 0.5), Vec2::new(9.5, 0.5), 0.5), 10);
        assert_eq!(g.clean_segment(Vec2::new(0.5, 0.5), Vec2::new(9.5, 0.5), 0.5), 0);
        assert_eq!(g.clean_cells(), 10);
        assert!((g.coverage() - 0.1).abs() < 1e-12);
        assert!(!g.any_dirty_near_segment(Vec2::new(0.5, 0.5), Vec2::new(9.5, 0.5), 0.5));
        assert!(g.any_dirty_near_segment(Vec2::new(0.5, 1.0), Vec2::new(0.5, 1.0), 0.5));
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
            g.clean_segment(Vec2::new(0.5, j as f64 + 0.5), Vec2::new(7.5, j as f64 + 0.5), 0.5);
        }
        g.dirty_blocks(Vec2::new(0.0, 0.0), &mut blocks);
        assert_eq!(blocks.len(), 3);
        assert_eq!(g.dirty_in_block(0).count(), 0);
        assert_eq!(g.dirty_in_block(1).count(), 16);
    }
}
