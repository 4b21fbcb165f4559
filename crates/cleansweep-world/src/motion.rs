//! Moving a disc robot with contact.
//!
//! The robot's centre moves along the commanded displacement until it first touches a surface (an
//! obstacle grown by the robot radius, a wall of the centre box, or another robot grown to twice the
//! radius). There the move is cut short, and what is left of it slides along the surface: its component
//! into the surface is removed. A move is resolved in at most [`MAX_CONTACTS`] contacts; a robot wedged
//! between surfaces simply stops. Each contact rests [`CONTACT_GAP`] off the surface met (the pitfall list
//! of `SCHEMAS.md`: stopping without sliding froze robots), and a move that still ends inside a surface
//! (wedged between surfaces closer than that gap) stays where it started: the robot never overlaps anything.

use crate::actors::{Disc, DiscKind};
use crate::geometry::{ray_circle_entry, Vec2};
use crate::shape::Edge;
use crate::team::Teammates;
use crate::world::World;
use std::cell::RefCell;

/// How far from a surface a robot comes to rest after a contact.
pub const CONTACT_GAP: f64 = 1e-9;
/// Most contacts resolved within one move.
pub const MAX_CONTACTS: usize = 4;

/// Where a move ended, whether it was cut short at a contact (one collision), and its impact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moved {
    pub end: Vec2,
    pub cut: bool,
    /// The move's first contact with a solid (a circle, a wall or polygon, the room's walls; not another
    /// robot), if it had one.
    pub impact: Option<Impact>,
}

/// A move cut short by a solid (WORLDS.md): the robot's speed toward the surface at the contact
/// (units per time unit; its energy is the square), and whether the solid is fragile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    pub speed: f64,
    pub fragile: bool,
}

enum Hit {
    /// A circle (grown by the robot radius): a solid's (with whether it is fragile) or another robot's.
    Circle(Vec2, f64, Option<bool>),
    /// A wall's or polygon's edge, and the outward normal at the contact.
    Edge(Edge, Vec2),
    Wall(Vec2),
}

/// Move a robot centred at `p` by `disp`, with contact. `others` are the other robots' centres.
pub fn advance(world: &World, others: &[Vec2], p: Vec2, disp: Vec2) -> Moved {
    advance_skipping(world, others, usize::MAX, p, disp)
}

/// [`advance`], where `robots` holds every robot's centre and `me` is this robot's index in it.
pub fn advance_skipping(world: &World, robots: &[Vec2], me: usize, p: Vec2, disp: Vec2) -> Moved {
    advance_among(world, Teammates::all(robots), me, &[], p, disp)
}

/// [`advance_skipping`] in a household: the people, pets and present clutter (`discs`) stop the robot
/// too; clutter is a solid (its impacts count), people and pets are not.
pub fn advance_among(
    world: &World,
    robots: Teammates<'_>,
    me: usize,
    discs: &[Disc],
    p: Vec2,
    disp: Vec2,
) -> Moved {
    let body = Body {
        radius: world.robot_radius(),
        robot: me,
        disc: usize::MAX,
    };
    advance_body(world, robots, discs, body, p, disp)
}

/// Who is moving: a disc of `radius` that is robot `robot` or disc `disc` of the lists (`usize::MAX`:
/// neither), so that it does not collide with itself.
#[derive(Clone, Copy, Debug)]
pub struct Body {
    pub radius: f64,
    pub robot: usize,
    pub disc: usize,
}

/// Move a disc `body` centred at `p` by `disp`, with contact against the world's solids, the room's walls,
/// the robots (of the world's robot radius) and the household's discs.
pub fn advance_body(
    world: &World,
    robots: Teammates<'_>,
    discs: &[Disc],
    body: Body,
    p: Vec2,
    disp: Vec2,
) -> Moved {
    let me = body.robot;
    if !robots.is_indexed() {
        // a small team: every robot, at every contact
        return advance_meeting(world, discs, body, p, disp, || {
            robots
                .pos
                .iter()
                .copied()
                .enumerate()
                .filter(move |&(k, _)| k != me)
        });
    }
    // a large team: the robots the whole move could meet, gathered once. The move never strays further
    // than its length and the margin from `p`, so a robot whose centre is further than that and the two
    // radii cannot be met, nor overlapped where the move ends: every contact's look, from where the move
    // has come, for what is left of it, lies inside this circle.
    let reach0 = body.radius + disp.norm() + world.robot_radius() + GATHER_MARGIN;
    MET.with(|met| {
        let mut met = met.borrow_mut();
        met.clear();
        robots.near_in_any_order(me, p, reach0, |k, q| {
            if (q - p).norm2() <= reach0 * reach0 {
                met.push((k, q));
            }
        });
        advance_meeting(world, discs, body, p, disp, || met.iter().copied())
    })
}

/// [`advance_body`], where `met()` lists the robots (index, centre) the move may meet.
#[inline(always)]
fn advance_meeting<I: Iterator<Item = (usize, Vec2)>>(
    world: &World,
    discs: &[Disc],
    body: Body,
    p: Vec2,
    disp: Vec2,
    met: impl Fn() -> I,
) -> Moved {
    let rb = body.radius;
    let rr = world.robot_radius();
    slide(world, rb, p, disp, |p, rem, contacts| {
        let reach = rb + rem.norm();
        for o in world.near(p, reach) {
            if (o.y - p.y).abs() > o.r + reach {
                continue;
            }
            contacts.circle(p, rem, o.centre(), o.r + rb, Some(world.is_fragile(o)));
        }
        if !world.edges().is_empty() {
            for e in world.near_edges(p, reach) {
                contacts.edge(p, rem, e, rb);
            }
        }
        contacts.robots(p, rem, rb, rr, met());
        for (k, d) in discs.iter().enumerate() {
            let big_r = d.r + rb;
            if k == body.disc
                || (d.c.x - p.x).abs() > rem.norm() + big_r
                || (d.c.y - p.y).abs() > rem.norm() + big_r
            {
                continue;
            }
            // clutter is a solid (never fragile); people and pets are not
            contacts.circle(
                p,
                rem,
                d.c,
                big_r,
                (d.kind == DiscKind::Clutter).then_some(false),
            );
        }
    })
}

/// How much further than the move the robots gathered for it reach (units): the resting places after a
/// contact keep a hair off the surface, so a move never strays further than its length by more than this.
pub const GATHER_MARGIN: f64 = 0.01;

thread_local! {
    /// Each thread's robots gathered for a move.
    static MET: RefCell<Vec<(usize, Vec2)>> = const { RefCell::new(Vec::new()) };
}

/// The first contact of a move among the surfaces a scene offers (see [`slide`]); or, when probing a
/// resting place, the deepest overlap with any of them.
pub struct Contacts {
    first: Option<(f64, Hit)>,
    probe: bool,
    depth: f64,
}

impl Contacts {
    fn new(probe: bool) -> Contacts {
        Contacts {
            first: None,
            probe,
            depth: 0.0,
        }
    }

    /// Whether the scene is asked for overlaps at a place rather than for the first contact of a move.
    #[inline]
    pub fn probing(&self) -> bool {
        self.probe
    }

    #[inline]
    fn consider(&mut self, s: f64, h: Hit) {
        if self.first.as_ref().is_none_or(|(fs, _)| s < *fs) {
            self.first = Some((s, h));
        }
    }

    /// The room's walls: the box `lo`-`hi` that the centre stays in.
    #[inline]
    fn walls(&mut self, p: Vec2, rem: Vec2, lo: Vec2, hi: Vec2) {
        if rem.x > 0.0 && p.x + rem.x > hi.x {
            self.consider(
                ((hi.x - p.x) / rem.x).max(0.0),
                Hit::Wall(Vec2::new(-1.0, 0.0)),
            );
        }
        if rem.x < 0.0 && p.x + rem.x < lo.x {
            self.consider(
                ((lo.x - p.x) / rem.x).max(0.0),
                Hit::Wall(Vec2::new(1.0, 0.0)),
            );
        }
        if rem.y > 0.0 && p.y + rem.y > hi.y {
            self.consider(
                ((hi.y - p.y) / rem.y).max(0.0),
                Hit::Wall(Vec2::new(0.0, -1.0)),
            );
        }
        if rem.y < 0.0 && p.y + rem.y < lo.y {
            self.consider(
                ((lo.y - p.y) / rem.y).max(0.0),
                Hit::Wall(Vec2::new(0.0, 1.0)),
            );
        }
    }

    #[inline]
    fn overlap(&mut self, dist2: f64, reach: f64) {
        if dist2 < reach * reach {
            self.depth = self.depth.max(reach - dist2.sqrt());
        }
    }

    /// A circle at `c` that the moving centre touches at distance `big_r` (the radii summed); `solid`:
    /// whether it is a solid, and then whether fragile (`None`: a robot, a person, a pet).
    #[inline]
    pub fn circle(&mut self, p: Vec2, rem: Vec2, c: Vec2, big_r: f64, solid: Option<bool>) {
        if self.probe {
            self.overlap((p - c).norm2(), big_r);
        } else if let Some(s) = ray_circle_entry(p, rem, c, big_r) {
            self.consider(s, Hit::Circle(c, big_r, solid));
        }
    }

    /// The robots `met` (index, centre) of radius `rr`, touched by a body of radius `rb`: only the first met
    /// counts, and of those met at once the lowest index (what a look in index order finds, in whatever
    /// order they come).
    #[inline]
    pub fn robots(
        &mut self,
        p: Vec2,
        rem: Vec2,
        rb: f64,
        rr: f64,
        met: impl Iterator<Item = (usize, Vec2)>,
    ) {
        let big_r = rb + rr;
        if self.probe {
            for (_, q) in met {
                self.overlap((p - q).norm2(), big_r);
            }
            return;
        }
        let reach = rb + rem.norm() + rr;
        let mut first: Option<(f64, usize, Vec2)> = None;
        for (k, q) in met {
            if (q.x - p.x).abs() > reach || (q.y - p.y).abs() > reach {
                continue;
            }
            if let Some(s) = ray_circle_entry(p, rem, q, big_r) {
                if first.is_none_or(|(fs, fk, _)| s < fs || s == fs && k < fk) {
                    first = Some((s, k, q));
                }
            }
        }
        if let Some((s, _, q)) = first {
            self.consider(s, Hit::Circle(q, big_r, None));
        }
    }

    /// An edge of a wall or polygon, touched by a body of radius `rb`.
    #[inline]
    pub fn edge(&mut self, p: Vec2, rem: Vec2, e: &Edge, rb: f64) {
        if self.probe {
            self.overlap(e.dist2(p), e.half + rb);
        } else if let Some((s, n)) = e.entry(p, rem, rb) {
            self.consider(s, Hit::Edge(*e, n));
        }
    }
}

/// The box that the centre of a disc of radius `rb` stays in: the room's walls.
pub fn centre_box(world: &World, rb: f64) -> (Vec2, Vec2) {
    (
        Vec2::new(rb, rb),
        Vec2::new(world.width() - rb, world.height() - rb),
    )
}

/// Move a disc of radius `rb` centred at `p` by `disp`, with contact: `scene(p, rem, contacts)` offers every
/// surface that the move from `p` by `rem` may touch (of contacts at the same point of the move, the one
/// offered first is taken); the room's walls are added here. Cut short at the first contact, the rest
/// of the move slides along the surface, for at most [`MAX_CONTACTS`] contacts. A move cut short is then
/// checked where it ends: the scene is asked again with `rem` zero and `contacts` probing, and offers the
/// same surfaces through [`Contacts`]' methods, which then measure overlaps (see `Look`).
pub fn slide(
    world: &World,
    rb: f64,
    p: Vec2,
    disp: Vec2,
    mut scene: impl FnMut(Vec2, Vec2, &mut Contacts),
) -> Moved {
    let (lo, hi) = centre_box(world, rb);
    let start = p;
    let mut p = p;
    let mut rem = disp;
    let mut cut = false;
    let mut impact = None;
    let mut contacts_left = MAX_CONTACTS;
    // The scene is asked in this one place (so that it is inlined here): first for the next contact of
    // what is left of the move; then, once a cut move is resolved, whether it ends inside a surface
    // (see `Look`) and, if it does, how deep its start lies.
    let mut look = Look::Move;
    loop {
        if look == Look::Move && (contacts_left == 0 || rem.norm2() < 1e-24) {
            // A robot that ended a resolved move against a wall it started on may sit a hair outside
            // the box after sliding along a circle: clamp (a no-op in all other cases).
            p = Vec2::new(p.x.clamp(lo.x, hi.x), p.y.clamp(lo.y, hi.y));
            if !cut {
                break;
            }
            look = Look::End;
        }
        let mut contacts = Contacts::new(look != Look::Move);
        let (at, along) = match look {
            Look::Move => (p, rem),
            Look::End => (p, Vec2::ZERO),
            Look::Start(_) => (start, Vec2::ZERO),
        };
        scene(at, along, &mut contacts);
        match look {
            Look::Move => {}
            Look::End if contacts.depth > 0.0 => {
                look = Look::Start(contacts.depth);
                continue;
            }
            Look::End => break,
            Look::Start(end_depth) => {
                if contacts.depth < end_depth {
                    p = start;
                }
                break;
            }
        }
        contacts_left -= 1;
        contacts.walls(p, rem, lo, hi);
        let Some((s, hit)) = contacts.first else {
            p += rem;
            rem = Vec2::ZERO;
            continue;
        };
        cut = true;
        let (rest, normal, fragile) = rest_at(p + rem * s, hit, rb, lo, hi);
        p = rest;
        // the first contact with a solid: the speed toward it is the move's (one time unit long)
        // component into the surface
        if let (None, Some(fragile)) = (impact, fragile) {
            impact = Some(Impact {
                speed: (-rem.dot(normal)).max(0.0),
                fragile,
            });
        }
        let left = rem * (1.0 - s);
        let into = left.dot(normal);
        rem = if into < 0.0 {
            left - normal * into
        } else {
            left
        };
    }
    Moved {
        end: p,
        cut,
        impact,
    }
}

/// What [`slide`] asks its scene. Each contact rests the body a hair off the surface it met, along that
/// surface's normal; wedged between surfaces closer than that hair (a crowd, a tight corner), the last
/// rest can lie a hair inside a surface met before. Such a move ends where it started, unless that is
/// deeper in.
#[derive(Clone, Copy, PartialEq)]
enum Look {
    /// The first contact of what is left of the move.
    Move,
    /// Whether the resolved move ends inside a surface.
    End,
    /// How deep the start lies, the end lying this deep.
    Start(f64),
}

/// Where a body of radius `rb` rests after touching `hit` at `touch` (a hair outside the surface, on
/// its normal through the contact), the normal, and whether the surface is a solid and then fragile.
#[inline]
fn rest_at(touch: Vec2, hit: Hit, rb: f64, lo: Vec2, hi: Vec2) -> (Vec2, Vec2, Option<bool>) {
    match hit {
        Hit::Circle(c, big_r, fragile) => {
            let n = (touch - c).unit();
            (c + n * (big_r + CONTACT_GAP), n, fragile)
        }
        Hit::Edge(e, n0) => {
            let q = e.nearest(touch);
            let off = touch - q;
            let n = if off.norm2() > 0.0 { off.unit() } else { n0 };
            (q + n * (e.half + rb + CONTACT_GAP), n, Some(e.fragile))
        }
        Hit::Wall(n) => {
            let rest = Vec2::new(
                touch.x.clamp(lo.x + CONTACT_GAP, hi.x - CONTACT_GAP),
                touch.y.clamp(lo.y + CONTACT_GAP, hi.y - CONTACT_GAP),
            );
            (rest, n, Some(false))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Circle;
    use proptest::prelude::*;

    fn room() -> World {
        World::new(
            10.0,
            10.0,
            vec![Circle {
                x: 5.0,
                y: 5.0,
                r: 1.0,
            }],
        )
        .unwrap()
    }

    #[test]
    fn impacts_measure_the_speed_toward_the_surface_and_know_fragile_solids() {
        use crate::shape::Polygon;
        use crate::SolidInfo;
        let mut table = Polygon::from_box(7.0, 1.0, 9.0, 3.0);
        table.fragile = true;
        let w = World::with_solids(
            10.0,
            10.0,
            vec![Circle {
                x: 5.0,
                y: 5.0,
                r: 1.0,
            }],
            Vec::new(),
            vec![table],
        )
        .unwrap()
        .with_circle_info(vec![SolidInfo {
            kind: Some("vase".into()),
            fragile: true,
        }])
        .unwrap();
        // head on into the circle at full speed: speed 1, fragile
        let m = advance(&w, &[], Vec2::new(5.0, 2.9), Vec2::new(0.0, 1.0));
        let i = m.impact.unwrap();
        assert!(m.cut && (i.speed - 1.0).abs() < 1e-12 && i.fragile, "{m:?}");
        // at 30 degrees to the table's side: the speed toward it is half the move's
        let d = Vec2::new(30f64.to_radians().sin(), 30f64.to_radians().cos()) * 0.8;
        let m = advance(&w, &[], Vec2::new(6.3, 1.5), d);
        let i = m.impact.unwrap();
        assert!((i.speed - 0.4).abs() < 1e-9 && i.fragile, "{m:?}");
        // the room's walls are solids, never fragile
        let m = advance(&w, &[], Vec2::new(1.0, 8.0), Vec2::new(-0.9, 0.0));
        assert!(!m.impact.unwrap().fragile && (m.impact.unwrap().speed - 0.9).abs() < 1e-12);
        // another robot is no solid: a collision, no impact
        let m = advance(
            &w,
            &[Vec2::new(2.5, 8.0)],
            Vec2::new(1.2, 8.0),
            Vec2::new(0.8, 0.0),
        );
        assert!(m.cut && m.impact.is_none(), "{m:?}");
    }

    #[test]
    fn free_move_is_exact() {
        let m = advance(&room(), &[], Vec2::new(1.0, 1.0), Vec2::new(0.6, 0.8));
        assert_eq!(
            m,
            Moved {
                end: Vec2::new(1.6, 1.8),
                cut: false,
                impact: None
            }
        );
    }

    #[test]
    fn head_on_contact_stops_at_the_surface() {
        let m = advance(&room(), &[], Vec2::new(2.8, 5.0), Vec2::new(1.0, 0.0));
        assert!(m.cut);
        assert!((m.end.x - 3.5).abs() < 1e-6 && (m.end.y - 5.0).abs() < 1e-12);
    }

    #[test]
    fn oblique_contact_slides() {
        // hits the wall at x = 9.5 and slides up
        let m = advance(&room(), &[], Vec2::new(9.0, 2.0), Vec2::new(0.8, 0.6));
        assert!(m.cut);
        assert!((m.end.x - 9.5).abs() < 1e-6);
        assert!((m.end.y - (2.0 + 0.6)).abs() < 1e-9);
    }

    #[test]
    fn other_robots_block() {
        let m = advance(
            &room(),
            &[Vec2::new(3.0, 1.0)],
            Vec2::new(1.5, 1.0),
            Vec2::new(1.0, 0.0),
        );
        assert!(m.cut);
        assert!((m.end.x - 2.0).abs() < 1e-6);
    }

    /// A large team's move among the robots it gathers once (within its length, the two radii and the
    /// margin) is the move among every robot of the team, looked at at every contact: a crowd of 70 in a
    /// room of 12 x 12 with two circles, each robot moving in turn against the others' new places, for 60
    /// time units.
    #[test]
    fn a_move_among_the_robots_it_gathers_is_the_move_among_all() {
        use crate::team::TeamIndex;
        use rand::{Rng, SeedableRng};
        let w = World::new(
            12.0,
            12.0,
            vec![
                Circle {
                    x: 4.0,
                    y: 6.0,
                    r: 1.0,
                },
                Circle {
                    x: 8.0,
                    y: 5.0,
                    r: 0.7,
                },
            ],
        )
        .unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut team: Vec<Vec2> = Vec::new();
        while team.len() < 70 {
            let p = Vec2::new(rng.random_range(0.5..11.5), rng.random_range(0.5..11.5));
            if w.robot_fits(p, 0.0) && team.iter().all(|q| (*q - p).norm() >= 1.0) {
                team.push(p);
            }
        }
        let (mut met, mut cut) = (0, 0);
        for _ in 0..60 {
            let mut index = TeamIndex::new(12.0, 12.0);
            // every robot may have moved by a top speed since the index was made
            index.rebuild(&team, w.max_speed() + 1e-9);
            for me in 0..team.len() {
                let to = Vec2::new(6.0, 6.0) - team[me];
                let disp = (to.unit() + Vec2::from_angle(rng.random_range(0.0..6.3))).clip(1.0);
                let all = advance_among(&w, Teammates::all(&team), me, &[], team[me], disp);
                let gathered = advance_among(
                    &w,
                    Teammates::indexed(&team, &index),
                    me,
                    &[],
                    team[me],
                    disp,
                );
                assert_eq!(gathered, all, "robot {me}");
                cut += usize::from(all.cut);
                met += usize::from(
                    team.iter()
                        .enumerate()
                        .any(|(k, q)| k != me && (*q - all.end).norm() < 1.0 + 1e-6),
                );
                team[me] = all.end;
            }
        }
        assert!(
            met > 1000 && cut > 1000,
            "a crowd: {met} moves ended against a robot, {cut} cut"
        );
    }

    /// Two rooms joined by a door in a thick wall, and a solid polygon in one of them.
    fn walled() -> World {
        use crate::shape::{Polygon, Wall};
        World::with_solids(
            12.0,
            8.0,
            vec![Circle {
                x: 3.0,
                y: 2.0,
                r: 0.6,
            }],
            vec![
                Wall {
                    points: vec![[6.0, 0.0], [6.0, 3.0]],
                    thickness: 0.3,
                },
                Wall {
                    points: vec![[6.0, 4.6], [6.0, 8.0], [9.0, 8.0]],
                    thickness: 0.3,
                },
            ],
            vec![Polygon {
                points: vec![[8.0, 2.0], [10.5, 2.5], [9.0, 5.0]],
                kind: None,
                fragile: true,
            }],
        )
        .unwrap()
    }

    #[test]
    fn a_wall_stops_a_robot_at_its_surface_and_lets_it_slide() {
        let w = walled();
        let m = advance(&w, &[], Vec2::new(5.0, 1.0), Vec2::new(1.0, 0.0));
        assert!(m.cut);
        assert!((m.end.x - (6.0 - 0.15 - 0.5)).abs() < 1e-6, "{:?}", m.end);
        // obliquely: it slides along the wall, never into it
        let m = advance(&w, &[], Vec2::new(5.2, 1.0), Vec2::new(0.6, 0.8));
        assert!(
            m.cut && m.end.x <= 6.0 - 0.65 + 1e-9 && m.end.y > 1.5,
            "{:?}",
            m.end
        );
        // through the door: no contact
        let m = advance(&w, &[], Vec2::new(5.4, 3.8), Vec2::new(1.0, 0.0));
        assert!(!m.cut && (m.end.x - 6.4).abs() < 1e-12);
        assert!(
            !w.robot_fits(Vec2::new(9.0, 3.0), 0.0),
            "inside the polygon"
        );
        assert!(
            !w.robot_fits(Vec2::new(6.5, 1.0), 0.0),
            "overlapping the wall"
        );
    }

    proptest! {
        /// In rooms with walls and a polygon, a robot moved anyhow never comes nearer to a wall than its
        /// radius plus half the thickness, to a polygon or circle than its radius, at any resting point,
        /// and passes from one room to the other only through the door.
        #[test]
        fn never_overlaps_walls_or_polygons(x in 0.5f64..11.5, y in 0.5f64..7.5, a in 0.0f64..6.3, steps in 1usize..150) {
            let w = walled();
            prop_assume!(w.robot_fits(Vec2::new(x, y), 0.0));
            let mut p = Vec2::new(x, y);
            for k in 0..steps {
                let dir = Vec2::from_angle(a + k as f64 * 0.61) * (0.3 + (k % 3) as f64 * 0.35);
                let m = advance(&w, &[], p, dir);
                prop_assert!(w.robot_fits(m.end, 1e-9), "overlap at {:?} from {:?}", m.end, p);
                // it changes sides of the dividing wall only through the door (y in 3.0 to 4.6, and a
                // move is at most one unit long)
                if (p.x - 6.0).signum() != (m.end.x - 6.0).signum() {
                    prop_assert!(p.y > 2.65 && p.y < 4.95 && m.end.y > 2.65 && m.end.y < 4.95, "crossed the wall: {:?} -> {:?}", p, m.end);
                }
                prop_assert!((m.end - p).norm() <= dir.norm() + 1e-9);
                p = m.end;
            }
        }
    }

    proptest! {
        /// A crowd pushing into the slot between two circles (narrower than a robot), every robot moving
        /// against the others' new places: no robot ever overlaps a circle or another robot, not even by a
        /// hair (a rest off one surface used to leave a wedged robot a hair inside another).
        #[test]
        fn a_wedged_crowd_never_overlaps(dx in -0.3f64..0.3, dy in -0.3f64..0.3, turn in 0.0f64..6.3) {
            let w = World::new(12.0, 12.0, vec![
                Circle { x: 5.0, y: 6.0, r: 1.0 },
                Circle { x: 7.2, y: 6.0, r: 1.0 },
            ]).unwrap();
            let mut team: Vec<Vec2> = (0..12)
                .map(|k| Vec2::new(2.0 + (k % 6) as f64 * 1.6 + dx, 2.0 + (k / 6) as f64 * 1.3 + dy))
                .collect();
            let target = Vec2::new(6.1, 6.0);
            for t in 0..80 {
                for me in 0..team.len() {
                    let p = team[me];
                    let wobble = Vec2::from_angle(turn + (t * 7 + me * 3) as f64 * 0.9) * 0.3;
                    let disp = ((target - p).unit() + wobble).clip(1.0);
                    let m = advance_skipping(&w, &team, me, p, disp);
                    for c in w.obstacles() {
                        prop_assert!((m.end - c.centre()).norm() >= c.r + 0.5, "robot {me} inside a circle at {:?} (t {t})", m.end);
                    }
                    for (k, q) in team.iter().enumerate() {
                        prop_assert!(k == me || (m.end - *q).norm() >= 1.0, "robots {me} and {k} overlap at t {t}");
                    }
                    team[me] = m.end;
                }
            }
        }
    }

    proptest! {
        #[test]
        fn never_overlaps(x in 0.5f64..9.5, y in 0.5f64..9.5, a in 0.0f64..6.3, steps in 1usize..200) {
            let w = room();
            prop_assume!(w.robot_fits(Vec2::new(x, y), 0.0));
            let mut p = Vec2::new(x, y);
            let d = Vec2::from_angle(a);
            for k in 0..steps {
                let dir = Vec2::from_angle(a + k as f64 * 0.37) * 0.5 + d * 0.5;
                let m = advance(&w, &[], p, dir);
                prop_assert!(w.robot_fits(m.end, 1e-12), "overlap at {:?}", m.end);
                prop_assert!((m.end - p).norm() <= dir.norm() + 1e-9);
                p = m.end;
            }
        }
    }
}
