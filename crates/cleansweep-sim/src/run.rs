//! A finished run: the world as run, the trace, the figures and what was recorded. What the run
//! directory's files are written from.

use crate::metrics::Summary;
use cleansweep_world::cleanable::Cleanable;
use cleansweep_world::{Vec2, World};

/// One agent at one time unit, as in `trace.csv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceRow {
    pub t: u32,
    pub agent: u32,
    pub x: f64,
    pub y: f64,
    pub heading: f64,
    /// Index into [`Run::state_names`]: the top-level state that ran the motion from `t - 1` to `t`
    /// (the start state at `t = 0`).
    pub state: u16,
    /// Whether the vacuum was on during the motion from `t - 1` to `t`.
    pub vacuum: bool,
}

/// A finished run: the world as run, the trace and the summary.
#[derive(Clone, Debug)]
pub struct Run {
    pub seed: u64,
    pub world: World,
    pub starts: Vec<Vec2>,
    pub cleanable: Cleanable,
    pub state_names: Vec<String>,
    /// Rows in `(t, agent)` order; empty when the trace was not recorded.
    pub trace: Vec<TraceRow>,
    /// Clean cleanable cells at each time unit from 0 to the last step.
    pub clean_counts: Vec<u32>,
    pub summary: Summary,
    /// With `record_goals`: `(t, agent, cell)` each time an agent's detect-dirt chose a new target.
    pub goals: Vec<(u32, u32, u32)>,
    /// The time unit each cell was cleaned, row-major (`u32::MAX`: never, or not cleanable).
    pub cleaned_at: Vec<u32>,
    /// With `record_vectors`: `(t, agent, label, vx, vy)` for each motor schema that acted, and the
    /// command (label `sum`, clipped to the maximum speed); labels index `vector_labels`.
    pub vectors: Vec<(u32, u32, u16, f64, f64)>,
    pub vector_labels: Vec<String>,
    /// The household's people, pets and clutter as recorded (empty without a cast).
    pub household: HouseholdRecord,
    /// With a battery: every agent's charge, as a share of a full one, at every time unit from 0,
    /// time-major (battery.csv); empty without.
    pub battery: Vec<f64>,
}

/// What a run records of its people, pets and clutter (WORLDS.md): world.json's `actors` and `clutter`,
/// and `actors.csv`.
#[derive(Clone, Debug, Default)]
pub struct HouseholdRecord {
    pub actors: Vec<crate::actors::ActorInfo>,
    pub clutter: Vec<crate::actors::ClutterRecord>,
    /// The actors' places at every time unit from 0, time-major (`actors.len()` per time unit).
    pub track: Vec<Vec2>,
}
