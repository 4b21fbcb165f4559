//! A whole run: [`run`] steps a [`Sim`] until the room is clean or the steps run out, and returns the
//! finished [`Run`].

use crate::config::{ConfigError, RunConfig};
use crate::sim::Sim;

pub use crate::medium::{MessageStats, MEDIUM_STREAM};
pub use crate::placement::PLACEMENT_STREAM;
pub use crate::recorder::{Frame, Recorder, RunInfo};
pub use crate::run::{Run, TraceRow};

/// Run one simulation to completion (all cleanable cells clean) or to `max_steps`.
pub fn run(cfg: &RunConfig) -> Result<Run, ConfigError> {
    let mut sim = Sim::new(cfg)?;
    while sim.tick() {}
    Ok(sim.finish())
}

/// [`run`], reporting every time unit to `observer` as it is computed (the live viewer).
pub fn run_observed(cfg: &RunConfig, observer: &mut dyn Recorder) -> Result<Run, ConfigError> {
    let mut sim = Sim::new(cfg)?;
    sim.add_recorder(Box::new(observer));
    while sim.tick() {}
    Ok(sim.finish())
}
