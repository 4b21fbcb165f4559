//! A large team's moves on the run's threads, with the bytes of moving one robot after another.
//!
//! Robots move in index order, each against the others where they are at that moment: a robot sees the
//! new places of the robots before it and the old places of those after it. Two robots can only meet
//! when their starts are closer than their radii and both moves (and a hair of contact margin); every
//! other pair's order changes nothing. So a robot's *wave* is one more than the latest wave of the
//! robots before it that it could meet (0 for none), and the robots of one wave never meet each other:
//! they move at once, each against the places left by the waves before. Every robot sees what it sees
//! moving in turn, on any number of threads.

use cleansweep_world::actors::Disc;
use cleansweep_world::motion::{self, Moved, GATHER_MARGIN};
use cleansweep_world::team::{TeamIndex, Teammates};
use cleansweep_world::{Vec2, World};
use rayon::prelude::*;

/// From this many robots in a wave, its moves are shared out over the threads.
const SHARED_FROM: usize = 64;
/// The fewest moves one thread takes at a time.
const CHUNK: usize = 16;
/// How many robots' lists of whom they could meet one thread makes at a time.
const LISTED: usize = 256;

/// The waves' working lists, kept from tick to tick.
#[derive(Default)]
pub struct Waves {
    wave: Vec<u32>,
    /// The robots, wave after wave (in index order within a wave).
    order: Vec<u32>,
    /// Where each wave starts in `order`.
    starts: Vec<usize>,
    done: Vec<(u32, Moved)>,
}

/// What the moves are made in and of: the world, the team's buckets (sorted at the start of the tick)
/// and the household's discs; `disp[a]`: robot `a`'s commanded move, clipped to the top speed.
pub struct Scene<'a> {
    pub world: &'a World,
    pub index: &'a TeamIndex,
    pub discs: &'a [Disc],
    pub disp: &'a [Vec2],
}

impl Waves {
    /// Move every robot (`pos` from where it stands to where its move ends; `prev`: where it stood),
    /// returning each one's move in `moved` (by index).
    pub fn move_all(
        &mut self,
        scene: &Scene<'_>,
        pool: &rayon::ThreadPool,
        pos: &mut [Vec2],
        prev: &mut [Vec2],
        moved: &mut [Moved],
    ) {
        self.sort_into_waves(scene, pool, pos);
        for w in 0..self.starts.len() - 1 {
            let members = &self.order[self.starts[w]..self.starts[w + 1]];
            let team = Teammates::indexed(pos, scene.index);
            let one = |&a: &u32| {
                let a = a as usize;
                let m =
                    motion::advance_among(scene.world, team, a, scene.discs, pos[a], scene.disp[a]);
                (a as u32, m)
            };
            self.done.clear();
            if members.len() >= SHARED_FROM {
                pool.install(|| {
                    members
                        .par_iter()
                        .with_min_len(CHUNK)
                        .map(one)
                        .collect_into_vec(&mut self.done)
                });
            } else {
                self.done.extend(members.iter().map(one));
            }
            for &(a, m) in &self.done {
                let a = a as usize;
                prev[a] = pos[a];
                pos[a] = m.end;
                moved[a] = m;
            }
        }
    }

    /// Each robot's wave (from the places at the start of the move), then the robots in wave order. The
    /// robots each one could meet are listed on the threads; the waves follow from the lists in index
    /// order.
    fn sort_into_waves(&mut self, scene: &Scene<'_>, pool: &rayon::ThreadPool, pos: &[Vec2]) {
        let n = pos.len();
        let world = scene.world;
        let rr = world.robot_radius();
        let top = world.max_speed();
        let still = Teammates::indexed_still(pos, scene.index);
        let disp = scene.disp;
        // per stretch of robots: the robots before each that it could meet, one list after another
        let list = |range: std::ops::Range<usize>| {
            let mut met = Vec::new();
            let mut ends = Vec::with_capacity(range.len());
            for a in range {
                let da = disp[a].norm();
                if da > 0.0 {
                    // a robot that does not move meets nobody, and nobody's order depends on it
                    let reach = 2.0 * rr + da + top + 2.0 * GATHER_MARGIN;
                    still.near_in_any_order(pos[a], reach, |b, q| {
                        let db = if b < a { disp[b].norm() } else { 0.0 };
                        if db > 0.0
                            && (q - pos[a]).norm() <= 2.0 * rr + da + db + 2.0 * GATHER_MARGIN
                        {
                            met.push(b as u32);
                        }
                    });
                }
                ends.push(met.len() as u32);
            }
            (met, ends)
        };
        let stretches: Vec<(Vec<u32>, Vec<u32>)> = pool.install(|| {
            (0..n.div_ceil(LISTED))
                .into_par_iter()
                .map(|k| list(k * LISTED..((k + 1) * LISTED).min(n)))
                .collect()
        });
        self.wave.clear();
        let mut waves = 1;
        for (met, ends) in &stretches {
            let mut from = 0;
            for &end in ends {
                let wave = met[from..end as usize]
                    .iter()
                    .map(|&b| self.wave[b as usize] + 1)
                    .max()
                    .unwrap_or(0);
                from = end as usize;
                self.wave.push(wave);
                waves = waves.max(wave as usize + 1);
            }
        }
        // a counting sort: the robots of each wave, in index order
        self.starts.clear();
        self.starts.resize(waves + 1, 0);
        for &w in &self.wave {
            self.starts[w as usize + 1] += 1;
        }
        for w in 0..waves {
            self.starts[w + 1] += self.starts[w];
        }
        let mut next = self.starts.clone();
        self.order.clear();
        self.order.resize(n, 0);
        for (a, &w) in self.wave.iter().enumerate() {
            self.order[next[w as usize]] = a as u32;
            next[w as usize] += 1;
        }
    }
}
