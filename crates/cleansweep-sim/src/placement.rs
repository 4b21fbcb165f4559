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
        let finite = p.x.is_finite() && p.y.is_finite();
        if !finite || !world.robot_fits(*p, 0.0) {
            return Err(ConfigError::Starts(format!(
                "agent {i} at ({}, {}) overlaps a wall or an obstacle",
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
