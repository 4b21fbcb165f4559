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
use cleansweep_world::motion::{advance_body, Body};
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

/// The repulsion on a body at `p` moving along `heading` from a disc at `q` whose surfaces are `reach`
/// apart at contact.
#[inline]
fn push(p: Vec2, heading: Vec2, q: Vec2, reach: f64, a: f64, b: f64) -> Vec2 {
    let d = p - q;
    let dist = d.norm();
    let gap = dist - reach;
    if gap > CUTOFF * b || dist == 0.0 {
        return Vec2::new(0.0, 0.0);
    }
    let n = d * (1.0 / dist);
    // an obstacle ahead (n against the heading) counts fully; one behind by LAMBDA
    let cos = -n.dot(heading);
    let w = LAMBDA + (1.0 - LAMBDA) * (1.0 + cos) / 2.0;
    n * (a * libm::exp(-gap / b) * w)
}

/// The longest sub-step (units): a person at full speed (3.8) takes two.
pub const MAX_STEP: f64 = 2.0;

/// How many sub-steps a body needs this time unit: each moves it at most [`MAX_STEP`], and little enough that
/// the world's wide lists of nearby solids answer the contact test (its radius plus the step within
/// [`WIDE_REACH`]).
pub fn substeps(m: &Mover, goal: Option<Goal>) -> usize {
    let speed = m.vel.norm().max(goal.map_or(0.0, |g| g.speed));
    let step = (WIDE_REACH - m.radius - 0.05).clamp(0.25, MAX_STEP);
    ((speed / step).ceil() as usize).max(1)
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

/// One sub-step `span` for disc `me` of `discs` (its body `m`), toward `goal` (none: stand).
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
    // dt); the pushes below are added as forces
    let relaxed = desired + (m.vel - desired) * span.decay;
    let mut f = Vec2::ZERO;
    let heading = if m.vel.norm2() > 1e-12 {
        m.vel.unit()
    } else {
        desired.unit()
    };
    let p = m.pos;
    let near = CUTOFF * B_OTHERS + m.radius + 1.0;
    let rr = world.robot_radius();
    for &q in robots {
        if (q.x - p.x).abs() < near && (q.y - p.y).abs() < near {
            f += push(p, heading, q, rr + m.radius, A_OTHERS, B_OTHERS);
        }
    }
    for (k, d) in discs.iter().enumerate() {
        if k != me && (d.c.x - p.x).abs() < near + d.r && (d.c.y - p.y).abs() < near + d.r {
            f += push(p, heading, d.c, d.r + m.radius, A_OTHERS, B_OTHERS);
        }
    }
    // the solids within the force's reach (the wide short lists answer it)
    let reach = (m.radius + CUTOFF * B_SOLIDS).min(WIDE_REACH);
    for o in world.near(p, reach) {
        f += push(p, heading, o.centre(), o.r + m.radius, A_SOLIDS, B_SOLIDS);
    }
    if !world.edges().is_empty() {
        for e in world.near_edges(p, reach) {
            f += push(
                p,
                heading,
                e.nearest(p),
                e.half + m.radius,
                A_SOLIDS,
                B_SOLIDS,
            );
        }
    }
    let v = (relaxed + f * dt).clip(m.max_speed);
    if v.norm2() < 1e-18 {
        m.vel = v;
        return;
    }
    let body = Body {
        radius: m.radius,
        robot: usize::MAX,
        disc: me,
    };
    let moved = advance_body(world, robots, discs, body, m.pos, v * dt);
    // what it really did: stopped short, or slid along a surface
    m.vel = (moved.end - m.pos) * (1.0 / dt);
    m.pos = moved.end;
}
