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
/// The most moves made before they are written back: a wave of more is moved a block at a time (its
/// robots never meet, so the blocks' order changes nothing), and the moves' list stays this short
/// however large the team.
const BLOCK: usize = 2048;
/// How many stretches' lists are made before they are read into the waves and their room reused: the
/// lists of a crowd's robots are long (a dozen teammates each), and the team's whole set of them would
/// be tens of bytes a robot.
const STRETCHES_AT_ONCE: usize = 8;

/// The waves' working lists, kept from tick to tick.
#[derive(Default)]
pub struct Waves {
    wave: Vec<u32>,
    /// The robots, wave after wave (in index order within a wave).
    order: Vec<u32>,
    /// Where each wave starts in `order`.
    starts: Vec<usize>,
    done: Vec<Moved>,
    /// Per stretch being read: the robots before each robot that it could meet, one list after another,
    /// and where each robot's list ends.
    stretches: Vec<(Vec<u32>, Vec<u32>)>,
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
            for block in self.order[self.starts[w]..self.starts[w + 1]].chunks(BLOCK) {
                let team = Teammates::indexed(pos, scene.index);
                let one = |&a: &u32| {
                    let a = a as usize;
                    motion::advance_among(scene.world, team, a, scene.discs, pos[a], scene.disp[a])
                };
                self.done.clear();
                if block.len() >= SHARED_FROM {
                    pool.install(|| {
                        block
                            .par_iter()
                            .with_min_len(CHUNK)
                            .map(one)
                            .collect_into_vec(&mut self.done)
                    });
                } else {
                    self.done.extend(block.iter().map(one));
                }
                for (&a, &m) in block.iter().zip(&self.done) {
                    let a = a as usize;
                    prev[a] = pos[a];
                    pos[a] = m.end;
                    moved[a] = m;
                }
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
        let list = |range: std::ops::Range<usize>, (met, ends): &mut (Vec<u32>, Vec<u32>)| {
            met.clear();
            ends.clear();
            for a in range {
                let da = disp[a].norm();
                if da > 0.0 {
                    // a robot that does not move meets nobody, and nobody's order depends on it
                    let reach = 2.0 * rr + da + top + 2.0 * GATHER_MARGIN;
                    still.near_in_any_order(a, pos[a], reach, |b, q| {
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
        };
        self.wave.clear();
        let mut waves = 1;
        let stretches = n.div_ceil(LISTED);
        self.stretches
            .resize_with(STRETCHES_AT_ONCE.min(stretches), Default::default);
        for first in (0..stretches).step_by(STRETCHES_AT_ONCE) {
            let batch = &mut self.stretches[..STRETCHES_AT_ONCE.min(stretches - first)];
            pool.install(|| {
                batch.par_iter_mut().enumerate().for_each(|(i, lists)| {
                    let k = first + i;
                    list(k * LISTED..((k + 1) * LISTED).min(n), lists)
                })
            });
            for (met, ends) in batch.iter() {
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A team larger than a block of moves and than the stretches listed at once, with crowds (so that
    /// there are many waves) and open floor (so that the first wave is longer than a block), moves to
    /// the same places and with the same contacts as robot after robot in index order.
    #[test]
    fn waves_in_blocks_move_as_one_robot_after_another() {
        let (side, n) = (400.0, 6000);
        let world = World::new(side, side, Vec::new()).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut pos: Vec<Vec2> = Vec::with_capacity(n);
        for a in 0..n {
            // a third of the team packed in a corner, the rest spread out
            let span = if a % 3 == 0 { 30.0 } else { side - 2.0 };
            pos.push(Vec2::new(
                rng.random_range(1.0..1.0 + span),
                rng.random_range(1.0..1.0 + span),
            ));
        }
        let disp: Vec<Vec2> = (0..n)
            .map(|a| {
                let v = Vec2::from_angle(rng.random_range(0.0..6.3)) * world.max_speed();
                if a % 7 == 0 {
                    Vec2::new(0.0, 0.0)
                } else {
                    v
                }
            })
            .collect();
        let mut index = TeamIndex::new(side, side);
        index.rebuild(&pos, world.max_speed() + 1e-9);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let scene = Scene {
            world: &world,
            index: &index,
            discs: &[],
            disp: &disp,
        };
        let mut waves = Waves::default();
        let (mut wpos, mut wprev) = (pos.clone(), pos.clone());
        let mut wmoved = vec![Moved::default(); n];
        waves.move_all(&scene, &pool, &mut wpos, &mut wprev, &mut wmoved);

        let sizes: Vec<usize> = waves.starts.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(
            n > STRETCHES_AT_ONCE * LISTED,
            "more stretches than are listed at once"
        );
        assert!(sizes[0] > BLOCK, "a wave of more than a block: {sizes:?}");
        assert!(sizes.len() > 2, "several waves: {sizes:?}");
        assert!(waves.done.len() <= BLOCK && waves.stretches.len() <= STRETCHES_AT_ONCE);

        let (mut spos, mut smoved) = (pos.clone(), vec![Moved::default(); n]);
        for a in 0..n {
            let team = Teammates::indexed(&spos, &index);
            smoved[a] = motion::advance_among(&world, team, a, &[], spos[a], disp[a]);
            spos[a] = smoved[a].end;
        }
        assert!(smoved.iter().filter(|m| m.cut).count() > 100, "robots met");
        for a in 0..n {
            assert_eq!(wmoved[a], smoved[a], "robot {a}");
            assert_eq!(wpos[a].x.to_bits(), spos[a].x.to_bits(), "robot {a}");
            assert_eq!(wpos[a].y.to_bits(), spos[a].y.to_bits(), "robot {a}");
            assert_eq!(wprev[a], pos[a], "robot {a}");
        }
    }
}
