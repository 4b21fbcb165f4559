//! # cleansweep-sim
//!
//! The simulation loop and everything a run produces; the Rust facade of the engine.
//!
//! - [`config`]: what a run is: world, behavior, agents, seed, step limit; checked before it starts.
//! - [`engine`]: the loop. One tick, in a fixed order: every agent senses the same snapshot and its
//!   assemblage decides; then, agent by agent, the command is clipped to the maximum speed and the
//!   motion integrated with contact; then the swept swaths are cleaned; then the tick is recorded.
//! - [`metrics`]: the per-run figures of `SIMULATION.md` (time to clean, milestones, time by state, ...).
//! - [`record`]: the run directory (`world.json`, `trace.csv`, `summary.json`).
//! - [`batch`]: many runs at once on all cores, each still a function of its own seed.
//!
//! Seeding: the world generator draws from ChaCha8 stream 0 of the run's seed, start positions from
//! stream [`engine::PLACEMENT_STREAM`], and agent `i`'s schemas from stream `i + 1`. Nothing else draws.

pub mod batch;
pub mod config;
pub mod engine;
pub mod metrics;
pub mod record;

pub use config::{BehaviorSpec, CommSpec, ConfigError, RunConfig, WorldSpec};
pub use engine::{run, Run, TraceRow};
pub use metrics::Summary;
