//! The simulation loop.

use crate::config::{uses_messages, ConfigError, RunConfig, WorldSpec};
use crate::metrics::{AgentTally, Summary, MILESTONES_PERCENT};
use cleansweep_behavior::percept::Heard;
use cleansweep_behavior::{Action, Mind, Sensors};
use cleansweep_world::cleanable::{Cleanable, Reach};
use cleansweep_world::generate::random_free_point;
use cleansweep_world::{motion, DirtGrid, Vec2, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The RNG stream for start positions and headings.
pub const PLACEMENT_STREAM: u64 = 1 << 32;
/// The RNG stream of the message medium (losses).
pub const MEDIUM_STREAM: u64 = 1 << 33;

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
    /// With `record_goals`: the time unit each cell was cleaned (`u32::MAX`: never).
    pub cleaned_at: Vec<u32>,
    /// With `record_vectors`: `(t, agent, label, vx, vy)` for each motor schema that acted, and the
    /// command (label `sum`, clipped to the maximum speed); labels index `vector_labels`.
    pub vectors: Vec<(u32, u32, u16, f64, f64)>,
    pub vector_labels: Vec<String>,
}

fn place_agents(cfg: &RunConfig, world: &World) -> Result<(Vec<Vec2>, Vec<f64>), ConfigError> {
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

/// A message in flight on the medium.
#[derive(Clone, Copy, Debug)]
struct InFlight {
    deliver_at: u64,
    heard: Heard,
}

/// The medium's counts, for the summary.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct MessageStats {
    pub sent: u64,
    pub delivered: u64,
    pub lost: u64,
    pub out_of_range: u64,
}

/// What an observer of a running simulation sees after each time unit (see [`run_observed`]).
pub struct Frame<'a> {
    pub t: u64,
    pub positions: &'a [Vec2],
    pub headings: &'a [Vec2],
    /// Indices into the run's state names (given to the observer's `start`).
    pub states: &'a [u16],
    pub vacuum: &'a [bool],
    /// The cells cleaned in this time unit.
    pub cleaned: &'a [u32],
}

/// Watches a run as it is computed (the live viewer). Calls must be cheap: the loop does not wait.
pub trait Observer {
    /// Before the first tick: the state names, the cleanable cells and the start.
    fn start(&mut self, run_states: &[String], cleanable: &Cleanable, first: &Frame);
    fn tick(&mut self, frame: &Frame);
}

/// Run one simulation to completion (all cleanable cells clean) or to `max_steps`.
pub fn run(cfg: &RunConfig) -> Result<Run, ConfigError> {
    run_inner(cfg, None)
}

/// [`run`], reporting every time unit to `observer` as it is computed.
pub fn run_observed(cfg: &RunConfig, observer: &mut dyn Observer) -> Result<Run, ConfigError> {
    run_inner(cfg, Some(observer))
}

fn run_inner(cfg: &RunConfig, mut observer: Option<&mut dyn Observer>) -> Result<Run, ConfigError> {
    cfg.check()?;
    let world = cfg.build_world()?;
    let (graphs, which) = cfg.build_team()?;
    if cfg.agents == 1 {
        if let Some(name) = graphs.iter().find_map(uses_messages) {
            return Err(ConfigError::Comm(format!(
                "the behavior talks to teammates (`{name}`) but runs alone: give it teammates (--agents 2 or more), or drop the messaging schemas"
            )));
        }
    }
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
    // one list of state names for the whole team; each graph's states map into it
    let mut state_names: Vec<String> = Vec::new();
    let state_maps: Vec<Vec<u16>> = graphs
        .iter()
        .map(|g| {
            g.top_states()
                .into_iter()
                .map(|s| match state_names.iter().position(|x| *x == s) {
                    Some(k) => k as u16,
                    None => {
                        state_names.push(s);
                        (state_names.len() - 1) as u16
                    }
                })
                .collect()
        })
        .collect();
    let mut minds: Vec<Mind> = (0..n)
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
            rng.set_stream(i as u64 + 1);
            let mut m = Mind::new(&graphs[which[i]], rng);
            if cfg.record_vectors {
                m.record_vectors();
            }
            m
        })
        .collect();
    // labels for recorded vectors: "sum", then each graph's motor nodes as "name schema"
    let mut vector_labels: Vec<String> = vec!["sum".to_string()];
    let label_maps: Vec<Vec<u16>> = graphs
        .iter()
        .map(|g| {
            (0..g.nodes.len())
                .map(|id| {
                    let label = match &g.nodes[id] {
                        cleansweep_behavior::assemblage::Node::Schema { spec, .. } => {
                            match &g.names[id] {
                                Some(nm) => format!("{nm} {}", spec.name),
                                None => spec.name.to_string(),
                            }
                        }
                        _ => String::new(),
                    };
                    match vector_labels.iter().position(|l| *l == label) {
                        Some(k) => k as u16,
                        None => {
                            vector_labels.push(label);
                            (vector_labels.len() - 1) as u16
                        }
                    }
                })
                .collect()
        })
        .collect();
    let mut vectors: Vec<(u32, u32, u16, f64, f64)> = Vec::new();
    let top =
        |minds: &[Mind], a: usize| state_maps[which[a]][minds[a].top_state(&graphs[which[a]])];
    let mut pos = starts.clone();
    let mut prev = starts.clone();
    let mut actions = vec![Action::NONE; n];
    let mut state: Vec<u16> = (0..n).map(|a| top(&minds, a)).collect();
    let mut tally: Vec<AgentTally> = (0..n).map(|_| AgentTally::new(state_names.len())).collect();
    let mut trace = Vec::new();
    if cfg.record_trace {
        trace.reserve(n * 16_384);
    }
    let record = |trace: &mut Vec<TraceRow>,
                  t: u64,
                  pos: &[Vec2],
                  heading: &[Vec2],
                  state: &[u16],
                  vac: &dyn Fn(usize) -> bool| {
        for a in 0..pos.len() {
            trace.push(TraceRow {
                t: t as u32,
                agent: a as u32,
                x: pos[a].x,
                y: pos[a].y,
                heading: heading[a].angle(),
                state: state[a],
                vacuum: vac(a),
            });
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
        while next_milestone < MILESTONES_PERCENT.len()
            && clean * 100 >= MILESTONES_PERCENT[next_milestone] * total
        {
            ms[next_milestone] = Some(t);
            next_milestone += 1;
        }
    };
    mark(0, dirt.clean_cells(), &mut milestones);
    if let Some(obs) = observer.as_deref_mut() {
        dirt.cleaned_log = Some(Vec::new());
        let vac = vec![false; n];
        obs.start(
            &state_names,
            &cleanable,
            &Frame {
                t: 0,
                positions: &pos,
                headings: &heading_dir,
                states: &state,
                vacuum: &vac,
                cleaned: &[],
            },
        );
    }
    let mut vac_now = vec![false; n];
    let half = world.swath_width() / 2.0;
    // the medium: messages in flight, each agent's inbox (latest message per teammate), its RNG
    let talking = graphs.iter().any(|g| uses_messages(g).is_some());
    let mut in_flight: std::collections::VecDeque<InFlight> = std::collections::VecDeque::new();
    let mut inbox: Vec<Vec<Heard>> = vec![Vec::new(); n];
    let mut medium_rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    medium_rng.set_stream(MEDIUM_STREAM);
    let mut stats = MessageStats::default();
    let mut goals: Vec<(u32, u32, u32)> = Vec::new();
    let mut last_goal: Vec<Vec<Option<usize>>> = vec![Vec::new(); n];
    let mut steps = 0;
    let mut time_to_clean = if dirt.all_clean() { Some(0) } else { None };
    let mut t = 0;
    while time_to_clean.is_none() && t < cfg.max_steps {
        t += 1;
        dirt.now = t as u32;
        // deliver the messages due now, in the order they were sent
        while in_flight.front().is_some_and(|m| m.deliver_at <= t) {
            let m = in_flight.pop_front().expect("checked");
            let mut heard = m.heard;
            heard.heard_at = t;
            for (r, slot) in inbox.iter_mut().enumerate() {
                if r as u32 == heard.sender {
                    continue;
                }
                if (pos[r] - heard.position).norm() > cfg.comm.range {
                    stats.out_of_range += 1;
                    continue;
                }
                if cfg.comm.loss > 0.0 && medium_rng.random::<f64>() < cfg.comm.loss {
                    stats.lost += 1;
                    continue;
                }
                stats.delivered += 1;
                match slot.iter_mut().find(|h| h.sender == heard.sender) {
                    Some(h) => *h = heard,
                    None => slot.push(heard),
                }
            }
        }
        // sense and decide: everyone sees the same snapshot
        for a in 0..n {
            let team: &[Vec2] = if n > 1 { &pos } else { &[] };
            let s = Sensors {
                world: &world,
                dirt: &dirt,
                position: pos[a],
                heading_dir: heading_dir[a],
                others: team,
                me: a as u32,
                inbox: &inbox[a],
                t,
            };
            actions[a] = minds[a].step(&graphs[which[a]], &s);
            state[a] = top(&minds, a);
            if cfg.record_goals {
                let now: Vec<Option<usize>> = minds[a].detect_dirt_targets().collect();
                for (k, g) in now.iter().enumerate() {
                    if let Some(c) = g {
                        if last_goal[a].get(k).copied().flatten() != Some(*c) {
                            goals.push((t as u32, a as u32, *c as u32));
                        }
                    }
                }
                last_goal[a] = now;
            }
        }
        if cfg.record_vectors {
            for a in 0..n {
                for &(node, v) in minds[a].recorded() {
                    vectors.push((t as u32, a as u32, label_maps[which[a]][node], v.x, v.y));
                }
                let c = actions[a].v.clip(world.max_speed());
                vectors.push((t as u32, a as u32, 0, c.x, c.y));
            }
        }
        // actuate and move, agent by agent, with contact against the others' current positions
        for a in 0..n {
            let v = actions[a].v.clip(world.max_speed());
            let moved = motion::advance_skipping(&world, &pos, a, pos[a], v);
            let delta = moved.end - pos[a];
            if delta.norm2() > 1e-18 {
                heading_dir[a] = delta.unit();
            }
            prev[a] = pos[a];
            pos[a] = moved.end;
            tally[a].moved(
                delta.norm(),
                moved.cut,
                state[a] as usize,
                actions[a].vacuum,
            );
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
        // send: what each agent broadcast this cycle, from where it is now
        if talking {
            for a in 0..n {
                if actions[a].broadcast {
                    stats.sent += 1;
                    in_flight.push_back(InFlight {
                        deliver_at: t + cfg.comm.delay,
                        heard: Heard {
                            sender: a as u32,
                            position: pos[a],
                            state: state[a],
                            vacuuming: actions[a].vacuum,
                            claim: actions[a].claim,
                            heard_at: 0,
                        },
                    });
                }
            }
        }
        if cfg.record_trace {
            record(&mut trace, t, &pos, &heading_dir, &state, &|a| {
                actions[a].vacuum
            });
        }
        if let Some(obs) = observer.as_deref_mut() {
            for a in 0..n {
                vac_now[a] = actions[a].vacuum;
            }
            let log = dirt.cleaned_log.take().unwrap_or_default();
            obs.tick(&Frame {
                t,
                positions: &pos,
                headings: &heading_dir,
                states: &state,
                vacuum: &vac_now,
                cleaned: &log,
            });
            let mut log = log;
            log.clear();
            dirt.cleaned_log = Some(log);
        }
        let clean = dirt.clean_cells();
        clean_counts.push(clean as u32);
        mark(t, clean, &mut milestones);
        if dirt.all_clean() {
            time_to_clean = Some(t);
        }
        steps = t;
    }
    let mut summary = Summary::new(
        cfg.seed,
        &world,
        &state_names,
        &tally,
        total,
        dirt.clean_cells(),
        steps,
        time_to_clean,
        milestones,
    );
    if tally.iter().any(|t| t.mop_on > 0) {
        summary.mopped_coverage = Some(if total == 0 {
            1.0
        } else {
            dirt.mopped_cells() as f64 / total as f64
        });
    }
    if talking {
        summary.messages = Some(stats);
    }
    let cleaned_at = if cfg.record_goals {
        dirt.clean_times().to_vec()
    } else {
        Vec::new()
    };
    Ok(Run {
        seed: cfg.seed,
        world,
        starts,
        cleanable,
        state_names,
        trace,
        clean_counts,
        summary,
        goals,
        cleaned_at,
        vectors,
        vector_labels: if cfg.record_vectors {
            vector_labels
        } else {
            Vec::new()
        },
    })
}
