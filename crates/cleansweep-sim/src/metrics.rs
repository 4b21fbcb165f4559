//! The per-run figures of `SIMULATION.md`.
//!
//! Every figure here can be recomputed from `world.json` and `trace.csv` alone; the Python test suite
//! does exactly that. Milestones compare whole numbers (`clean * 100 >= pct * cleanable`) so that
//! both sides agree without floating-point doubt.

use cleansweep_world::World;
use serde::Serialize;

/// A change of heading by more than this many degrees within a time unit is a turn (`summary.json`'s extra
/// `turns`; what coverage planners keep few of).
pub const TURN_DEGREES: f64 = 15.0;

/// The coverage milestones, in percent.
pub const MILESTONES_PERCENT: [usize; 4] = [90, 95, 99, 100];

/// Running totals for one agent. The counts are `u32`s (a swarm keeps one tally a robot): each counts
/// at most one a time unit, of which a run has at most [`crate::config::MAX_STEPS_LIMIT`] (10^8), or cells,
/// of which a world has fewer than 2^32.
#[derive(Clone, Debug)]
pub struct AgentTally {
    pub path_length: f64,
    pub collisions: u32,
    /// Time units in which the heading turned by more than [`TURN_DEGREES`].
    pub turns: u32,
    pub time_by_state: Box<[u32]>,
    pub vacuum_on: u32,
    pub cells_cleaned: u32,
    pub mop_on: u32,
    pub cells_mopped: u32,
}

impl AgentTally {
    pub fn new(states: usize) -> AgentTally {
        AgentTally {
            path_length: 0.0,
            collisions: 0,
            turns: 0,
            time_by_state: vec![0; states].into_boxed_slice(),
            vacuum_on: 0,
            cells_cleaned: 0,
            mop_on: 0,
            cells_mopped: 0,
        }
    }
    #[inline]
    pub fn moved(&mut self, dist: f64, cut: bool, state: usize, vacuum: bool) {
        self.path_length += dist;
        self.collisions += u32::from(cut);
        self.time_by_state[state] += 1;
        self.vacuum_on += u32::from(vacuum);
    }

    /// The time units in each state, as the summary counts them.
    fn states(&self) -> Vec<u64> {
        self.time_by_state.iter().map(|&n| u64::from(n)).collect()
    }
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Milestones {
    #[serde(rename = "0.9")]
    pub p90: Option<u64>,
    #[serde(rename = "0.95")]
    pub p95: Option<u64>,
    #[serde(rename = "0.99")]
    pub p99: Option<u64>,
    #[serde(rename = "1.0")]
    pub p100: Option<u64>,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct AgentSummary {
    pub agent: usize,
    pub path_length: f64,
    pub collisions: u64,
    pub time_by_state: serde_json::Map<String, serde_json::Value>,
    pub vacuum_on: u64,
    pub cells_cleaned: u64,
}

/// `summary.json`'s `impacts` (WORLDS.md): moves cut short by a solid, their speed toward the surface at
/// contact and its square, the energy; fragile solids apart.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Impacts {
    pub count: u64,
    pub fragile_count: u64,
    pub max_speed: f64,
    pub energy: f64,
    pub fragile_energy: f64,
}

impl Impacts {
    pub fn add(&mut self, i: &cleansweep_world::motion::Impact) {
        let e = i.speed * i.speed;
        self.count += 1;
        self.max_speed = self.max_speed.max(i.speed);
        self.energy += e;
        if i.fragile {
            self.fragile_count += 1;
            self.fragile_energy += e;
        }
    }
}

/// `summary.json`'s `battery` (WORLDS.md's household): the charging sessions started at the dock, the
/// agent-time units spent charging, and whether a robot ran out (and stopped where it was).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct BatteryStats {
    pub charges: u64,
    pub time_charging: u64,
    pub ran_out: bool,
}

/// What happened in one region: agent-time units with a robot's centre in it, the collisions and the
/// impact energy there.
#[derive(Clone, Debug, Default)]
pub struct RegionTally {
    pub agent_time: u64,
    pub collisions: u64,
    pub impact_energy: f64,
}

/// `summary.json`. The first fields are the contract's; the rest are extras.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Summary {
    pub seed: u64,
    pub agents: usize,
    pub steps: u64,
    pub completed: bool,
    pub time_to_clean: Option<u64>,
    pub coverage: f64,
    pub milestones: Milestones,
    pub time_by_state: serde_json::Map<String, serde_json::Value>,
    /// The share of agent time units with the vacuum on.
    pub vacuum_fraction: f64,
    pub cleanable_cells: usize,
    pub lower_bound: f64,
    pub ratio_to_lower_bound: Option<f64>,
    pub path_length: f64,
    pub collisions: u64,
    /// Extra: time units in which a robot's heading turned by more than 15 degrees, summed over the team.
    pub turns: u64,
    /// WORLDS.md: the impacts with solids (every world; fragile ones apart).
    pub impacts: Impacts,
    /// Extra: per-agent figures.
    pub per_agent: Vec<AgentSummary>,
    /// Extra, only for behaviors that mop: mopped cells over cleanable cells when the run ended.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mopped_coverage: Option<f64>,
    /// Only for worlds with regions (WORLDS.md): per region its kind, cleanable and clean cells, the first
    /// time all of them were clean, the agent-time units with a robot's centre in it, the collisions there.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regions: Option<serde_json::Map<String, serde_json::Value>>,
    /// Only in a world with people or pets (WORLDS.md `actors`): contacts, least clearance, time in
    /// intimate and personal space.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actors: Option<crate::actors::safety::ActorSafety>,
    /// Only in a world with clutter: cleanable cells under clutter at the end.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub occluded_at_end: Option<u64>,
    /// Only with a battery (`--battery T`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery: Option<BatteryStats>,
    /// Extra, only for teams that talk: the medium's message counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub messages: Option<crate::medium::MessageStats>,
}

fn state_map(names: &[String], times: &[u64]) -> serde_json::Map<String, serde_json::Value> {
    names
        .iter()
        .zip(times)
        .map(|(n, t)| (n.clone(), serde_json::Value::from(*t)))
        .collect()
}

impl Summary {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        seed: u64,
        world: &World,
        state_names: &[String],
        tally: &[AgentTally],
        cleanable: usize,
        clean: usize,
        steps: u64,
        time_to_clean: Option<u64>,
        ms: [Option<u64>; 4],
    ) -> Summary {
        let agents = tally.len();
        let mut by_state = vec![0u64; state_names.len()];
        for a in tally {
            for (k, &v) in a.time_by_state.iter().enumerate() {
                by_state[k] += u64::from(v);
            }
        }
        let total: u64 = by_state.iter().sum();
        let vacuum_on: u64 = tally.iter().map(|a| u64::from(a.vacuum_on)).sum();
        let frac = |x: u64| {
            if total == 0 {
                0.0
            } else {
                x as f64 / total as f64
            }
        };
        // One meaning for every behavior: the share of agent time units with the vacuum on. (The
        // paper's "time in the vacuum state" is time_by_state["vacuum"]; for its task the two agree,
        // since only the vacuum state runs vacuum-dirt.)
        let vacuum_fraction = frac(vacuum_on);
        let cell_area = world.cell_size() * world.cell_size();
        let lower_bound = cleanable as f64 * cell_area
            / (world.swath_width() * world.max_speed() * agents as f64);
        Summary {
            seed,
            agents,
            steps,
            completed: time_to_clean.is_some(),
            time_to_clean,
            coverage: if cleanable == 0 {
                1.0
            } else {
                clean as f64 / cleanable as f64
            },
            milestones: Milestones {
                p90: ms[0],
                p95: ms[1],
                p99: ms[2],
                p100: ms[3],
            },
            time_by_state: state_map(state_names, &by_state),
            vacuum_fraction,
            cleanable_cells: cleanable,
            lower_bound,
            ratio_to_lower_bound: time_to_clean
                .filter(|_| lower_bound > 0.0)
                .map(|t| t as f64 / lower_bound),
            path_length: tally.iter().map(|a| a.path_length).sum(),
            collisions: tally.iter().map(|a| u64::from(a.collisions)).sum(),
            turns: tally.iter().map(|a| u64::from(a.turns)).sum(),
            per_agent: tally
                .iter()
                .enumerate()
                .map(|(agent, a)| AgentSummary {
                    agent,
                    path_length: a.path_length,
                    collisions: u64::from(a.collisions),
                    time_by_state: state_map(state_names, &a.states()),
                    vacuum_on: u64::from(a.vacuum_on),
                    cells_cleaned: u64::from(a.cells_cleaned),
                })
                .collect(),
            impacts: Impacts::default(),
            mopped_coverage: None,
            battery: None,
            actors: None,
            occluded_at_end: None,
            regions: None,
            messages: None,
        }
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary always serialises")
    }
}
