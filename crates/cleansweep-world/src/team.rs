//! The team's places, as motion and the senses look up teammates: every robot's centre and, for a large
//! team, a bucket grid over the room, so that a query costs the robots near it, not the whole team.
//!
//! A query hands back the teammates that may lie within its reach, always in index order: the same
//! order a scan of the whole team gives, so that sums over teammates (and so the trace) are the same bits
//! with or without the grid, and on any number of threads.

use crate::geometry::Vec2;
use crate::world::square_lists_into;
use std::cell::RefCell;

/// Most columns of buckets (less one) a query sums the counts of, to see whether it can return at once.
const FEW_COLUMNS: usize = 2;
/// Below this many robots a query scans the team: cheaper than the grid.
pub const GRID_FROM: usize = 48;
/// The side of a bucket (units): a little more than what motion and find-obstacle look at (a radius, a
/// move of one unit and a range of one).
pub const BUCKET: f64 = 4.0;
/// A team with at least one robot per this many buckets is sorted by counting, keeping where each bucket
/// starts; a sparser one is kept sorted from build to build (a robot seldom changes bucket in a tick, so
/// the last order, put right by insertion, is cheap, and there is no work per bucket: a big room with a
/// small team costs little extra), keeping where each row starts and how many robots each bucket holds.
pub const DENSE_BUCKETS: usize = 16;

/// The bucket grid: the robots sorted by bucket (row-major), then by index, and where each bucket (a dense
/// team) or row of buckets (a sparse one) starts.
#[derive(Clone, Debug, Default)]
pub struct TeamIndex {
    nx: usize,
    ny: usize,
    /// `(bucket, robot)`, sorted.
    keyed: Vec<(u32, u32)>,
    /// Where the robots of each bucket (a team dense in its room, [`DENSE_BUCKETS`]) or of each row of
    /// buckets (a sparse one) start in `keyed`, with one more entry for the end: a query finds a dense
    /// team's buckets at once, and searches a sparse team's rows among their robots only.
    starts: Vec<u32>,
    /// Whether `starts` are per bucket.
    dense: bool,
    /// Each robot's place in `keyed` (robots of a bucket, then of the next: neighbours come together).
    rank: Vec<u32>,
    /// How far a robot may have moved since the grid was built (queries reach this much further).
    slack: f64,
    /// A sparse team's robots per bucket, kept from build to build (a robot seldom changes bucket in a
    /// tick): a query whose buckets hold nobody but the asking robot returns at once. (A dense team's
    /// `starts` give the same counts.) Empty until a sparse build.
    count: Vec<u32>,
}

impl TeamIndex {
    /// An empty grid over a `width` x `height` room.
    pub fn new(width: f64, height: f64) -> TeamIndex {
        TeamIndex {
            nx: ((width / BUCKET).ceil() as usize).clamp(1, i32::MAX as usize),
            ny: ((height / BUCKET).ceil() as usize).clamp(1, i32::MAX as usize),
            keyed: Vec::new(),
            starts: Vec::new(),
            dense: false,
            rank: Vec::new(),
            slack: 0.0,
            count: Vec::new(),
        }
    }

    // (through `i32`, whose conversion from a float is a few instructions where `usize`'s is about ten;
    // the same bucket for every float, NaN and the infinities included)
    #[inline]
    fn column(&self, x: f64) -> usize {
        ((x * (1.0 / BUCKET)) as i32).clamp(0, self.nx as i32 - 1) as usize
    }

    #[inline]
    fn row(&self, y: f64) -> usize {
        ((y * (1.0 / BUCKET)) as i32).clamp(0, self.ny as i32 - 1) as usize
    }

    /// The bucket of the point `p` (row-major).
    #[inline]
    fn bucket(&self, p: Vec2) -> usize {
        self.row(p.y) * self.nx + self.column(p.x)
    }

    /// Sort `pos` into the buckets. Until the next rebuild, robots may move up to `slack` from where they
    /// were.
    pub fn rebuild(&mut self, pos: &[Vec2], slack: f64) {
        let dense = self.nx * self.ny <= DENSE_BUCKETS * pos.len();
        self.rebuild_as(pos, slack, dense)
    }

    /// [`TeamIndex::rebuild`], with `starts` per bucket (a counting sort) or per row (a sparse team's
    /// order, brought up to date from the last build's, or sorted afresh).
    fn rebuild_as(&mut self, pos: &[Vec2], slack: f64, dense: bool) {
        let was_sparse = !self.dense && self.keyed.len() == pos.len() && !self.count.is_empty();
        self.slack = slack;
        self.dense = dense;
        if dense {
            // robots come in index order, so each bucket's stay in that order
            // (into the last tick's lists: a swarm's grid is rebuilt every tick)
            let (mut starts, mut keyed) = (
                std::mem::take(&mut self.starts),
                std::mem::take(&mut self.keyed),
            );
            square_lists_into(
                self.nx * self.ny,
                |put| {
                    for (k, &p) in pos.iter().enumerate() {
                        let b = self.bucket(p);
                        put(b, (b as u32, k as u32));
                    }
                },
                &mut starts,
                &mut keyed,
            );
            (self.starts, self.keyed) = (starts, keyed);
            self.count = Vec::new();
        } else {
            if was_sparse {
                self.resort(pos);
            } else {
                self.sort_afresh(pos);
            }
            self.starts.clear();
            for (place, &(b, _)) in self.keyed.iter().enumerate() {
                let row = b as usize / self.nx;
                while self.starts.len() <= row {
                    self.starts.push(place as u32);
                }
            }
            self.starts.resize(self.ny + 1, self.keyed.len() as u32);
        }
        self.rank.resize(pos.len(), 0);
        for (place, &(_, robot)) in self.keyed.iter().enumerate() {
            self.rank[robot as usize] = place as u32;
        }
    }

    /// A sparse team's `(bucket, robot)` list and counts, made from nothing.
    fn sort_afresh(&mut self, pos: &[Vec2]) {
        let mut keyed = std::mem::take(&mut self.keyed);
        keyed.clear();
        keyed.extend(
            pos.iter()
                .enumerate()
                .map(|(k, &p)| (self.bucket(p) as u32, k as u32)),
        );
        keyed.sort_unstable();
        self.count.clear();
        self.count.resize(self.nx * self.ny, 0);
        for &(b, _) in &keyed {
            self.count[b as usize] += 1;
        }
        self.keyed = keyed;
    }

    /// A sparse team's list and counts from the last build's: each robot's bucket brought up to date, and
    /// the list (in order but for the few robots that changed bucket) put back in order by insertion. The
    /// pairs are all different, so this is the order a sort from nothing gives. Should many robots have
    /// jumped, the list is sorted from nothing instead.
    fn resort(&mut self, pos: &[Vec2]) {
        let mut moved = 0usize;
        let mut keyed = std::mem::take(&mut self.keyed);
        for e in &mut keyed {
            let b = self.bucket(pos[e.1 as usize]) as u32;
            if b != e.0 {
                self.count[e.0 as usize] -= 1;
                self.count[b as usize] += 1;
                e.0 = b;
                moved += 1;
            }
        }
        if moved > 0 {
            put_in_order(&mut keyed);
        }
        self.keyed = keyed;
    }

    /// The robots of buckets `i0..=i1` of row `j`, bucket by bucket.
    #[inline(always)]
    fn in_row(&self, j: usize, i0: usize, i1: usize) -> &[(u32, u32)] {
        let (a, b) = (j * self.nx + i0, j * self.nx + i1);
        if self.dense {
            return &self.keyed[self.starts[a] as usize..self.starts[b + 1] as usize];
        }
        let row = &self.keyed[self.starts[j] as usize..self.starts[j + 1] as usize];
        let from = row.partition_point(|&(k, _)| (k as usize) < a);
        let to = from
            + row[from..]
                .iter()
                .take_while(|&&(k, _)| k as usize <= b)
                .count();
        &row[from..to]
    }

    /// The robots that may lie within `reach` of `p` (a box of that half-side, grown by the slack), bucket
    /// by bucket (not in index order), into `out`: none when only robot `except` may (`except` may be
    /// among them otherwise).
    fn candidates(&self, except: usize, p: Vec2, reach: f64, out: &mut Vec<u32>) {
        self.candidates_within(except, p, reach + self.slack, out)
    }

    /// The robots in the buckets that the box of half-side `r` around `p` touches, or none when they
    /// hold nobody but `except`.
    fn candidates_within(&self, except: usize, p: Vec2, r: f64, out: &mut Vec<u32>) {
        out.clear();
        let (i0, i1) = (self.column(p.x - r), self.column(p.x + r));
        let (j0, j1) = (self.row(p.y - r), self.row(p.y + r));
        if i1 - i0 <= FEW_COLUMNS && self.holds_none_but(except, i0, i1, j0, j1) {
            return;
        }
        for j in j0..=j1 {
            out.extend(self.in_row(j, i0, i1).iter().map(|&(_, robot)| robot));
        }
    }

    /// Whether buckets `i0..=i1` of rows `j0..=j1` held nobody but robot `except` at the build.
    #[inline]
    fn holds_none_but(&self, except: usize, i0: usize, i1: usize, j0: usize, j1: usize) -> bool {
        let mut held = 0u32;
        for j in j0..=j1 {
            let (a, b) = (j * self.nx + i0, j * self.nx + i1);
            held += if self.dense {
                self.starts[b + 1] - self.starts[a]
            } else {
                self.count[a..=b].iter().sum()
            };
        }
        if held == 1 {
            if let Some(&place) = self.rank.get(except) {
                let b = self.keyed[place as usize].0 as usize;
                let (i, j) = (b % self.nx, b / self.nx);
                return (i0..=i1).contains(&i) && (j0..=j1).contains(&j);
            }
        }
        held == 0
    }

    /// Robot `k`'s place in bucket order (the places of the team are `0..n`, one each): taken in this
    /// order, neighbours come together.
    #[inline]
    pub fn rank(&self, k: usize) -> u32 {
        self.rank[k]
    }

    /// The robots in bucket order: robot `k` comes at place [`TeamIndex::rank`]`(k)`.
    pub fn in_bucket_order(&self) -> impl Iterator<Item = u32> + '_ {
        self.keyed.iter().map(|&(_, k)| k)
    }
}

/// Sort `keyed`, all of whose pairs differ, which is in order but for a few: by insertion, or from
/// nothing when the shifts pass a few per pair.
fn put_in_order(keyed: &mut [(u32, u32)]) {
    let most = 8 * keyed.len() + 64;
    let mut shifts = 0usize;
    for i in 1..keyed.len() {
        let item = keyed[i];
        let mut j = i;
        while j > 0 && keyed[j - 1] > item {
            keyed[j] = keyed[j - 1];
            j -= 1;
        }
        keyed[j] = item;
        shifts += i - j;
        if shifts > most {
            keyed.sort_unstable();
            return;
        }
    }
}

/// No robot: a lookup's `except` when it leaves nobody out.
pub const NOBODY: usize = usize::MAX;

thread_local! {
    /// Each thread's buffer of query candidates.
    static CANDIDATES: RefCell<Vec<u32>> = const { RefCell::new(Vec::new()) };
}

/// The team as one robot sees it: every centre, and the grid when the team is large.
#[derive(Clone, Copy, Debug, Default)]
pub struct Teammates<'a> {
    /// Every robot's centre, in index order.
    pub pos: &'a [Vec2],
    grid: Option<&'a TeamIndex>,
    /// Whether `pos` are the very centres the grid was built from (no robot has moved since: a query
    /// needs no slack).
    still: bool,
}

impl<'a> Teammates<'a> {
    /// The team `pos`, looked through whole.
    pub fn all(pos: &'a [Vec2]) -> Teammates<'a> {
        Teammates {
            pos,
            grid: None,
            still: false,
        }
    }

    /// The team `pos`, looked up through `grid` (built from these centres or their places a slack ago).
    pub fn indexed(pos: &'a [Vec2], grid: &'a TeamIndex) -> Teammates<'a> {
        Teammates {
            pos,
            grid: Some(grid),
            still: false,
        }
    }

    /// The team `pos` through `grid`, built from exactly these centres: lookups look no further than
    /// asked (between the grid's build and the first move of a tick: the senses, the medium).
    pub fn indexed_still(pos: &'a [Vec2], grid: &'a TeamIndex) -> Teammates<'a> {
        Teammates {
            pos,
            grid: Some(grid),
            still: true,
        }
    }

    /// No teammates.
    pub fn none() -> Teammates<'static> {
        Teammates {
            pos: &[],
            grid: None,
            still: false,
        }
    }

    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether lookups go through the bucket grid (a large team).
    pub fn is_indexed(&self) -> bool {
        self.grid.is_some()
    }

    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// The grid's candidates for the box of half-side `reach` around `p`, with the slack if robots may
    /// have moved since the build.
    #[inline]
    fn candidates(&self, g: &TeamIndex, except: usize, p: Vec2, reach: f64, out: &mut Vec<u32>) {
        if self.still {
            g.candidates_within(except, p, reach, out)
        } else {
            g.candidates(except, p, reach, out)
        }
    }

    /// Call `f(k, centre)` for every robot `k` but `except` (a robot's own index, or [`NOBODY`]) whose
    /// centre may lie in the box of half-side `reach` around `p` (and for others: `f` makes its own
    /// test), in index order.
    #[inline]
    pub fn near(&self, except: usize, p: Vec2, reach: f64, f: impl FnMut(usize, Vec2)) {
        self.near_where(except, p, reach, |_, _| true, f)
    }

    /// [`Teammates::near`] for the robots that `keep` keeps, in index order: only those kept are
    /// ordered, so a query whose box holds a crowd and keeps a few costs little more than the crowd.
    #[inline]
    pub fn near_where(
        &self,
        except: usize,
        p: Vec2,
        reach: f64,
        mut keep: impl FnMut(usize, Vec2) -> bool,
        mut f: impl FnMut(usize, Vec2),
    ) {
        match self.grid {
            None => {
                for (k, &q) in self.pos.iter().enumerate() {
                    if k != except && keep(k, q) {
                        f(k, q);
                    }
                }
            }
            Some(g) => CANDIDATES.with(|c| {
                let mut c = c.borrow_mut();
                self.candidates(g, except, p, reach, &mut c);
                if c.is_empty() {
                    return;
                }
                c.retain(|&k| k as usize != except && keep(k as usize, self.pos[k as usize]));
                c.sort_unstable();
                for &k in c.iter() {
                    f(k as usize, self.pos[k as usize]);
                }
            }),
        }
    }

    /// Call `f(k, centre)` for every robot but `except` that may lie in the box, in no set order: for a
    /// caller whose result does not depend on the order (it breaks ties by index itself).
    #[inline]
    pub fn near_in_any_order(
        &self,
        except: usize,
        p: Vec2,
        reach: f64,
        mut f: impl FnMut(usize, Vec2),
    ) {
        match self.grid {
            None => {
                for (k, &q) in self.pos.iter().enumerate() {
                    if k != except {
                        f(k, q);
                    }
                }
            }
            Some(g) => CANDIDATES.with(|c| {
                let mut c = c.borrow_mut();
                self.candidates(g, except, p, reach, &mut c);
                for &k in c.iter() {
                    if k as usize != except {
                        f(k as usize, self.pos[k as usize]);
                    }
                }
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A bucket's column and row are the point's coordinate over the bucket's side, cut to a whole
    /// number and held inside the grid, for every float.
    #[test]
    fn columns_and_rows_hold_every_float_inside_the_grid() {
        let g = TeamIndex::new(100.0, 60.0);
        let reference = |v: f64, n: usize| ((v / BUCKET).max(0.0) as usize).min(n - 1);
        for v in [
            f64::NAN,
            f64::NEG_INFINITY,
            -1e300,
            -4.0,
            -0.5,
            -0.0,
            0.0,
            3.999,
            4.0,
            59.9,
            60.0,
            99.99,
            100.0,
            1e12,
            f64::INFINITY,
        ] {
            assert_eq!(g.column(v), reference(v, g.nx), "column of {v}");
            assert_eq!(g.row(v), reference(v, g.ny), "row of {v}");
        }
    }

    proptest! {
        /// Sorted by counting (where each bucket starts) or by comparison (where each row starts), the
        /// grid orders the team the same way and hands back the same candidates.
        #[test]
        fn dense_and_sparse_grids_agree(
            pts in proptest::collection::vec((0.0f64..100.0, 0.0f64..60.0), 1..120),
            qx in -5.0f64..105.0, qy in -5.0f64..65.0, reach in 0.0f64..9.0,
        ) {
            let pos: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
            let (mut dense, mut sparse) = (TeamIndex::new(100.0, 60.0), TeamIndex::new(100.0, 60.0));
            dense.rebuild_as(&pos, 0.5, true);
            sparse.rebuild_as(&pos, 0.5, false);
            prop_assert_eq!(&dense.keyed, &sparse.keyed);
            prop_assert_eq!(&dense.rank, &sparse.rank);
            let (mut a, mut b) = (Vec::new(), Vec::new());
            dense.candidates(NOBODY, Vec2::new(qx, qy), reach, &mut a);
            sparse.candidates(NOBODY, Vec2::new(qx, qy), reach, &mut b);
            prop_assert_eq!(a, b);
        }

        /// A query through the grid finds every robot in the box, in index order, as the scan does.
        #[test]
        fn the_grid_finds_what_the_scan_finds(
            pts in proptest::collection::vec((0.0f64..100.0, 0.0f64..60.0), 1..300),
            qx in -5.0f64..105.0, qy in -5.0f64..65.0, reach in 0.0f64..9.0,
        ) {
            let pos: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
            let mut g = TeamIndex::new(100.0, 60.0);
            g.rebuild(&pos, 0.0);
            let p = Vec2::new(qx, qy);
            let inside = |q: Vec2| (q.x - p.x).abs() <= reach && (q.y - p.y).abs() <= reach;
            let mut scan = Vec::new();
            Teammates::all(&pos).near(NOBODY, p, reach, |k, q| if inside(q) { scan.push(k) });
            let mut grid = Vec::new();
            Teammates::indexed(&pos, &g).near(NOBODY, p, reach, |k, q| if inside(q) { grid.push(k) });
            prop_assert_eq!(scan, grid);
        }

        /// Robots that moved up to the slack since the build are still found.
        #[test]
        fn robots_that_moved_within_the_slack_are_found(
            pts in proptest::collection::vec((1.0f64..99.0, 1.0f64..59.0, -1.0f64..1.0, -1.0f64..1.0), 1..200),
            qx in 0.0f64..100.0, qy in 0.0f64..60.0,
        ) {
            let before: Vec<Vec2> = pts.iter().map(|&(x, y, _, _)| Vec2::new(x, y)).collect();
            let after: Vec<Vec2> = pts.iter().map(|&(x, y, dx, dy)| Vec2::new(x + dx * 0.7, y + dy * 0.7)).collect();
            let mut g = TeamIndex::new(100.0, 60.0);
            g.rebuild(&before, 1.0);
            let p = Vec2::new(qx, qy);
            let inside = |q: Vec2| (q - p).norm() <= 2.0;
            let want: Vec<usize> = (0..after.len()).filter(|&k| inside(after[k])).collect();
            let mut got = Vec::new();
            Teammates::indexed(&after, &g).near(NOBODY, p, 2.0, |k, q| if inside(q) { got.push(k) });
            prop_assert_eq!(want, got);
        }

        /// Looked up as sorted (no slack), filtered before ordering, or in any order, leaving out one
        /// robot or nobody, the grid finds the robots the scan finds: in index order for `near_where`, the
        /// same set for `near_in_any_order`. The robot left out is one of the team, often the one asking
        /// from its own place (whose buckets then often hold nobody else).
        #[test]
        fn every_lookup_finds_what_the_scan_finds(
            pts in proptest::collection::vec((0.0f64..100.0, 0.0f64..60.0), 1..300),
            qx in -5.0f64..105.0, qy in -5.0f64..65.0, reach in 0.0f64..9.0, slack in 0.0f64..2.0,
            asker in 0usize..400, from_asker in any::<bool>(), dense in any::<bool>(),
        ) {
            let pos: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
            let mut g = TeamIndex::new(100.0, 60.0);
            g.rebuild_as(&pos, slack, dense);
            let except = if asker < pos.len() { asker } else { NOBODY };
            let p = if from_asker && except != NOBODY { pos[except] } else { Vec2::new(qx, qy) };
            let inside = |q: Vec2| (q.x - p.x).abs() <= reach && (q.y - p.y).abs() <= reach;
            let keep = |k: usize, q: Vec2| inside(q) && !k.is_multiple_of(3);
            let want: Vec<usize> = (0..pos.len()).filter(|&k| k != except && keep(k, pos[k])).collect();
            for team in [Teammates::indexed(&pos, &g), Teammates::indexed_still(&pos, &g), Teammates::all(&pos)] {
                let mut kept = Vec::new();
                team.near_where(except, p, reach, keep, |k, _| kept.push(k));
                prop_assert_eq!(&want, &kept);
                let mut any = Vec::new();
                team.near_in_any_order(except, p, reach, |k, q| if keep(k, q) { any.push(k) });
                any.sort_unstable();
                prop_assert_eq!(&want, &any);
            }
        }

        /// A sparse grid brought up to date from its last build (robots moved a little, or some far)
        /// is the grid built from nothing: the same order, ranks, row starts and counts per bucket.
        #[test]
        fn a_grid_kept_from_build_to_build_is_the_grid_built_afresh(
            pts in proptest::collection::vec((0.0f64..100.0, 0.0f64..60.0, -1.0f64..1.0, -1.0f64..1.0), 1..300),
            ticks in 1usize..4, jump in 0usize..5,
        ) {
            let mut pos: Vec<Vec2> = pts.iter().map(|&(x, y, _, _)| Vec2::new(x, y)).collect();
            let mut kept = TeamIndex::new(100.0, 60.0);
            kept.rebuild_as(&pos, 1.0, false);
            for t in 0..ticks {
                for (k, &(_, _, dx, dy)) in pts.iter().enumerate() {
                    // some robots jump across the room, as if placed anew; the rest move a little
                    let far = jump > 0 && (k + t).is_multiple_of(jump + 1);
                    let step = if far { 40.0 } else { 1.5 };
                    pos[k] = Vec2::new(
                        (pos[k].x + dx * step).rem_euclid(100.0),
                        (pos[k].y + dy * step).rem_euclid(60.0),
                    );
                }
                kept.rebuild_as(&pos, 1.0, false);
                let mut fresh = TeamIndex::new(100.0, 60.0);
                fresh.rebuild_as(&pos, 1.0, false);
                prop_assert_eq!(&kept.keyed, &fresh.keyed);
                prop_assert_eq!(&kept.rank, &fresh.rank);
                prop_assert_eq!(&kept.starts, &fresh.starts);
                prop_assert_eq!(&kept.count, &fresh.count);
            }
        }
    }
}
