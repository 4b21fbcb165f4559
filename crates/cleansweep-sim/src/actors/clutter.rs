//! Clutter: toys and shoes that appear during the run where they fit, stay a drawn while, and are taken
//! away. A piece is a solid disc while present; the dirt under it cannot be cleaned then (WORLDS.md:
//! `occluded_at_end`, and a run is complete when every cleanable cell is clean or under clutter).

use cleansweep_world::actors::{ClutterSpec, Disc, DiscKind};
use cleansweep_world::{DirtGrid, Vec2, World};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// A piece keeps this much room (units) from solids and other pieces, so that a robot passes between
/// and no floor is shut in: the floor it hides is exactly the floor under it.
pub const PASSAGE: f64 = 1.1;
/// ... and this much from robots, actors and the dock when it appears.
pub const APART: f64 = 0.2;
pub const DOCK_ROOM: f64 = 1.5;
/// A cell is under a piece when its centre is within the piece's radius and this of its centre: a robot
/// (its centre at least `r + 0.5` away) cleans at most half a unit from its centre.
pub const UNDER: f64 = 0.05;
/// Places tried per time unit for a piece that is due; one that finds none tries again the next.
const TRIES: usize = 200;

/// One piece: when it is due, how long it stays, where it is and when it came and went.
#[derive(Clone, Debug)]
pub struct Piece {
    pub kind: String,
    pub r: f64,
    pub due: u64,
    pub stay: Option<u64>,
    region: Option<String>,
    pub at: Option<Vec2>,
    pub appeared: Option<u64>,
    pub removed: Option<u64>,
    /// The cleanable cells under it while present.
    cells: Vec<usize>,
}

impl Piece {
    pub fn present(&self) -> bool {
        self.appeared.is_some() && self.removed.is_none()
    }
}

/// Every piece of the world's clutter, drawn from the clutter stream.
#[derive(Clone, Debug, Default)]
pub struct Clutter {
    pub pieces: Vec<Piece>,
    /// The cleanable cells, where pieces may appear (their centres).
    floor: Vec<usize>,
}

impl Clutter {
    /// The pieces of `specs`, each with its due time and stay drawn (in the order of the file).
    pub fn new(specs: &[ClutterSpec], dirt: &DirtGrid, rng: &mut ChaCha8Rng) -> Clutter {
        let mut pieces = Vec::new();
        for s in specs {
            for _ in 0..s.count {
                let due = rng.random_range(s.appear[0]..=s.appear[1]).floor() as u64;
                let stay = s
                    .stay
                    .map(|[lo, hi]| (rng.random_range(lo..=hi).round() as u64).max(1));
                pieces.push(Piece {
                    kind: s.kind.clone(),
                    r: s.radius,
                    due,
                    stay,
                    region: s.region.clone(),
                    at: None,
                    appeared: None,
                    removed: None,
                    cells: Vec::new(),
                });
            }
        }
        let (nx, ny) = dirt.size();
        let floor = (0..nx * ny)
            .filter(|&c| dirt.approach(c).is_some())
            .collect();
        Clutter { pieces, floor }
    }

    /// Whether a piece is due to appear or to be taken away at `t`.
    pub fn anything_due(&self, t: u64) -> bool {
        self.pieces
            .iter()
            .any(|p| match (p.appeared, p.stay, p.removed) {
                (None, _, _) => p.due <= t,
                (Some(a), Some(stay), None) => t >= a + stay,
                _ => false,
            })
    }

    /// At time `t`: take away the pieces whose stay is over, and put down the pieces that are due where
    /// they fit, apart from `movers` (robots and actors, as discs). Returns whether anything changed.
    pub fn come_and_go(
        &mut self,
        t: u64,
        world: &World,
        movers: &[Disc],
        dirt: &mut DirtGrid,
        rng: &mut ChaCha8Rng,
    ) -> bool {
        let mut changed = false;
        for k in 0..self.pieces.len() {
            let p = &mut self.pieces[k];
            if let (Some(a), Some(stay), None) = (p.appeared, p.stay, p.removed) {
                if t >= a + stay {
                    p.removed = Some(t);
                    for &c in &p.cells {
                        dirt.uncover(c);
                    }
                    changed = true;
                }
            }
        }
        for k in 0..self.pieces.len() {
            if self.pieces[k].appeared.is_some() || self.pieces[k].due > t {
                continue;
            }
            if let Some(at) = self.find_place(k, world, movers, rng) {
                let p = &mut self.pieces[k];
                p.at = Some(at);
                p.appeared = Some(t);
                p.cells = cells_under(dirt, at, p.r);
                for &c in &p.cells {
                    dirt.cover(c);
                }
                changed = true;
            }
        }
        changed
    }

    fn find_place(
        &self,
        k: usize,
        world: &World,
        movers: &[Disc],
        rng: &mut ChaCha8Rng,
    ) -> Option<Vec2> {
        let piece = &self.pieces[k];
        let region = piece
            .region
            .as_ref()
            .and_then(|name| world.regions().iter().position(|g| &g.name == name));
        if self.floor.is_empty() {
            return None;
        }
        let nx = world.cells().0;
        for _ in 0..TRIES {
            let c = self.floor[rng.random_range(0..self.floor.len())];
            let at = Vec2::new((c % nx) as f64 + 0.5, (c / nx) as f64 + 0.5);
            if region.is_some() && world.region_at(at) != region {
                continue;
            }
            let fits = world.fits(at, piece.r + PASSAGE, 0.0);
            let apart = movers
                .iter()
                .all(|m| (m.c - at).norm() >= m.r + piece.r + APART);
            let spaced = self.pieces.iter().filter(|q| q.present()).all(|q| {
                q.at.is_none_or(|b| (b - at).norm() >= q.r + piece.r + PASSAGE)
            });
            let off_dock = world
                .dock()
                .is_none_or(|d| (d - at).norm() >= piece.r + DOCK_ROOM);
            if fits && apart && spaced && off_dock {
                return Some(at);
            }
        }
        None
    }

    /// The present pieces as discs.
    pub fn discs(&self, out: &mut Vec<Disc>) {
        for p in &self.pieces {
            if let (true, Some(c)) = (p.present(), p.at) {
                out.push(Disc {
                    c,
                    r: p.r,
                    kind: DiscKind::Clutter,
                });
            }
        }
    }

    /// Cleanable cells under present pieces.
    pub fn cells_under_present(&self) -> usize {
        self.pieces
            .iter()
            .filter(|p| p.present())
            .map(|p| p.cells.len())
            .sum()
    }
}

/// The cleanable cells whose centre lies within `r + UNDER` of `at`.
pub fn cells_under(dirt: &DirtGrid, at: Vec2, r: f64) -> Vec<usize> {
    let (nx, ny) = dirt.size();
    let reach = r + UNDER;
    let i0 = (at.x - reach).floor().max(0.0) as usize;
    let j0 = (at.y - reach).floor().max(0.0) as usize;
    let i1 = ((at.x + reach).ceil() as usize).min(nx);
    let j1 = ((at.y + reach).ceil() as usize).min(ny);
    let mut out = Vec::new();
    for j in j0..j1 {
        for i in i0..i1 {
            let c = j * nx + i;
            if dirt.approach(c).is_some() && (dirt.centre(c) - at).norm2() < reach * reach {
                out.push(c);
            }
        }
    }
    out
}
