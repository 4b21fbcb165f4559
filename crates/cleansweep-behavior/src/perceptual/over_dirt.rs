//! over-dirt: whether the area under the robot, or a short way ahead along its heading, is dirty.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::geometry::ray_circle_entry;
use cleansweep_world::Vec2;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "over_dirt",
    paper_name: "over-dirt",
    kind: SchemaKind::OverDirt,
    class: SchemaClass::Perceptual,
    doc: "True when a dirty cell's centre lies within half a swath of the robot's centre, or of the stretch `ahead` units along its heading (cut short at the first obstacle or wall).",
    source: "paper section II; SCHEMAS.md pitfall 5 (test the swath under the robot or a short way ahead)",
    params: &[ParamSpec {
        name: "ahead",
        kind: ParamKind::Real,
        default: 1.0,
        min: 0.0,
        max: 100.0,
        unit: "units",
        doc: "how far ahead along the heading the sensor looks",
    }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

/// Most circles in a ray's x-strip for the strip to be the cheaper way to find those it can meet.
const STRIP_MOST: usize = 24;
/// Most circles in a world for its strips to be worth a look: in a bigger one a strip crosses the room
/// (thousands of circles) and even finding its ends costs two searches through a long list.
const STRIP_WORLD_MOST: usize = 512;

/// How far the robot can go from `p` along the unit vector `u` before touching a surface (at most `len`).
pub fn clear_distance(s: &Sensors, p: Vec2, u: Vec2, len: f64) -> f64 {
    clear_distance_within(s, p, u, len, len)
}

/// [`clear_distance`], exact when it is less than `within` (at most `len`): only the surfaces that the
/// first `within` of the way can meet are looked at; beyond, the answer is `within` or more.
fn clear_distance_within(s: &Sensors, p: Vec2, u: Vec2, len: f64, within: f64) -> f64 {
    let w = s.world;
    let d = u * len;
    let mut frac: f64 = 1.0;
    // the stretch whose surfaces are looked at (the fractions are of the whole way, `d`)
    let end = p + u * within;
    let rr = w.robot_radius();
    // circles: the x-strip of the ray when it holds few (a room of the paper's size), else the short lists
    // of the squares along the ray (a big room, where a strip crosses thousands); both see every circle
    // the ray can meet
    let strip = if w.obstacles().len() <= STRIP_WORLD_MOST {
        w.near_x(p.x.min(end.x) - rr, p.x.max(end.x) + rr)
    } else {
        &[]
    };
    let (ylo, yhi) = (p.y.min(end.y) - rr, p.y.max(end.y) + rr);
    let mut by_circle = 1.0f64;
    let mut circle = |o: &cleansweep_world::Circle| {
        if o.y + o.r >= ylo && o.y - o.r <= yhi {
            if let Some(f) = ray_circle_entry(p, d, o.centre(), o.r + rr) {
                by_circle = by_circle.min(f);
            }
        }
        true
    };
    let few = w.obstacles().len() <= STRIP_WORLD_MOST && strip.len() <= STRIP_MOST;
    if few {
        strip.iter().for_each(|o| {
            circle(o);
        });
    }
    let mut by_edge = 1.0f64;
    if !few || !w.edges().is_empty() {
        w.visit_near_segment(
            p,
            end,
            |o| few || circle(o),
            |e| {
                if let Some((f, _)) = e.entry(p, d, rr) {
                    by_edge = by_edge.min(f);
                }
                true
            },
        );
    }
    frac = frac.min(by_circle).min(by_edge);
    let (lo, hi) = w.centre_box();
    for (pv, dv, l, h) in [(p.x, d.x, lo.x, hi.x), (p.y, d.y, lo.y, hi.y)] {
        if pv + dv > h && dv > 0.0 {
            frac = frac.min(((h - pv) / dv).max(0.0));
        }
        if pv + dv < l && dv < 0.0 {
            frac = frac.min(((l - pv) / dv).max(0.0));
        }
    }
    frac * len
}

/// How far beyond the first dirt along the look a surface must lie for that dirt to count as in view
/// without looking again (units): far above rounding.
const DIRT_MARGIN: f64 = 1e-6;

/// The look runs from the robot's centre to the first surface along its heading, at most `ahead` away,
/// and finds dirt within half a swath of it. Finding that surface is the costly part, so the first dirt
/// along the whole look is found first: with none there is none on a look cut short, and only the
/// surfaces before that dirt are looked for; when one is there, the look is cut at it as always. (In the
/// paper's room this is 1.2% fewer instructions than casting the ray first; in a big world it is most of
/// the look's cost saved.)
pub fn sense(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let ahead = params[0];
    let p = s.position;
    let half = s.world.swath_width() / 2.0;
    if ahead <= 0.0 {
        out.set_flag(s.dirt.any_dirty_near_segment(p, p, half));
        return;
    }
    let u = s.heading_dir;
    let Some(first) = s.dirt.first_dirty_along(p, u, ahead, half) else {
        out.set_flag(false);
        return;
    };
    if first == 0.0 {
        // dirt within half a swath of the centre: over dirt, whatever lies ahead (no surface to find)
        out.set_flag(true);
        return;
    }
    let within = (first + DIRT_MARGIN).min(ahead);
    let clear = clear_distance_within(s, p, u, ahead, within);
    out.set_flag(clear >= within || s.dirt.any_dirty_near_segment(p, p + u * clear, half));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perceptual::known_map::KnownMap;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::{Circle, DirtGrid, World};

    #[test]
    fn looks_under_and_ahead_but_not_through_obstacles() {
        let w = World::new(
            20.0,
            10.0,
            vec![Circle {
                x: 10.0,
                y: 5.5,
                r: 1.0,
            }],
        )
        .unwrap();
        let mut dirt = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(2.5, 5.5)]));
        // clean the row y in [5, 6) up to x = 8
        dirt.clean_segment(Vec2::new(0.5, 5.5), Vec2::new(7.5, 5.5), 0.5);
        // leave only cells well beyond the obstacle dirty in that row
        let map = KnownMap::default();
        let mut s = Sensors::alone(&w, &dirt, &map, Vec2::new(4.5, 5.5), Vec2::from_angle(0.0));
        let mut out = PerceptValue::default();
        sense(&[0.0], &s, &mut out);
        assert!(!out.flag(), "clean under the robot");
        sense(&[3.0], &s, &mut out);
        assert!(
            !out.flag(),
            "cell 8's centre is 1.0 beyond the end of a 3-unit look"
        );
        sense(&[3.6], &s, &mut out);
        assert!(
            out.flag(),
            "cell 8's centre is 0.4 beyond the end of a 3.6-unit look"
        );
        s.heading_dir = Vec2::from_angle(std::f64::consts::PI);
        sense(&[3.6], &s, &mut out);
        assert!(!out.flag(), "behind is clean");
        // ahead of the obstacle: the clear stretch ends at x = 8.5
        assert!(
            (clear_distance(&s, Vec2::new(4.5, 5.5), Vec2::new(1.0, 0.0), 10.0) - 4.0).abs() < 1e-9
        );
    }

    /// The look that finds the first dirt before it looks for surfaces answers as the plain look (cut at
    /// the first surface, then searched for dirt) at every place and heading tried, on a floor of patches
    /// of dirt: in a world of more than [`STRIP_WORLD_MOST`] circles, whose surfaces are found through
    /// the squares along the look, and in one of fewer, found through the look's strip.
    #[test]
    fn the_look_that_finds_dirt_first_answers_as_the_plain_look() {
        for (side, spacing) in [(26, 2.4), (9, 6.9)] {
            the_look_answers_as_the_plain_look_among(side, spacing);
        }
    }

    fn the_look_answers_as_the_plain_look_among(side: usize, spacing: f64) {
        use rand::{Rng, SeedableRng};
        let mut circles = Vec::new();
        for i in 0..side {
            for j in 0..side {
                circles.push(Circle {
                    x: 1.6 + i as f64 * spacing,
                    y: 1.6 + j as f64 * spacing,
                    r: 0.3 + 0.02 * ((i * 7 + j * 3) % 10) as f64,
                });
            }
        }
        assert_eq!(circles.len() > STRIP_WORLD_MOST, side > 20);
        let w = World::new(64.0, 64.0, circles).unwrap();
        let mut dirt = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(2.8, 2.8)]));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..300 {
            let a = Vec2::new(rng.random_range(0.0..64.0), rng.random_range(0.0..64.0));
            let b = a + Vec2::from_angle(rng.random_range(0.0..6.3)) * rng.random_range(0.0..12.0);
            dirt.clean_segment(a, b, 1.5);
        }
        let (mut seen, mut dirty) = (0, 0);
        for _ in 0..20_000 {
            let p = Vec2::new(rng.random_range(0.5..63.5), rng.random_range(0.5..63.5));
            if !w.fits(p, w.robot_radius(), 0.0) {
                continue;
            }
            let map = KnownMap::default();
            let s = Sensors::alone(
                &w,
                &dirt,
                &map,
                p,
                Vec2::from_angle(rng.random_range(0.0..6.3)),
            );
            let ahead = [1.0, 3.0, 6.0, 20.0][seen % 4];
            let u = s.heading_dir;
            let plain = dirt.any_dirty_near_segment(
                p,
                p + u * clear_distance(&s, p, u, ahead),
                w.swath_width() / 2.0,
            );
            let mut out = PerceptValue::default();
            sense(&[ahead], &s, &mut out);
            assert_eq!(out.flag(), plain, "at {p:?} heading {u:?}, ahead {ahead}");
            seen += 1;
            dirty += plain as usize;
        }
        assert!(
            seen > 10_000 && dirty > seen / 10 && dirty < seen * 9 / 10,
            "{seen} {dirty}"
        );
    }
}
