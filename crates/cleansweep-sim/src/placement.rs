//! Where the agents start and which way they face: given starts are checked, the others drawn from the
//! run's placement stream.

use crate::config::{ConfigError, RunConfig};
use cleansweep_world::generate::random_free_point;
use cleansweep_world::{Vec2, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The RNG stream for start positions and headings.
pub const PLACEMENT_STREAM: u64 = 1 << 32;

/// The start positions and headings (radians) of the run's agents.
pub fn place_agents(cfg: &RunConfig, world: &World) -> Result<(Vec<Vec2>, Vec<f64>), ConfigError> {
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    rng.set_stream(PLACEMENT_STREAM);
    // given starts place the first agents (a world file may give fewer than the team has); the others are drawn
    let given = cfg.starts.clone().unwrap_or_default();
    if given.len() > cfg.agents {
        return Err(ConfigError::Starts(format!(
            "{} start positions for {} agents",
            given.len(),
            cfg.agents
        )));
    }
    for (i, p) in given.iter().enumerate() {
        if let Some(why) = why_it_does_not_fit(world, *p) {
            return Err(ConfigError::Starts(format!(
                "agent {i} at ({}, {}) {why}",
                p.x, p.y
            )));
        }
        if given[..i]
            .iter()
            .any(|q| (*q - *p).norm() < 2.0 * world.robot_radius())
        {
            return Err(ConfigError::Starts(format!(
                "agent {i} at ({}, {}) overlaps another agent",
                p.x, p.y
            )));
        }
    }
    let starts = draw_the_rest(world, given, cfg.agents, &mut rng)?;
    // every heading is drawn (so given ones do not shift the stream), then the given ones replace theirs
    let headings = (0..starts.len())
        .map(|i| {
            let drawn = rng.random::<f64>() * std::f64::consts::TAU - std::f64::consts::PI;
            cfg.start_headings
                .get(i)
                .copied()
                .flatten()
                .unwrap_or(drawn)
        })
        .collect();
    Ok((starts, headings))
}

/// Why a robot cannot start at `p`, or `None` when it can: not a point, outside the room (its centre
/// must keep a radius from the outer walls), or on a wall or an obstacle.
fn why_it_does_not_fit(world: &World, p: Vec2) -> Option<String> {
    if !(p.x.is_finite() && p.y.is_finite()) {
        return Some("is not a point (a coordinate is not a finite number)".into());
    }
    let (lo, hi) = world.centre_box();
    if p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y {
        return Some(format!(
            "lies outside the room: a robot's centre must lie within {}..{} x {}..{} (the room is {} x {}, the robot's radius {})",
            lo.x,
            hi.x,
            lo.y,
            hi.y,
            world.width(),
            world.height(),
            world.robot_radius()
        ));
    }
    (!world.robot_fits(p, 0.0)).then(|| "overlaps a wall or an obstacle".into())
}

/// `s` with seeded free points added until it has `agents` of them.
fn draw_the_rest(
    world: &World,
    mut s: Vec<Vec2>,
    agents: usize,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Vec2>, ConfigError> {
    s.reserve_exact(agents.saturating_sub(s.len()));
    for _ in s.len()..agents {
        match random_free_point(world, &s, 0.1, rng) {
            Some(p) => s.push(p),
            None => return Err(ConfigError::NoRoom(agents, s.len())),
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::world::Circle;

    /// A start outside the room, on an obstacle, on another start or not a point is refused with what
    /// is wrong with it; a start that fits is taken as given.
    #[test]
    fn a_start_that_does_not_fit_says_why() {
        let world = World::new(
            10.0,
            8.0,
            vec![Circle {
                x: 5.0,
                y: 4.0,
                r: 1.0,
            }],
        )
        .unwrap();
        let refused = |starts: Vec<Vec2>| {
            let mut cfg = RunConfig::paper(0);
            cfg.agents = starts.len();
            cfg.starts = Some(starts);
            place_agents(&cfg, &world).unwrap_err().to_string()
        };
        let e = refused(vec![Vec2::new(12.0, 3.0)]);
        assert!(
            e.contains("agent 0 at (12, 3) lies outside the room")
                && e.contains("0.5..9.5 x 0.5..7.5")
                && e.contains("10 x 8"),
            "{e}"
        );
        let e = refused(vec![Vec2::new(2.0, 2.0), Vec2::new(2.0, 0.3)]);
        assert!(
            e.contains("agent 1 at (2, 0.3) lies outside the room"),
            "{e}"
        );
        let e = refused(vec![Vec2::new(5.5, 4.0)]);
        assert!(
            e.contains("agent 0 at (5.5, 4) overlaps a wall or an obstacle"),
            "{e}"
        );
        let e = refused(vec![Vec2::new(2.0, 2.0), Vec2::new(2.5, 2.0)]);
        assert!(
            e.contains("agent 1 at (2.5, 2) overlaps another agent"),
            "{e}"
        );
        let e = refused(vec![Vec2::new(f64::NAN, 2.0)]);
        assert!(e.contains("is not a point"), "{e}");
        let mut cfg = RunConfig::paper(0);
        cfg.starts = Some(vec![Vec2::new(2.0, 2.0)]);
        let (starts, _) = place_agents(&cfg, &world).unwrap();
        assert_eq!(starts, vec![Vec2::new(2.0, 2.0)]);
    }
}
