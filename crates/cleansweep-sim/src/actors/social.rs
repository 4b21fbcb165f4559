//! The social force (Helbing & Molnar 1995; the exponential form of Helbing, Farkas & Vicsek 2000): an
//! actor relaxes toward its desired velocity and is pushed off robots, other actors, clutter and the
//! solids near it; then it moves with contact, so that it never overlaps anything.
//!
//! The constants are in the engine's units (1 unit = the robot's diameter, about 0.34 m; 1 time unit about
//! 1.13 s). Helbing's relaxation time of 0.5 s is about 0.44 time units; his `A = 2000 N` on an 80 kg
//! walker is 25 m/s^2, about 94 units per time unit squared, with `B = 0.08 m`. A robot vacuum is a small
//! thing on the floor that people notice late and step round early, so the interaction here is softer and
//! longer (`A` 12, `B` 0.6 units), and weighted by what lies ahead (`LAMBDA`).

use cleansweep_world::actors::Disc;
use cleansweep_world::motion::{advance_body, centre_box, slide, Body};
use cleansweep_world::shape::Edge;
use cleansweep_world::team::Teammates;
use cleansweep_world::world::WIDE_REACH;
use cleansweep_world::{Vec2, World};

/// Relaxation time toward the desired velocity (time units).
pub const TAU: f64 = 0.45;
/// Strength and range of the repulsion between an actor and robots, actors, clutter.
pub const A_OTHERS: f64 = 12.0;
pub const B_OTHERS: f64 = 0.6;
/// ... and between an actor and the world's solids (walls, furniture).
pub const A_SOLIDS: f64 = 8.0;
pub const B_SOLIDS: f64 = 0.25;
/// How much what lies behind counts (Helbing's anisotropy: 1 = as much as ahead).
pub const LAMBDA: f64 = 0.35;
/// Beyond this many ranges (`B`) of gap, nothing pushes (the force is below 2% of its strength).
const CUTOFF: f64 = 4.0;

/// An actor's body as the force moves it.
#[derive(Clone, Copy, Debug)]
pub struct Mover {
    pub pos: Vec2,
    pub vel: Vec2,
    pub radius: f64,
    pub max_speed: f64,
}

/// Where an actor wants to be: head for `target` at `speed`, stopping `stop_within` of it.
#[derive(Clone, Copy, Debug)]
pub struct Goal {
    pub target: Vec2,
    pub speed: f64,
    pub stop_within: f64,
}

impl Goal {
    /// Whether a body at `p` is where it wants to be.
    pub fn arrived(&self, p: Vec2) -> bool {
        (self.target - p).norm() <= self.stop_within
    }

    /// The desired velocity from `p`: toward the target, slowing as it comes within a unit of the stop.
    fn desired(&self, p: Vec2) -> Vec2 {
        let d = self.target - p;
        let dist = d.norm();
        let left = dist - self.stop_within;
        if left <= 0.0 || dist == 0.0 {
            return Vec2::new(0.0, 0.0);
        }
        d * (self.speed.min(2.0 * left) / dist)
    }
}

/// What the surroundings of a body at `p` (moving along `heading`) do to it: the sum of their pushes, and
/// its clearance, the gap to the nearest surface looked at.
struct Surroundings<'c, 'w> {
    p: Vec2,
    heading: Vec2,
    force: Vec2,
    clearance: f64,
    /// The sub-step's longest move: surfaces nearer than this are kept in `close`, for the test of the
    /// move actually made.
    watch: f64,
    /// (The caller's: a few hundred bytes, set up once and never moved.)
    close: &'c mut Close<'w>,
}

/// The surfaces within a sub-step's longest move of a body: what its move might touch, in the order the
/// contact move looks at them (solids' circles, edges, then robots and other discs).
struct Close<'w> {
    solids: Kept<(Vec2, f64)>,
    edges: Kept<Option<&'w Edge>>,
    others: Kept<(Vec2, f64)>,
}

/// Up to [`CLOSE`] items; more overflow, and the move is resolved against the world's lists.
struct Kept<T: Copy + Default> {
    items: [T; CLOSE],
    n: usize,
    overflow: bool,
}

impl<T: Copy + Default> Kept<T> {
    fn new() -> Self {
        Kept {
            items: [T::default(); CLOSE],
            n: 0,
            overflow: false,
        }
    }

    #[inline]
    fn keep(&mut self, item: T) {
        if self.n == CLOSE {
            self.overflow = true;
        } else {
            self.items[self.n] = item;
            self.n += 1;
        }
    }

    fn iter(&self) -> impl Iterator<Item = &T> {
        self.items[..self.n].iter()
    }
}

/// How many close surfaces of each kind a sub-step keeps.
const CLOSE: usize = 6;

/// A margin on the free-move test (units): the contact gap, far beyond rounding.
const FREE_MARGIN: f64 = 1e-9;

impl Close<'_> {
    fn new() -> Self {
        Close {
            solids: Kept::new(),
            edges: Kept::new(),
            others: Kept::new(),
        }
    }

    /// Whether every surface the move could touch is kept.
    fn complete(&self) -> bool {
        !(self.solids.overflow || self.edges.overflow || self.others.overflow)
    }

    /// The contact move among the close surfaces (what [`advance_body`] finds among the world's lists,
    /// since every surface the move can reach is kept).
    fn slide(&self, world: &World, rb: f64, p: Vec2, step: Vec2) -> Vec2 {
        let moved = slide(world, rb, p, step, |p, rem, contacts| {
            for &(c, big_r) in self.solids.iter() {
                contacts.circle(p, rem, c, big_r, None);
            }
            for &e in self.edges.iter().flatten() {
                contacts.edge(p, rem, e, rb);
            }
            for &(c, big_r) in self.others.iter() {
                contacts.circle(p, rem, c, big_r, None);
            }
        });
        moved.end
    }
}

impl<'c, 'w> Surroundings<'c, 'w> {
    /// The repulsion from a robot or another actor or clutter at `q`, whose surface is `reach` apart from
    /// the body's centre at contact.
    #[inline(always)]
    fn other(&mut self, q: Vec2, reach: f64) {
        if self.push(q, reach, A_OTHERS, B_OTHERS) < self.watch {
            self.close.others.keep((q, reach));
        }
    }

    /// The repulsion from a solid's circle.
    #[inline(always)]
    fn solid(&mut self, q: Vec2, reach: f64) {
        if self.push(q, reach, A_SOLIDS, B_SOLIDS) < self.watch {
            self.close.solids.keep((q, reach));
        }
    }

    /// The repulsion from a solid's edge, whose surface is `grow` apart from the body's centre at contact.
    #[inline(always)]
    fn edge(&mut self, e: &'w Edge, grow: f64) {
        let gap = self.push(e.nearest(self.p), e.half + grow, A_SOLIDS, B_SOLIDS);
        if gap < self.watch {
            self.close.edges.keep(Some(e));
        }
    }

    /// The push of a surface `reach` from the point `q` (added to the force), and its gap.
    // one copy, called from every kind of surface: the sub-step's code stays small enough to stay in the
    // instruction cache between time units (the robots' code runs in between)
    #[inline(never)]
    fn push(&mut self, q: Vec2, reach: f64, a: f64, b: f64) -> f64 {
        let d = self.p - q;
        let dist = d.norm();
        let gap = dist - reach;
        self.clearance = self.clearance.min(gap);
        if gap > CUTOFF * b || dist == 0.0 {
            return gap;
        }
        let n = d * (1.0 / dist);
        // an obstacle ahead (n against the heading) counts fully; one behind by LAMBDA
        let cos = -n.dot(self.heading);
        let w = LAMBDA + (1.0 - LAMBDA) * (1.0 + cos) / 2.0;
        self.force += n * (a * decay(gap * (-1.0 / b)) * w);
        gap
    }
}

/// `e^x` for the force's decays (`x` from `-CUTOFF` to a little above 0), within 7e-16 of `libm::exp`
/// (relative): `x = (32 m + j) ln 2 / 32 + r` with `|r| <= ln 2 / 64`, so `e^x = 2^m 2^(j/32) e^r`,
/// with `e^r` from its Taylor polynomial of degree 6 (in Estrin's order: a short chain of dependent
/// operations). Plain arithmetic in a fixed order, so every machine computes the same bits; without
/// `libm::exp`'s branches and range checks, and 1.5 times as fast in a chain of dependent calls. `x` is
/// clamped to `[-700, 700]`.
#[inline]
fn decay(x: f64) -> f64 {
    // ln 2 / 32 in two parts, the first with enough trailing zero bits that `n` times it is exact
    const LN2_32_HI: f64 = 6.931_471_803_691_238e-1 / 32.0;
    const LN2_32_LO: f64 = 1.908_214_929_270_587_7e-10 / 32.0;
    let x = x.clamp(-700.0, 700.0);
    // the nearest integer (ties to even) by adding and taking away 1.5 * 2^52: plain arithmetic, where
    // `f64::round` would be a call on CPUs without SSE4.1's rounding instruction
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let n = (x * (32.0 * std::f64::consts::LOG2_E) + ROUND) - ROUND;
    let r = (x - n * LN2_32_HI) - n * LN2_32_LO;
    let r2 = r * r;
    let e_r = (1.0 + r)
        + r2 * (0.5 + r * (1.0 / 6.0))
        + (r2 * r2) * ((1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0));
    let n = n as i64;
    let (m, j) = (n.div_euclid(32), n.rem_euclid(32) as usize);
    e_r * f64::from_bits(TWO_TO_THE_J_32[j]) * f64::from_bits(((m + 1023) as u64) << 52)
}

/// `2^(j / 32)` for `j` in `0..32`, correctly rounded (the bits of the doubles).
const TWO_TO_THE_J_32: [u64; 32] = [
    0x3ff0000000000000,
    0x3ff059b0d3158574,
    0x3ff0b5586cf9890f,
    0x3ff11301d0125b51,
    0x3ff172b83c7d517b,
    0x3ff1d4873168b9aa,
    0x3ff2387a6e756238,
    0x3ff29e9df51fdee1,
    0x3ff306fe0a31b715,
    0x3ff371a7373aa9cb,
    0x3ff3dea64c123422,
    0x3ff44e086061892d,
    0x3ff4bfdad5362a27,
    0x3ff5342b569d4f82,
    0x3ff5ab07dd485429,
    0x3ff6247eb03a5585,
    0x3ff6a09e667f3bcd,
    0x3ff71f75e8ec5f74,
    0x3ff7a11473eb0187,
    0x3ff82589994cce13,
    0x3ff8ace5422aa0db,
    0x3ff93737b0cdc5e5,
    0x3ff9c49182a3f090,
    0x3ffa5503b23e255d,
    0x3ffae89f995ad3ad,
    0x3ffb7f76f2fb5e47,
    0x3ffc199bdd85529c,
    0x3ffcb720dcef9069,
    0x3ffd5818dcfba487,
    0x3ffdfc97337b9b5f,
    0x3ffea4afa2a490da,
    0x3fff50765b6e4540,
];

/// The longest sub-step (units): a person at full speed (3.8) takes two.
pub const MAX_STEP: f64 = 2.0;

/// How many sub-steps a body needs this time unit: each moves it at most [`MAX_STEP`], and little enough that
/// the world's wide lists of nearby solids answer the contact test (its radius plus the step within
/// [`WIDE_REACH`]).
pub fn substeps(m: &Mover, goal: Option<Goal>) -> usize {
    let speed = m.vel.norm().max(goal.map_or(0.0, |g| g.speed));
    let step = (WIDE_REACH - m.radius - 0.05).clamp(0.25, MAX_STEP);
    // `ceil` without a call (speeds are small and never negative)
    let q = speed / step;
    let n = q as usize;
    (n + usize::from((n as f64) < q)).max(1)
}

/// A sub-step's length: `dt` time units, over which the relaxation decays by `exp(-dt / TAU)`.
#[derive(Clone, Copy, Debug)]
pub struct Span {
    pub dt: f64,
    decay: f64,
}

impl Span {
    /// One of `n` equal sub-steps of a time unit.
    pub fn of(n: usize) -> Span {
        let dt = 1.0 / n as f64;
        Span {
            dt,
            decay: libm::exp(-dt / TAU),
        }
    }
}

/// Who else is about: the robots, and the household's discs, of which the moving body is `me`.
#[derive(Clone, Copy)]
struct Around<'a> {
    robots: &'a [Vec2],
    discs: &'a [Disc],
    me: usize,
}

/// One sub-step `span` for disc `me` of `discs` (its body `m`), toward `goal` (none: stand): the pushes
/// of its surroundings, then the move.
pub fn substep(
    world: &World,
    robots: &[Vec2],
    discs: &[Disc],
    me: usize,
    m: &mut Mover,
    goal: Option<Goal>,
    span: Span,
) {
    let dt = span.dt;
    let desired = goal.map_or(Vec2::new(0.0, 0.0), |g| g.desired(m.pos));
    // the relaxation toward the desired velocity, integrated exactly over the sub-step (stable for any
    // dt); the pushes are added as forces
    let relaxed = desired + (m.vel - desired) * span.decay;
    let heading = if m.vel.norm2() > 1e-12 {
        m.vel.unit()
    } else {
        desired.unit()
    };
    let mut close = Close::new();
    let around = Around { robots, discs, me };
    let s = Surroundings::of(world, around, m, heading, dt, &mut close);
    let v = (relaxed + s.force * dt).clip(m.max_speed);
    if v.norm2() < 1e-18 {
        m.vel = v;
        return;
    }
    let p = m.pos;
    m.pos = s.moved(world, around, m.radius, v * dt);
    // what it really did: moved freely, stopped short, or slid along a surface
    m.vel = (m.pos - p) * (1.0 / dt);
}

impl<'c, 'w> Surroundings<'c, 'w> {
    /// What pushes a body `m` (disc `around.me`) heading along `heading`, and how far it may move
    /// before it could touch anything: people, pets and clutter outside the box `near` are more than
    /// `near - radius - robot radius` away; solids outside the list for `reach` are more than `reach -
    /// radius` away; then the room's box. The surfaces within the sub-step's longest move are kept.
    #[inline(always)]
    fn of(
        world: &'w World,
        around: Around<'_>,
        m: &Mover,
        heading: Vec2,
        dt: f64,
        close: &'c mut Close<'w>,
    ) -> Surroundings<'c, 'w> {
        let Around { robots, discs, me } = around;
        let p = m.pos;
        let near = CUTOFF * B_OTHERS + m.radius + 1.0;
        let rr = world.robot_radius();
        // the wide lists' whole reach: the solids beyond the force's cutoff push nothing (and are summed
        // in the same order), but their gaps make the clearance as long as the lists can vouch for, so
        // that a sub-step at full speed is usually free
        let reach = WIDE_REACH;
        let vouched = (near - m.radius - rr).min(reach - m.radius);
        let (lo, hi) = centre_box(world, m.radius);
        let mut s = Surroundings {
            p,
            heading,
            force: Vec2::ZERO,
            clearance: vouched
                .min(p.x - lo.x)
                .min(p.y - lo.y)
                .min(hi.x - p.x)
                .min(hi.y - p.y),
            // the longest move of the sub-step (its speed is clipped to the body's), within what the lists
            // and boxes vouch for
            watch: (m.max_speed * dt + 1e-6).min(vouched),
            close,
        };
        // (the tests are combined without short cuts: one branch per robot or disc, not three)
        for &q in robots {
            if ((q.x - p.x).abs() < near) & ((q.y - p.y).abs() < near) {
                s.other(q, rr + m.radius);
            }
        }
        for (k, d) in discs.iter().enumerate() {
            let reach = near + d.r;
            if (k != me) & ((d.c.x - p.x).abs() < reach) & ((d.c.y - p.y).abs() < reach) {
                s.other(d.c, d.r + m.radius);
            }
        }
        if let Some((circles, edges)) = world.wide_lists(p) {
            for o in circles {
                s.solid(o.centre(), o.r + m.radius);
            }
            let all = world.edges();
            for &k in edges {
                s.edge(&all[k as usize], m.radius);
            }
        } else {
            s.beyond_the_lists(world, reach, m.radius);
        }
        s
    }

    /// The solids near a body outside the room's squares (or in a world without wide lists): through
    /// the world's general queries (rare, and kept out of the sub-step's hot code).
    #[cold]
    #[inline(never)]
    fn beyond_the_lists(&mut self, world: &'w World, reach: f64, radius: f64) {
        for o in world.near(self.p, reach) {
            self.solid(o.centre(), o.r + radius);
        }
        for e in world.near_edges(self.p, reach) {
            self.edge(e, radius);
        }
    }

    /// Where the body (radius `rb`, disc `around.me`) ends, moved by `step` from where the surroundings were
    /// taken, with contact: free when it is clear of everything by more than the step; the contact move
    /// among the kept surfaces when every surface it can reach is kept; otherwise the contact move
    /// against the world's lists. All three give what [`advance_body`] gives.
    fn moved(&self, world: &World, around: Around<'_>, rb: f64, step: Vec2) -> Vec2 {
        let p = self.p;
        let length = step.norm();
        if length < self.clearance - FREE_MARGIN {
            return p + step;
        }
        if length + 1e-6 <= self.watch && self.close.complete() {
            return self.close.slide(world, rb, p, step);
        }
        let body = Body {
            radius: rb,
            robot: usize::MAX,
            disc: around.me,
        };
        advance_body(
            world,
            Teammates::all(around.robots),
            around.discs,
            body,
            p,
            step,
        )
        .end
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::actors::DiscKind;
    use cleansweep_world::shape::Wall;
    use cleansweep_world::world::Circle;
    use proptest::prelude::*;

    /// A room with a wall, a table-sized circle and, in the tests, a robot and a pet.
    fn room() -> World {
        World::with_solids(
            12.0,
            10.0,
            vec![Circle {
                x: 8.0,
                y: 3.0,
                r: 1.0,
            }],
            vec![Wall {
                points: vec![[4.0, 0.0], [4.0, 6.0]],
                thickness: 0.2,
            }],
            Vec::new(),
        )
        .unwrap()
    }

    /// The force's `e^x` is `libm::exp` to a few ulps over its range and beyond, and its table is
    /// `2^(j / 32)`.
    #[test]
    fn the_decay_is_the_exponential() {
        for (j, &bits) in TWO_TO_THE_J_32.iter().enumerate() {
            let want = libm::exp2(j as f64 / 32.0);
            assert!(
                (f64::from_bits(bits) - want).abs() <= f64::EPSILON * want,
                "2^({j}/32)"
            );
        }
        for k in 0..=2_000_000 {
            let x = -5.0 + k as f64 * 3.0e-6;
            let (got, want) = (decay(x), libm::exp(x));
            assert!(
                ((got - want) / want).abs() < 7e-16,
                "e^{x}: {got} against {want}"
            );
        }
        for x in [-700.0, -100.0, -20.0, 20.0, 700.0] {
            let (got, want) = (decay(x), libm::exp(x));
            assert!(
                ((got - want) / want).abs() < 1e-14,
                "e^{x}: {got} against {want}"
            );
        }
        assert_eq!(decay(0.0), 1.0);
    }

    proptest! {
        /// However a sub-step's move is resolved (free, among the kept surfaces, or against the world's
        /// lists), it ends exactly where the contact move against the world's lists ends.
        #[test]
        fn every_way_of_moving_gives_the_contact_move(
            x in 0.6f64..11.4, y in 0.6f64..9.4, dx in -1.0f64..1.0, dy in -1.0f64..1.0,
            len in 0.0f64..2.5, dt in prop::sample::select(vec![1.0, 0.5, 1.0 / 3.0]),
        ) {
            let w = room();
            let robots = [Vec2::new(6.0, 7.0)];
            let pet = Disc { c: Vec2::new(9.5, 6.5), r: 0.4, kind: DiscKind::Pet };
            let p = Vec2::new(x, y);
            prop_assume!(w.fits(p, 0.6, 0.0)
                && (p - robots[0]).norm() >= 0.6 + w.robot_radius()
                && (p - pet.c).norm() >= 0.6 + pet.r);
            let me = Disc { c: p, r: 0.6, kind: DiscKind::Person };
            let discs = [me, pet];
            let m = Mover { pos: p, vel: Vec2::ZERO, radius: 0.6, max_speed: 3.8 };
            let step = Vec2::new(dx, dy).unit() * len;
            let mut close = Close::new();
            let around = Around { robots: &robots, discs: &discs, me: 0 };
            let s = Surroundings::of(&w, around, &m, Vec2::new(1.0, 0.0), dt, &mut close);
            let body = Body { radius: 0.6, robot: usize::MAX, disc: 0 };
            let expected = advance_body(&w, Teammates::all(&robots), &discs, body, p, step).end;
            let got = s.moved(&w, around, 0.6, step);
            prop_assert_eq!(got, expected);
        }

        /// Whether a sub-step's move is free (clear of everything by more than the step) or resolved with
        /// contact, the person ends where it fits, apart from the robot and the pet.
        #[test]
        fn a_sub_step_never_ends_in_anything(
            x in 0.6f64..11.4, y in 0.6f64..9.4, vx in -3.8f64..3.8, vy in -3.8f64..3.8,
            tx in 0.0f64..12.0, ty in 0.0f64..10.0,
        ) {
            let w = room();
            let robot = Vec2::new(6.0, 7.0);
            let pet = Disc { c: Vec2::new(9.5, 6.5), r: 0.4, kind: DiscKind::Pet };
            let p = Vec2::new(x, y);
            let clear = |q: Vec2| w.fits(q, 0.6, 0.0)
                && (q - robot).norm() >= 0.6 + w.robot_radius()
                && (q - pet.c).norm() >= 0.6 + pet.r;
            prop_assume!(clear(p));
            let mut m = Mover { pos: p, vel: Vec2::new(vx, vy), radius: 0.6, max_speed: 3.8 };
            let me = Disc { c: p, r: 0.6, kind: DiscKind::Person };
            let goal = Goal { target: Vec2::new(tx, ty), speed: 3.8, stop_within: 0.3 };
            let span = Span::of(substeps(&m, Some(goal)));
            for _ in 0..2 {
                substep(&w, &[robot], &[me, pet], 0, &mut m, Some(goal), span);
                prop_assert!(clear(m.pos), "ended at {:?}", m.pos);
            }
        }
    }
}
