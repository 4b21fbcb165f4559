//! # cleansweep-sim
//!
//! The simulation loop and everything a run produces; the Rust facade of the engine.
//!
//! - [`config`]: what a run is: world, behavior, agents, seed, step limit; checked before it starts.
//! - [`sim`]: the steppable simulation ([`Sim`]: `new`, `tick`, `observe`, `finish`). One tick is the
//!   list of its phases: deliver messages, sense and decide (each agent's [`cleansweep_behavior::Controller`]),
//!   actuate and move with contact, clean, send, record.
//! - [`engine`]: a whole run ([`run()`]) as a loop over a [`Sim`]; [`run`](mod@run): the finished [`Run`].
//! - [`waves`]: a large team's moves on the run's threads, in waves of robots that cannot meet, with the
//!   bytes of moving one after another.
//! - [`actors`]: the household's people and pets (the social force) and clutter, during a run.
//! - [`medium`]: the message medium (in-flight queue, delivery with range, delay and loss, counts).
//! - [`placement`]: start positions and headings; [`progress`]: clean counts, milestones, time to clean.
//! - [`recorder`]: the sinks a run writes to as it goes (trace in memory or streamed as CSV, goals,
//!   vectors, the live viewer); [`parquet_trace`]: the trace streamed as Parquet, and read back.
//! - [`metrics`]: the per-run figures of `SIMULATION.md` (time to clean, milestones, time by state, ...).
//! - [`record`]: the run directory (`world.json`, `trace.csv` or `trace.parquet`, `summary.json`).
//! - [`batch`]: many runs at once on all cores, each still a function of its own seed.
//!
//! Seeding: the world generator draws from ChaCha8 stream 0 of the run's seed, start positions from
//! stream [`engine::PLACEMENT_STREAM`], agent `i`'s schemas from stream `i + 1`, the medium from its stream, people
//! and pets from [`actors::ACTOR_STREAM`] and clutter from [`actors::CLUTTER_STREAM`]. Nothing else draws.

pub mod actors;
pub mod batch;
pub mod config;
pub mod csv_trace;
pub mod engine;
pub mod fuzz;
pub mod medium;
pub mod metrics;
pub mod parquet_trace;
pub mod placement;
pub mod progress;
pub mod record;
pub mod recorder;
pub mod run;
pub mod sim;
pub mod waves;

pub use config::{BehaviorSpec, CommSpec, ConfigError, RunConfig, WorldSpec};
pub use engine::run;
pub use metrics::Summary;
pub use parquet_trace::ParquetTrace;
pub use recorder::{CsvTrace, Frame, Recorder, RunInfo};
pub use run::{Run, TraceRow};
pub use sim::{Observation, Phase, PhaseTimes, Sim};
