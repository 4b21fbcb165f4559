//! The configuration of one run, checked as a whole before anything runs.

use cleansweep_behavior::{Assemblage, TaskParams};
use cleansweep_world::{generate, Vec2, World};

/// The world to run in.
#[derive(Clone, Debug)]
pub enum WorldSpec {
    /// The paper's room, generated from the run's seed.
    Paper,
    /// A given world, with optional given start positions (one per agent).
    Given { world: World, starts: Option<Vec<Vec2>> },
}

/// The behavior every agent runs.
#[derive(Clone, Debug)]
pub enum BehaviorSpec {
    /// The paper's vacuuming task with these parameters.
    Task(TaskParams),
    /// Any assemblage graph made with the builder.
    Graph(Assemblage),
}

/// Everything that defines a run. The same config gives the same run on every machine.
#[derive(Clone, Debug)]
pub struct RunConfig {
    pub world: WorldSpec,
    pub behavior: BehaviorSpec,
    pub agents: usize,
    pub seed: u64,
    pub max_steps: u64,
    /// Keep the per-tick trace (off for batch runs that need only the summary).
    pub record_trace: bool,
}

/// Most steps a run may take.
pub const MAX_STEPS_LIMIT: u64 = 100_000_000;
/// Most agents in one run.
pub const MAX_AGENTS: usize = 10_000;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ConfigError {
    #[error("--agents must be at least 1, got {0}")]
    NoAgents(usize),
    #[error("--agents must be at most {MAX_AGENTS}, got {0}")]
    TooManyAgents(usize),
    #[error("--max-steps must be in 1..={MAX_STEPS_LIMIT}, got {0}")]
    BadSteps(u64),
    #[error("{0} agents do not fit in this room (could place only {1})")]
    NoRoom(usize, usize),
    #[error("world: {0}")]
    World(#[from] cleansweep_world::WorldError),
    #[error("behavior: {0}")]
    Behavior(#[from] cleansweep_behavior::BuildError),
    #[error("start positions: {0}")]
    Starts(String),
}

impl RunConfig {
    /// The paper's single-agent run for `seed`.
    pub fn paper(seed: u64) -> RunConfig {
        RunConfig {
            world: WorldSpec::Paper,
            behavior: BehaviorSpec::Task(TaskParams::paper()),
            agents: 1,
            seed,
            max_steps: 100_000,
            record_trace: true,
        }
    }

    pub fn check(&self) -> Result<(), ConfigError> {
        if self.agents == 0 {
            return Err(ConfigError::NoAgents(0));
        }
        if self.agents > MAX_AGENTS {
            return Err(ConfigError::TooManyAgents(self.agents));
        }
        if self.max_steps == 0 || self.max_steps > MAX_STEPS_LIMIT {
            return Err(ConfigError::BadSteps(self.max_steps));
        }
        Ok(())
    }

    /// The world this config runs in.
    pub fn build_world(&self) -> Result<World, ConfigError> {
        match &self.world {
            WorldSpec::Paper => Ok(generate::paper_room(self.seed)),
            WorldSpec::Given { world, .. } => {
                world.validate()?;
                Ok(world.clone())
            }
        }
    }

    pub fn build_behavior(&self) -> Result<Assemblage, ConfigError> {
        Ok(match &self.behavior {
            BehaviorSpec::Task(t) => t.build()?,
            BehaviorSpec::Graph(g) => g.clone(),
        })
    }
}
