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
/// Places tried at a time for a piece that is due.
const TRIES: usize = 200;
/// A piece that found no place looks again this many time units later, or as soon as a piece is taken
/// away (which may leave room): in a region too small for its pieces, those left over would otherwise
/// try every time unit for the rest of the run (40 toys due in a 3 x 2.5 nook made the paper's robot
/// run 170 times as slowly in a small flat: docs/household.md, Clutter).
pub const WAIT_FOR_ROOM: u64 = 10;

/// One piece: when it is due, how long it stays, where it is and when it came and went.
#[derive(Clone, Debug)]
pub struct Piece {
    pub kind: String,
    pub r: f64,
    pub due: u64,
    /// When a due piece looks for a place next (its due time, until a look finds none).
    look_at: u64,
    pub stay: Option<u64>,
    /// Its `[[clutter]]` table, by index.
    spec: usize,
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
    /// Per `[[clutter]]` table, by place in `floor`: whether its pieces may ever appear there (in its
    /// region, with room to the solids, off the dock), and whether they may anywhere. What is left to
    /// ask at a time (room to the robots, the actors and the pieces present) is asked then.
    roomy: Vec<(Vec<bool>, bool)>,
    /// The first time at which a piece is due to appear (or look for a place again) or to be taken
    /// away: before it, [`Clutter::anything_due`] is one comparison, not a look at every piece.
    next: u64,
}

impl Clutter {
    /// The pieces of `specs`, each with its due time and stay drawn (in the order of the file).
    pub fn new(
        specs: &[ClutterSpec],
        world: &World,
        dirt: &DirtGrid,
        rng: &mut ChaCha8Rng,
    ) -> Clutter {
        let mut pieces = Vec::new();
        for (spec, s) in specs.iter().enumerate() {
            for _ in 0..s.count {
                let due = rng.random_range(s.appear[0]..=s.appear[1]).floor() as u64;
                let stay = s
                    .stay
                    .map(|[lo, hi]| (rng.random_range(lo..=hi).round() as u64).max(1));
                pieces.push(Piece {
                    kind: s.kind.clone(),
                    r: s.radius,
                    due,
                    look_at: due,
                    stay,
                    spec,
                    at: None,
                    appeared: None,
                    removed: None,
                    cells: Vec::new(),
                });
            }
        }
        let (nx, ny) = dirt.size();
        let floor: Vec<usize> = (0..nx * ny)
            .filter(|&c| dirt.approach(c).is_some())
            .collect();
        let roomy = specs
            .iter()
            .map(|s| {
                let region = s
                    .region
                    .as_ref()
                    .and_then(|name| world.regions().iter().position(|g| &g.name == name));
                let places: Vec<bool> = floor
                    .iter()
                    .map(|&c| {
                        let at = dirt.centre(c);
                        (region.is_none() || world.region_at(at) == region)
                            && world.fits(at, s.radius + PASSAGE, 0.0)
                            && world
                                .dock()
                                .is_none_or(|d| (d - at).norm() >= s.radius + DOCK_ROOM)
                    })
                    .collect();
                let any = places.contains(&true);
                (places, any)
            })
            .collect();
        let mut clutter = Clutter {
            pieces,
            floor,
            roomy,
            next: 0,
        };
        clutter.next = clutter.next_due();
        clutter
    }

    /// The first time at which a piece is due to appear or to be taken away (`u64::MAX`: never).
    fn next_due(&self) -> u64 {
        self.pieces
            .iter()
            .filter_map(|p| match (p.appeared, p.stay, p.removed) {
                (None, _, _) => Some(p.look_at),
                (Some(a), Some(stay), None) => Some(a + stay),
                _ => None,
            })
            .min()
            .unwrap_or(u64::MAX)
    }

    /// Whether a piece is due to appear or to be taken away at `t`.
    #[inline]
    pub fn anything_due(&self, t: u64) -> bool {
        t >= self.next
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
        // a piece taken away may leave room for one that is waiting
        let freed = changed;
        for k in 0..self.pieces.len() {
            let p = &self.pieces[k];
            if p.appeared.is_some() || p.due > t || (p.look_at > t && !freed) {
                continue;
            }
            let Some(at) = self.find_place(k, world, movers, rng) else {
                self.pieces[k].look_at = t + WAIT_FOR_ROOM;
                continue;
            };
            let p = &mut self.pieces[k];
            p.at = Some(at);
            p.appeared = Some(t);
            p.cells = cells_under(dirt, at, p.r);
            for &c in &p.cells {
                dirt.cover(c);
            }
            changed = true;
        }
        self.next = self.next_due();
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
        let (roomy, anywhere) = &self.roomy[piece.spec];
        // (a piece with no place at all never appears, and draws nothing)
        if !anywhere {
            return None;
        }
        let nx = world.cells().0;
        for _ in 0..TRIES {
            let place = rng.random_range(0..self.floor.len());
            if !roomy[place] {
                continue;
            }
            let c = self.floor[place];
            let at = DirtGrid::centre_of(c % nx, c / nx);
            let apart = movers
                .iter()
                .all(|m| (m.c - at).norm() >= m.r + piece.r + APART);
            let spaced = self.pieces.iter().filter(|q| q.present()).all(|q| {
                q.at.is_none_or(|b| (b - at).norm() >= q.r + piece.r + PASSAGE)
            });
            if apart && spaced {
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

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::cleanable::Cleanable;
    use rand::SeedableRng;

    /// A test's world file, read and built, and its cleanable mask from a start at (2, 2).
    fn room_of(src: &str) -> (cleansweep_world::file::WorldFile, World, Cleanable) {
        let file = cleansweep_world::file::parse(src).expect("the world file parses");
        let world = file.world().expect("the world builds");
        let cleanable = Cleanable::compute(&world, &[Vec2::new(2.0, 2.0)]);
        (file, world, cleanable)
    }

    /// The household asks `anything_due` before it lets clutter come and go: asking only then gives the
    /// same comings and goings, at the same places, as letting it come and go at every time unit, and
    /// is asked to do something only at the time units when a piece is due.
    #[test]
    fn clutter_comes_and_goes_only_when_a_piece_is_due() {
        let src = r#"
format = 1
width = 16
height = 10
[[region]]
name = "nook"
kind = "bedroom"
box = [6, 3, 16, 10]
[[clutter]]
kind = "shoe"
count = 6
radius = 0.4
appear = [0, 300]
stay = [20, 90]
[[clutter]]
kind = "toy"
count = 4
radius = 0.35
appear = [10, 200]
region = "nook"
"#;
        let (file, world, cleanable) = room_of(src);
        let record = |gated: bool| {
            let mut dirt = DirtGrid::new(&cleanable);
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let mut clutter = Clutter::new(&file.cast.clutter, &world, &dirt, &mut rng);
            let mut asked = 0;
            for t in 0..400 {
                if !gated || clutter.anything_due(t) {
                    asked += 1;
                    clutter.come_and_go(t, &world, &[], &mut dirt, &mut rng);
                }
            }
            let pieces: Vec<_> = clutter
                .pieces
                .iter()
                .map(|p| (p.at, p.appeared, p.removed))
                .collect();
            (pieces, asked)
        };
        let (every, _) = record(false);
        let (when_due, asked) = record(true);
        assert_eq!(when_due, every);
        assert!(every.iter().all(|p| p.1.is_some()), "every piece appeared");
        assert!(
            every.iter().filter(|p| p.2.is_some()).count() >= 4,
            "shoes were taken away"
        );
        // ten pieces appearing and six going: at most sixteen time units with something to do
        assert!(asked <= 16, "asked at {asked} time units");
    }

    /// Three pieces due at once in a nook with room for one, each staying five time units: the first
    /// appears at once; the others, finding no room, look again only when a piece is taken away (and
    /// then at once) or ten time units later, not at every time unit.
    #[test]
    fn a_piece_without_room_waits_for_a_piece_to_go() {
        let src = r#"
format = 1
width = 12
height = 8
[[region]]
name = "nook"
kind = "bedroom"
box = [9, 5, 12, 8]
[[clutter]]
kind = "toy"
count = 3
radius = 0.4
appear = [0, 0]
stay = [5, 5]
region = "nook"
"#;
        let (file, world, cleanable) = room_of(src);
        let mut dirt = DirtGrid::new(&cleanable);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut clutter = Clutter::new(&file.cast.clutter, &world, &dirt, &mut rng);
        let present = |c: &Clutter| c.pieces.iter().filter(|p| p.present()).count();
        let mut appeared_at = Vec::new();
        for t in 0..16 {
            clutter.come_and_go(t, &world, &[], &mut dirt, &mut rng);
            assert!(
                present(&clutter) <= 1,
                "the nook holds one piece at a time (t = {t})"
            );
            for p in &clutter.pieces {
                if p.appeared == Some(t) {
                    appeared_at.push(t);
                }
            }
            if t == 1 {
                let waiting: Vec<u64> = clutter
                    .pieces
                    .iter()
                    .filter(|p| p.appeared.is_none())
                    .map(|p| p.look_at)
                    .collect();
                assert_eq!(waiting, vec![WAIT_FOR_ROOM; 2], "the two left over wait");
                assert!(!clutter.anything_due(t), "nothing to do while they wait");
            }
        }
        // each piece goes after five time units, and the next takes its place at that time unit
        assert_eq!(appeared_at, vec![0, 5, 10]);

        // a robot (a disc, as the household hands robots over) standing in the nook until t = 3: the piece due at 0 looks again at 10, and appears then
        let mut dirt = DirtGrid::new(&cleanable);
        let mut clutter = Clutter::new(&file.cast.clutter[..1], &world, &dirt, &mut rng);
        clutter.pieces.truncate(1);
        let robot = [Disc {
            c: Vec2::new(10.0, 6.0),
            r: 0.5,
            kind: DiscKind::Person,
        }];
        let mut appeared = None;
        for t in 0..12 {
            let movers: &[Disc] = if t < 3 { &robot } else { &[] };
            clutter.come_and_go(t, &world, movers, &mut dirt, &mut rng);
            appeared = appeared.or(clutter.pieces[0].appeared);
        }
        assert_eq!(appeared, Some(WAIT_FOR_ROOM));
    }
}
