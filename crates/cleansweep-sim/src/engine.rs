//! The simulation loop.

use crate::config::{ConfigError, RunConfig, WorldSpec};
use crate::metrics::{AgentTally, Summary, MILESTONES_PERCENT};
use cleansweep_behavior::{Action, Assemblage, Mind, Sensors};
use cleansweep_world::cleanable::{Cleanable, Reach};
use cleansweep_world::generate::random_free_point;
use cleansweep_world::{motion, DirtGrid, Vec2, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The RNG stream for start positions and headings.
pub const PLACEMENT_STREAM: u64 = 1 << 32;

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
}

fn place_agents(cfg: &RunConfig, world: &World) -> Result<(Vec<Vec2>, Vec<f64>), ConfigError> {
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    rng.set_stream(PLACEMENT_STREAM);
    let given = match &cfg.world {
        WorldSpec::Given { starts: Some(s), .. } => Some(s.clone()),
        _ => None,
    };
    let starts = if let Some(s) = given {
        if s.len() != cfg.agents {
            return Err(ConfigError::Starts(format!("{} start positions for {} agents", s.len(), cfg.agents)));
        }
        for (i, p) in s.iter().enumerate() {
            if !world.robot_fits(*p, 0.0) {
                return Err(ConfigError::Starts(format!("agent {i} at ({}, {}) overlaps a wall or an obstacle", p.x, p.y)));
            }
            if s[..i].iter().any(|q| (*q - *p).norm() < 2.0 * world.robot_radius) {
                return Err(ConfigError::Starts(format!("agent {i} at ({}, {}) overlaps another agent", p.x, p.y)));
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
    let headings = starts.iter().map(|_| rng.random::<f64>() * std::f64::consts::TAU - std::f64::consts::PI).collect();
    Ok((starts, headings))
}

/// Run one simulation to completion (all cleanable cells clean) or to `max_steps`.
pub fn run(cfg: &RunConfig) -> Result<Run, ConfigError> {
    cfg.check()?;
    let world = cfg.build_world()?;
    let graph: Assemblage = cfg.build_behavior()?;
    let (starts, headings) = place_agents(cfg, &world)?;
    // the heading is kept as a unit vector; its angle is computed only where it is reported
    let mut heading_dir: Vec<Vec2> = headings.iter().map(|h| Vec2::from_angle(*h)).collect();
    // The generator's rooms are connected by construction (see cleansweep_world::generate).
    let cleanable = match cfg.world {
        WorldSpec::Paper => Cleanable::compute_with(&world, &Reach::everywhere()),
        WorldSpec::Given { .. } => Cleanable::compute(&world, &starts),
    };
    let mut dirt = DirtGrid::new(&cleanable);
    let n = cfg.agents;
    let state_names = graph.top_states();
    let mut minds: Vec<Mind> = (0..n)
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
            rng.set_stream(i as u64 + 1);
            Mind::new(&graph, rng)
        })
        .collect();
    let mut pos = starts.clone();
    let mut prev = starts.clone();
    let mut actions = vec![Action::NONE; n];
    let mut state: Vec<u16> = minds.iter().map(|m| m.top_state(&graph) as u16).collect();
    let mut tally: Vec<AgentTally> = (0..n).map(|_| AgentTally::new(state_names.len())).collect();
    let mut trace = Vec::new();
    if cfg.record_trace {
        trace.reserve(n * 16_384);
    }
    let record = |trace: &mut Vec<TraceRow>, t: u64, pos: &[Vec2], heading: &[Vec2], state: &[u16], vac: &dyn Fn(usize) -> bool| {
        for a in 0..pos.len() {
            trace.push(TraceRow { t: t as u32, agent: a as u32, x: pos[a].x, y: pos[a].y, heading: heading[a].angle(), state: state[a], vacuum: vac(a) });
        }
    };
    if cfg.record_trace {
        record(&mut trace, 0, &pos, &heading_dir, &state, &|_| false);
    }
    let total = dirt.cleanable_cells();
    let mut clean_counts = vec![dirt.clean_cells() as u32];
    let mut milestones: [Option<u64>; 4] = [None; 4];
    let mut next_milestone = 0;
    let mut mark = |t: u64, clean: usize, ms: &mut [Option<u64>; 4]| {
        while next_milestone < MILESTONES_PERCENT.len() && clean * 100 >= MILESTONES_PERCENT[next_milestone] * total {
            ms[next_milestone] = Some(t);
            next_milestone += 1;
        }
    };
    mark(0, dirt.clean_cells(), &mut milestones);
    let half = world.swath_width / 2.0;
    let mut others: Vec<Vec2> = Vec::with_capacity(n);
    let mut steps = 0;
    let mut time_to_clean = if dirt.all_clean() { Some(0) } else { None };
    let mut t = 0;
    while time_to_clean.is_none() && t < cfg.max_steps {
        t += 1;
        // sense and decide: everyone sees the same snapshot
        for a in 0..n {
            if n > 1 {
                others.clear();
                others.extend(pos.iter().enumerate().filter(|(b, _)| *b != a).map(|(_, p)| *p));
            }
            let s = Sensors { world: &world, dirt: &dirt, position: pos[a], heading_dir: heading_dir[a], others: &others, t };
            actions[a] = minds[a].step(&graph, &s);
            state[a] = minds[a].top_state(&graph) as u16;
        }
        // actuate and move, agent by agent, with contact against the others' current positions
        for a in 0..n {
            let v = actions[a].v.clip(world.max_speed);
            if n > 1 {
                others.clear();
                others.extend(pos.iter().enumerate().filter(|(b, _)| *b != a).map(|(_, p)| *p));
            }
            let moved = motion::advance(&world, &others, pos[a], v);
            let delta = moved.end - pos[a];
            if delta.norm2() > 1e-18 {
                heading_dir[a] = delta.unit();
            }
            prev[a] = pos[a];
            pos[a] = moved.end;
            tally[a].moved(delta.norm(), moved.cut, state[a] as usize, actions[a].vacuum);
        }
        // clean the swept swaths, then mop (mopping counts only floor that is already clean)
        for a in 0..n {
            if actions[a].vacuum {
                tally[a].cells_cleaned += dirt.clean_segment(prev[a], pos[a], half) as u64;
            }
        }
        for a in 0..n {
            if actions[a].mop {
                tally[a].cells_mopped += dirt.mop_segment(prev[a], pos[a], half) as u64;
                tally[a].mop_on += 1;
            }
        }
        if cfg.record_trace {
            record(&mut trace, t, &pos, &heading_dir, &state, &|a| actions[a].vacuum);
        }
        let clean = dirt.clean_cells();
        clean_counts.push(clean as u32);
        mark(t, clean, &mut milestones);
        if dirt.all_clean() {
            time_to_clean = Some(t);
        }
        steps = t;
    }
    let mut summary = Summary::new(cfg.seed, &world, &state_names, &tally, total, dirt.clean_cells(), steps, time_to_clean, milestones);
    if tally.iter().any(|t| t.mop_on > 0) {
        summary.mopped_coverage = Some(if total == 0 { 1.0 } else { dirt.mopped_cells() as f64 / total as f64 });
    }
    Ok(Run { seed: cfg.seed, world, starts, cleanable, state_names, trace, clean_counts, summary })
}
