//! The configuration of one run, checked as a whole before anything runs.

use cleansweep_behavior::{Assemblage, TaskParams};
use cleansweep_world::file::WorldFile;
use cleansweep_world::{generate, Vec2, World};

/// The world to run in.
#[derive(Clone, Debug)]
pub enum WorldSpec {
    /// The paper's room, generated from the run's seed.
    Paper,
    /// A given world.
    Given { world: Box<World> },
    /// A given world with circles added from the run's seed (a world file's `[generate]`).
    Generated {
        base: Box<World>,
        spec: generate::RoomSpec,
        /// The world file's starts, which the circles keep clear of (as they do of its dock and its
        /// people's waypoints: `generate::fill`).
        starts: Vec<Vec2>,
    },
}

impl WorldSpec {
    /// Whether every robot position of the world is reachable from every other by construction (the
    /// generator's rooms: see `cleansweep_world::generate`), so that no flood fill is needed.
    pub fn connected_by_construction(&self) -> bool {
        match self {
            WorldSpec::Paper => true,
            WorldSpec::Given { .. } => false,
            WorldSpec::Generated { base, .. } => {
                base.obstacles().is_empty() && base.edges().is_empty()
            }
        }
    }
}

/// The medium that explicit messages travel on (`broadcast_state`, `broadcast_goal`, `hear_team`).
#[derive(Clone, Debug, PartialEq)]
pub struct CommSpec {
    /// A message reaches teammates within this distance of the sender (units; infinite by default).
    pub range: f64,
    /// A message sent in time unit `t` is heard from time unit `t + delay` (at least 1).
    pub delay: u64,
    /// Each receiver independently misses a message with this probability.
    pub loss: f64,
}

impl Default for CommSpec {
    fn default() -> Self {
        CommSpec {
            range: f64::INFINITY,
            delay: 1,
            loss: 0.0,
        }
    }
}

impl CommSpec {
    /// Set a medium parameter by name (`range`, `delay`, `loss`).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ConfigError> {
        let bad = |what: &str| {
            ConfigError::Comm(format!(
                "communication parameter `{name}` must be {what}, got {value}"
            ))
        };
        match name {
            "range" if value > 0.0 => self.range = value,
            "range" => return Err(bad("a positive distance (units)")),
            "delay" if value.fract() == 0.0 && (1.0..=10_000.0).contains(&value) => {
                self.delay = value as u64
            }
            "delay" => return Err(bad("a whole number of time units in 1..=10000")),
            "loss" if (0.0..=1.0).contains(&value) => self.loss = value,
            "loss" => return Err(bad("a probability in [0, 1]")),
            other => {
                let hint = cleansweep_behavior::registry::suggest(other, COMM_KEYS)
                    .map(|s| format!(" (did you mean `{s}`?)"))
                    .unwrap_or_default();
                return Err(ConfigError::Comm(format!("unknown communication parameter `{other}`{hint}; the medium has range, delay and loss")));
            }
        }
        Ok(())
    }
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
    /// The behavior every agent runs, unless `team` gives one per agent.
    pub behavior: BehaviorSpec,
    /// A heterogeneous team: one behavior per agent (empty: everyone runs `behavior`).
    pub team: Vec<BehaviorSpec>,
    /// Start positions, one per agent (none: drawn from the seed).
    pub starts: Option<Vec<Vec2>>,
    /// Headings (radians) for the first agents, where given (a world file's `[[start]] heading`); the others
    /// are drawn from the seed.
    pub start_headings: Vec<Option<f64>>,
    /// The medium for explicit messages.
    pub comm: CommSpec,
    /// Log every dirt target an agent chooses, with the time (for tests and analysis).
    pub record_goals: bool,
    /// Record every motor schema's output vector per agent per tick (for the viewer's arrows).
    pub record_vectors: bool,
    /// Time units of running on a full charge (`--battery T`; none: no battery). Running costs one unit of
    /// charge per time unit, 1.5 with the vacuum on; charging at the dock adds 2% of a full charge per time unit.
    pub battery: Option<f64>,
    pub agents: usize,
    pub seed: u64,
    pub max_steps: u64,
    /// Keep the per-tick trace (off for batch runs that need only the summary).
    pub record_trace: bool,
    /// Threads that sense and decide within the run (0: every core). The run does not depend on it: any
    /// number gives the same bytes.
    pub threads: usize,
}

/// Most steps a run may take.
pub const MAX_STEPS_LIMIT: u64 = 100_000_000;
/// Most threads one run may ask for.
pub const MAX_THREADS: usize = 1024;
/// Most agents in one run.
pub const MAX_AGENTS: usize = 10_000;
/// The message medium's parameters, by name ([`CommSpec::set`]).
pub const COMM_KEYS: [&str; 3] = ["range", "delay", "loss"];
/// The worlds a run can name.
pub const WORLDS: [&str; 1] = ["paper"];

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
    #[error("{0}")]
    Comm(String),
    #[error("team: {0}")]
    Team(String),
    #[error("the vacuuming task: {0}")]
    Task(String),
    #[error("the household: {0}")]
    Actors(String),
    #[error("--threads: {0}")]
    Threads(String),
}

impl RunConfig {
    /// The paper's single-agent run for `seed`.
    pub fn paper(seed: u64) -> RunConfig {
        RunConfig {
            world: WorldSpec::Paper,
            behavior: BehaviorSpec::Task(TaskParams::paper()),
            team: Vec::new(),
            starts: None,
            start_headings: Vec::new(),
            comm: CommSpec::default(),
            record_goals: false,
            record_vectors: false,
            battery: None,
            agents: 1,
            seed,
            max_steps: 100_000,
            record_trace: true,
            threads: 0,
        }
    }

    /// Run in a world file's world (`world`, built from `file`): its `[generate]` circles drawn from the
    /// run's seed, and its `[[start]]`s placing the first agents unless starts are given already
    /// (WORLDS.md). Set `agents` first.
    pub fn in_world_file(&mut self, file: &WorldFile, world: World) {
        self.world = match &file.generate {
            None => WorldSpec::Given {
                world: Box::new(world),
            },
            Some(spec) => WorldSpec::Generated {
                base: Box::new(world),
                spec: spec.clone(),
                starts: file.start_points(),
            },
        };
        let given = &file.starts;
        if self.starts.is_none() && !given.is_empty() {
            self.starts = Some(given.iter().take(self.agents).map(|s| s.at).collect());
            self.start_headings = given.iter().take(self.agents).map(|s| s.heading).collect();
        }
    }

    pub fn check(&self) -> Result<(), ConfigError> {
        if let Some(b) = self.battery {
            if !(b.is_finite() && (1.0..=1e9).contains(&b)) {
                return Err(ConfigError::Comm(format!(
                    "battery must be a number of time units in 1..=1e9, got {b}"
                )));
            }
        }
        if self.threads > MAX_THREADS {
            return Err(ConfigError::Threads(format!(
                "at most {MAX_THREADS} threads, got {}",
                self.threads
            )));
        }
        if self.agents == 0 {
            return Err(ConfigError::NoAgents(0));
        }
        if self.agents > MAX_AGENTS {
            return Err(ConfigError::TooManyAgents(self.agents));
        }
        if self.max_steps == 0 || self.max_steps > MAX_STEPS_LIMIT {
            return Err(ConfigError::BadSteps(self.max_steps));
        }
        if !self.team.is_empty() && self.team.len() != self.agents {
            return Err(ConfigError::Team(format!(
                "{} behaviors for {} agents: give one behavior for all, or one per agent",
                self.team.len(),
                self.agents
            )));
        }
        let c = &self.comm;
        let range_ok = c.range > 0.0; // false for NaN too
        if !range_ok || c.delay == 0 || !(0.0..=1.0).contains(&c.loss) {
            return Err(ConfigError::Comm(format!(
                "invalid medium: range {}, delay {}, loss {}",
                c.range, c.delay, c.loss
            )));
        }
        Ok(())
    }

    /// The world this config runs in.
    pub fn build_world(&self) -> Result<World, ConfigError> {
        match &self.world {
            WorldSpec::Paper => Ok(generate::paper_room(self.seed)),
            // a World is valid and indexed by construction (World::new is its only way in)
            WorldSpec::Given { world } => Ok((**world).clone()),
            WorldSpec::Generated { base, spec, starts } => {
                Ok(generate::fill(base, spec, self.seed, starts)?)
            }
        }
    }

    pub fn build_behavior(&self) -> Result<Assemblage, ConfigError> {
        build(&self.behavior)
    }

    /// One graph per distinct behavior, and which one each agent runs.
    pub fn build_team(&self) -> Result<(Vec<Assemblage>, Vec<usize>), ConfigError> {
        if self.team.is_empty() {
            return Ok((vec![self.build_behavior()?], vec![0; self.agents]));
        }
        let graphs = self.team.iter().map(build).collect::<Result<Vec<_>, _>>()?;
        Ok((graphs, (0..self.agents).collect()))
    }
}

fn build(b: &BehaviorSpec) -> Result<Assemblage, ConfigError> {
    Ok(match b {
        BehaviorSpec::Task(t) => cleansweep_lang::paper_task(t).map_err(ConfigError::Task)?,
        BehaviorSpec::Graph(g) => g.clone(),
    })
}

/// Whether a graph talks on the medium (and so needs teammates).
pub fn uses_messages(g: &Assemblage) -> Option<&'static str> {
    use cleansweep_behavior::assemblage::Node;
    g.nodes.iter().find_map(|n| match n {
        Node::Schema { spec, .. } if spec.talks() => Some(spec.name),
        _ => None,
    })
}
