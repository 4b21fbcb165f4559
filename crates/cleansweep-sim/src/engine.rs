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
    Ok(run_until(cfg, &mut || true)?.expect("a run never asked to stop ends"))
}

/// About how many agent-steps go by between two questions to a run's `go_on` (a few hundredths of a
/// second of computing).
pub const ASK_EVERY: u64 = 1 << 16;

/// [`run`], asking `go_on` about every [`ASK_EVERY`] agent-steps whether to go on: `None` when it said
/// no (a host's way to stop a long run, such as Python's Ctrl-C). Asking changes nothing in the run.
pub fn run_until(
    cfg: &RunConfig,
    go_on: &mut dyn FnMut() -> bool,
) -> Result<Option<Run>, ConfigError> {
    let mut sim = Sim::new(cfg)?;
    Ok(tick_to_end(&mut sim, cfg.agents, go_on).then(|| sim.finish()))
}

/// Step `sim` to its end, asking `go_on` every [`ASK_EVERY`] agent-steps or so (the team being
/// `agents` robots); false when it said no. The time units between two questions are stepped in one
/// call to [`Sim::on_threads`]; the questions are asked here, on the caller's thread.
pub fn tick_to_end(sim: &mut Sim, agents: usize, go_on: &mut dyn FnMut() -> bool) -> bool {
    let per = agents.max(1) as u64;
    // whether the run went on to the next question
    let stretch = |sim: &mut Sim| {
        let mut since = 0u64;
        while since < ASK_EVERY {
            if !sim.tick() {
                return false;
            }
            since += per;
        }
        true
    };
    while sim.on_threads(stretch) {
        if !go_on() {
            return false;
        }
    }
    true
}

/// [`run`], reporting every time unit to `observer` as it is computed (the live viewer).
pub fn run_observed(cfg: &RunConfig, observer: &mut dyn Recorder) -> Result<Run, ConfigError> {
    Ok(run_observed_until(cfg, observer, &mut || true)?.expect("a run never asked to stop ends"))
}

/// [`run_observed`], asking `go_on` now and then whether to go on, as [`run_until`] does.
pub fn run_observed_until(
    cfg: &RunConfig,
    observer: &mut dyn Recorder,
    go_on: &mut dyn FnMut() -> bool,
) -> Result<Option<Run>, ConfigError> {
    let mut sim = Sim::new(cfg)?;
    sim.add_recorder(Box::new(observer));
    Ok(tick_to_end(&mut sim, cfg.agents, go_on).then(|| sim.finish()))
}
