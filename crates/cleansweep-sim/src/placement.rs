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
    let starts = if let Some(s) = cfg.starts.clone() {
        if s.len() != cfg.agents {
            return Err(ConfigError::Starts(format!(
                "{} start positions for {} agents",
                s.len(),
                cfg.agents
            )));
        }
        for (i, p) in s.iter().enumerate() {
            let finite = p.x.is_finite() && p.y.is_finite();
            if !finite || !world.robot_fits(*p, 0.0) {
                return Err(ConfigError::Starts(format!(
                    "agent {i} at ({}, {}) overlaps a wall or an obstacle",
                    p.x, p.y
                )));
            }
            if s[..i]
                .iter()
                .any(|q| (*q - *p).norm() < 2.0 * world.robot_radius())
            {
                return Err(ConfigError::Starts(format!(
                    "agent {i} at ({}, {}) overlaps another agent",
                    p.x, p.y
                )));
            }
        }
        s
    } else {
        let mut s = Vec::with_capacity(cfg.agents);
        for _ in 0..cfg.agents {
            match random_free_point(world, &s, 0.1, &mut rng) {
                Some(p) => s.push(p),
                None => return Err(ConfigError::NoRoom(cfg.agents, s.len())),
            }
        }
        s
    };
    let headings = starts
        .iter()
        .map(|_| rng.random::<f64>() * std::f64::consts::TAU - std::f64::consts::PI)
        .collect();
    Ok((starts, headings))
}
