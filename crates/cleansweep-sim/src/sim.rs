//! The steppable simulation: [`Sim::new`], [`Sim::tick`], [`Sim::observe`], [`Sim::finish`].
//!
//! One tick is the list of its phases, in this order (ARCHITECTURE.md, "One tick"):
//!
//! 0. [`Sim::index_team`]: a large team is sorted into the buckets that this tick's lookups of teammates use;
//! 1. [`Sim::deliver_messages`]: the medium delivers what is due, before anyone senses;
//! 2. [`Sim::clutter_comes_and_goes`]: in a household, toys and shoes due now appear, others are taken away;
//! 3. [`Sim::sense_and_decide`]: every controller senses the same snapshot and decides (on the run's
//!    threads: each controller reads only the snapshot and changes only itself, so the decisions do not
//!    depend on how many threads make them);
//! 4. [`Sim::actuate_and_move`]: agent by agent, the command is clipped to the maximum speed and the
//!    motion integrated with contact against the others' current positions (and people, pets, clutter);
//! 5. [`Sim::people_and_pets_move`]: in sub-steps, against the robots' new positions;
//! 6. [`Sim::clean`]: the swept swaths are vacuumed, then mopped;
//! 7. [`Sim::send`]: what each agent broadcast goes on the medium, from where it is now;
//! 8. [`Sim::record`]: the recorders get the frame; the progress (coverage, milestones) is updated.

use crate::actors::Household;
use crate::config::{ConfigError, RunConfig};
use crate::medium::Medium;
use crate::metrics::{AgentTally, BatteryStats, Impacts, RegionTally, Summary};
use crate::placement::place_agents;
use crate::progress::Progress;
use crate::recorder::{Frame, GoalLog, Recorder, RunInfo, TraceMemory, VectorLog};
use crate::run::{HouseholdRecord, Run};
use crate::waves::{Scene, Waves};
use cleansweep_behavior::assemblage::Assemblage;
use cleansweep_behavior::percept::Heard;
use cleansweep_behavior::perceptual::known_map::KnownMap;
use cleansweep_behavior::{Action, AssemblageController, Controller, Sensors, Telemetry};
use cleansweep_world::cleanable::{Cleanable, Reach};
use cleansweep_world::team::{TeamIndex, Teammates, GRID_FROM};
use cleansweep_world::{motion, DirtGrid, Vec2, World};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::Arc;

/// The agents' state, laid out per phase (one array per quantity).
struct Agents {
    pos: Vec<Vec2>,
    prev: Vec<Vec2>,
    /// The heading as a unit vector; its angle is computed only where it is reported.
    heading: Vec<Vec2>,
    /// The team-wide state index that drove each agent's last motion.
    state: Vec<u16>,
    actions: Vec<Action>,
    vacuum: Vec<bool>,
}

/// The team's controllers and how their own state and label indices map into the run's.
struct Team {
    controllers: Vec<Box<dyn Controller>>,
    /// One list of state names for the whole team, and one of vector labels.
    state_names: Vec<String>,
    vector_labels: Vec<String>,
    /// The team's distinct maps into them, `(states, labels)`: `maps[kind[a]].0[k]` is controller `a`'s
    /// state `k`. A team of one behavior keeps one pair, not one per robot (a swarm has thousands).
    maps: Vec<(Vec<u16>, Vec<u16>)>,
    kind: Vec<u32>,
    talking: bool,
}

impl Team {
    fn new(controllers: Vec<Box<dyn Controller>>) -> Team {
        let mut state_names = Vec::new();
        let mut vector_labels = vec!["sum".to_string()];
        let mut maps: Vec<(Vec<u16>, Vec<u16>)> = Vec::new();
        let kind = controllers
            .iter()
            .map(|c| {
                let pair = (
                    intern_all(&mut state_names, c.state_names()),
                    intern_all(&mut vector_labels, c.motor_labels()),
                );
                // a team has a behavior or a few: a look along the distinct maps finds it
                let k = maps.iter().position(|m| *m == pair).unwrap_or_else(|| {
                    maps.push(pair);
                    maps.len() - 1
                });
                k as u32
            })
            .collect();
        let talking = controllers.iter().any(|c| c.talks().is_some());
        Team {
            controllers,
            state_names,
            vector_labels,
            maps,
            kind,
            talking,
        }
    }

    #[inline]
    fn state(&self, a: usize) -> u16 {
        self.maps[self.kind[a] as usize].0[self.controllers[a].state()]
    }

    /// Controller `a`'s vector labels, as indices into `vector_labels`.
    #[inline]
    fn labels(&self, a: usize) -> &[u16] {
        &self.maps[self.kind[a] as usize].1
    }
}

/// Each name's index in `all`, adding the new ones in order.
fn intern_all(all: &mut Vec<String>, names: Vec<String>) -> Vec<u16> {
    names
        .into_iter()
        .map(|s| match all.iter().position(|x| *x == s) {
            Some(k) => k as u16,
            None => {
                all.push(s);
                (all.len() - 1) as u16
            }
        })
        .collect()
}

/// The telemetry of one tick, gathered from the controllers for the recorders.
#[derive(Default)]
struct Telemetries {
    vectors: Vec<VectorRow>,
    goals: Vec<(u32, u32)>,
    /// Per agent, the target of each goal-seeking module last tick.
    last_goal: Vec<Vec<Option<usize>>>,
}

/// A motor vector of one tick: `(agent, label, vx, vy)`.
type VectorRow = (u32, u16, f64, f64);

/// A visitor that files one agent's telemetry: its vectors, and its new goals (with what it had).
struct Visit<'a> {
    agent: u32,
    labels: &'a [u16],
    vectors: Option<&'a mut Vec<VectorRow>>,
    goals: Option<GoalFiling<'a>>,
}

/// Where new goals go, and each module's goal of the last tick.
type GoalFiling<'a> = (&'a mut Vec<(u32, u32)>, &'a mut Vec<Option<usize>>);

impl Telemetry for Visit<'_> {
    fn motor_output(&mut self, label: usize, v: Vec2) {
        if let Some(out) = self.vectors.as_deref_mut() {
            out.push((self.agent, self.labels[label], v.x, v.y));
        }
    }
    fn goal(&mut self, module: usize, cell: Option<usize>) {
        if let Some((out, last)) = &mut self.goals {
            if module >= last.len() {
                last.resize(module + 1, None);
            }
            if let Some(c) = cell {
                if last[module] != Some(c) {
                    out.push((self.agent, c as u32));
                }
            }
            last[module] = cell;
        }
    }
}

/// A run in progress. Make it with [`Sim::new`], advance it with [`Sim::tick`], look at it with
/// [`Sim::observe`] and close it with [`Sim::finish`]; [`crate::run`] is that loop.
pub struct Sim<'r> {
    cfg: RunConfig,
    world: World,
    starts: Vec<Vec2>,
    cleanable: Cleanable,
    dirt: DirtGrid,
    team: Team,
    agents: Agents,
    medium: Medium,
    tallies: Vec<AgentTally>,
    /// Per region: agent-time units with a robot's centre in it, and collisions there (empty without regions).
    /// Per region of the world, what happened there.
    region_tally: Vec<RegionTally>,
    impacts: Impacts,
    /// The known map the deliberative schemas plan over, shared by the team.
    known_map: KnownMap,
    /// The agents' batteries, with a battery.
    power: Option<Power>,
    /// The people, pets and clutter, in a world with a cast.
    household: Option<Household>,
    /// The cosine of [`crate::metrics::TURN_DEGREES`]: a move that turns the heading further is a turn.
    turn_cos: f64,
    progress: Progress,
    t: u64,
    telemetry: Telemetries,
    recorders: Recorders<'r>,
    started: bool,
    /// A large team's buckets (see [`cleansweep_world::team`]).
    team_index: Option<TeamIndex>,
    /// The threads that sense and decide, and move in waves, for a large team and `threads` other than 1.
    pool: Option<Arc<rayon::ThreadPool>>,
    /// Phase 4's working lists: each robot's clipped command and its move, and the waves.
    disp: Vec<Vec2>,
    moved: Vec<motion::Moved>,
    waves: Waves,
    /// Phase 6's working lists for a team on several threads: per stretch of robots, the cells each
    /// would vacuum, one list after another, and where each robot's list ends.
    to_clean: Vec<(Vec<u32>, Vec<u32>)>,
}

/// From this many agents, a tick is shared out over the run's threads (sensing and deciding, the moves in
/// waves, finding the cells to clean), when the room gives each of them [`ROOM_PER_AGENT`] or more...
pub const PARALLEL_FROM: usize = 150;
/// ... square units of room (a crowded room splits the moves into many small waves, and a tick of few robots
/// holds too little work for its four parallel regions: on two cores either ran up to twice as slowly as on
/// one, docs/log/scale.md, "Where two threads go");
pub const ROOM_PER_AGENT: f64 = 1000.0;
/// ... and from this many agents in any room.
pub const PARALLEL_ALWAYS_FROM: usize = 1000;

/// Whether a team of `agents` in a room of `area` square units is shared out over the run's threads (the
/// bytes are the same either way; only the speed differs).
pub fn shared_out(agents: usize, area: f64) -> bool {
    agents >= PARALLEL_ALWAYS_FROM
        || (agents >= PARALLEL_FROM && area >= agents as f64 * ROOM_PER_AGENT)
}

// a team shared out is large enough for the buckets, which the threads' phases look it up through
const _: () = assert!(PARALLEL_FROM >= GRID_FROM && PARALLEL_ALWAYS_FROM >= GRID_FROM);

/// The robots one thread senses for at a time in a large team, each while the next two are read into
/// the caches (the first two of each run are not).
const TOUCHED_RUN: usize = 32;
/// The robots whose cells to vacuum one thread finds at a time (phase 6).
const CLEAN_STRETCH: usize = 256;

/// The run's recorders: the built-in ones the config asks for, then any added.
#[derive(Default)]
struct Recorders<'r> {
    trace: Option<TraceMemory>,
    goals: Option<GoalLog>,
    vectors: Option<VectorLog>,
    sinks: Vec<Box<dyn Recorder + 'r>>,
}

impl Recorders<'_> {
    fn is_empty(&self) -> bool {
        self.trace.is_none()
            && self.goals.is_none()
            && self.vectors.is_none()
            && self.sinks.is_empty()
    }

    fn each(&mut self, mut f: impl FnMut(&mut dyn Recorder)) {
        if let Some(r) = self.trace.as_mut() {
            f(r);
        }
        if let Some(r) = self.goals.as_mut() {
            f(r);
        }
        if let Some(r) = self.vectors.as_mut() {
            f(r);
        }
        for r in &mut self.sinks {
            f(r.as_mut());
        }
    }
}

/// What makes each agent's assemblage controller for a run's behaviors: agent `i`'s schemas draw from stream
/// `i + 1` of the seed.
struct Minds {
    graphs: Vec<Arc<Assemblage>>,
    which: Vec<usize>,
    seed: u64,
}

impl Minds {
    fn of(cfg: &RunConfig) -> Result<Minds, ConfigError> {
        cfg.check()?;
        let (graphs, which) = cfg.build_team()?;
        Ok(Minds {
            graphs: graphs.into_iter().map(Arc::new).collect(),
            which,
            seed: cfg.seed,
        })
    }

    /// Agent `i`'s controller.
    fn make(&self, i: usize) -> AssemblageController {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(i as u64 + 1);
        AssemblageController::new(self.graphs[self.which[i]].clone(), rng)
    }

    /// Every agent's controller, in index order, for agents starting at `starts`. A large team's are made
    /// in bucket order of the starts: a mind is a few blocks of memory, made one after another, so that
    /// the minds of neighbours, which sense one after another (phase 3), lie together in memory and are
    /// read as a stream. (Only the minds' places in memory differ: each is the same mind.)
    fn in_place_order(&self, world: &World, starts: &[Vec2]) -> Vec<Box<dyn Controller>> {
        let boxed = |i: usize| Box::new(self.make(i)) as Box<dyn Controller>;
        let n = starts.len();
        if n < GRID_FROM {
            return (0..n).map(boxed).collect();
        }
        let mut grid = TeamIndex::new(world.width(), world.height());
        grid.rebuild(starts, 0.0);
        let mut made: Vec<Option<Box<dyn Controller>>> =
            std::iter::repeat_with(|| None).take(n).collect();
        for k in grid.in_bucket_order() {
            made[k as usize] = Some(boxed(k as usize));
        }
        made.into_iter()
            .map(|c| c.expect("every robot is in a bucket"))
            .collect()
    }
}

impl<'r> Sim<'r> {
    /// A run of `cfg` at `t = 0`: the world built, the agents placed, each running its configured
    /// behavior as an assemblage controller.
    pub fn new(cfg: &RunConfig) -> Result<Sim<'r>, ConfigError> {
        let minds = Minds::of(cfg)?;
        Sim::build(cfg, |world, starts| minds.in_place_order(world, starts))
    }

    /// Each agent's assemblage controller for `cfg`'s behaviors, agent `i`'s schemas drawing from
    /// stream `i + 1` of the seed (what [`Sim::new`] runs; a policy wraps them).
    pub fn behavior_controllers(cfg: &RunConfig) -> Result<Vec<AssemblageController>, ConfigError> {
        let minds = Minds::of(cfg)?;
        Ok((0..cfg.agents).map(|i| minds.make(i)).collect())
    }

    /// A run of `cfg` whose agents are driven by the given controllers, one per agent (a baseline, a
    /// planner's follower, a policy); `cfg`'s behaviors are not used.
    pub fn with_controllers(
        cfg: &RunConfig,
        controllers: Vec<Box<dyn Controller>>,
    ) -> Result<Sim<'r>, ConfigError> {
        cfg.check()?;
        if controllers.len() != cfg.agents {
            return Err(ConfigError::Team(format!(
                "{} controllers for {} agents",
                controllers.len(),
                cfg.agents
            )));
        }
        Sim::build(cfg, |_, _| controllers)
    }

    /// A run of `cfg` (checked by the caller) at `t = 0`, its agents driven by the controllers
    /// `make(world, starts)` gives, one per agent in index order.
    fn build(
        cfg: &RunConfig,
        make: impl FnOnce(&World, &[Vec2]) -> Vec<Box<dyn Controller>>,
    ) -> Result<Sim<'r>, ConfigError> {
        let world = cfg.build_world()?;
        let (starts, headings) = place_agents(cfg, &world)?;
        let mut controllers = make(&world, &starts);
        if cfg.agents == 1 {
            if let Some(name) = controllers[0].talks() {
                return Err(ConfigError::Comm(format!(
                    "the behavior talks to teammates (`{name}`) but runs alone: give it teammates (--agents 2 or more), or drop the messaging schemas"
                )));
            }
        }
        // (a list collected in place from larger items, such as boxed controllers from controllers, keeps
        // the larger items' room: 240 bytes a robot)
        controllers.shrink_to_fit();
        // The generator's rooms are connected by construction (see cleansweep_world::generate); a world
        // file's cells are computed once for the runs of a process in it from the same starts.
        let cleanable = if cfg.world.connected_by_construction() {
            Cleanable::compute_with(&world, &Reach::everywhere())
        } else {
            Cleanable::compute_recalled(&world, &starts)
        };
        let mut dirt = DirtGrid::new(&cleanable);
        let household = Household::new(&world, &mut dirt, &starts, cfg.seed)?;
        if cfg.record_vectors {
            for c in &mut controllers {
                c.record_vectors();
            }
        }
        let team = Team::new(controllers);
        let n = cfg.agents;
        let agents = Agents {
            heading: headings.iter().map(|h| Vec2::from_angle(*h)).collect(),
            pos: starts.clone(),
            prev: starts.clone(),
            state: (0..n).map(|a| team.state(a)).collect(),
            actions: vec![Action::NONE; n],
            vacuum: vec![false; n],
        };
        let progress = Progress::new(
            dirt.cleanable_cells(),
            dirt.clean_cells(),
            dirt.occluded_cells(),
        );
        Ok(Sim {
            // (a team that does not talk keeps no inboxes: 24 bytes a robot)
            medium: Medium::new(&cfg.comm, cfg.seed, if team.talking { n } else { 0 }),
            tallies: (0..n)
                .map(|_| AgentTally::new(team.state_names.len()))
                .collect(),
            region_tally: vec![RegionTally::default(); world.regions().len()],
            impacts: Impacts::default(),
            known_map: KnownMap::anchored(starts[0]),
            team_index: (n >= GRID_FROM).then(|| TeamIndex::new(world.width(), world.height())),
            pool: thread_pool(cfg.threads, shared_out(n, world.width() * world.height()))?,
            disp: Vec::with_capacity(n),
            moved: Vec::with_capacity(n),
            to_clean: Vec::new(),
            waves: Waves::default(),
            power: cfg.battery.map(|full| Power::new(full, n)),
            household,
            turn_cos: libm::cos(crate::metrics::TURN_DEGREES.to_radians()),
            telemetry: Telemetries {
                // (only a run that logs goals keeps each agent's last targets)
                last_goal: if cfg.record_goals {
                    vec![Vec::new(); n]
                } else {
                    Vec::new()
                },
                ..Default::default()
            },
            recorders: Recorders {
                trace: cfg.record_trace.then(TraceMemory::default),
                goals: cfg.record_goals.then(GoalLog::default),
                vectors: cfg.record_vectors.then(VectorLog::default),
                sinks: Vec::new(),
            },
            started: false,
            cfg: cfg.clone(),
            world,
            starts,
            cleanable,
            dirt,
            team,
            agents,
            progress,
            t: 0,
        })
    }

    /// Add a recorder: from the start (or from the next tick, if the run has started) it gets every frame.
    pub fn add_recorder(&mut self, r: Box<dyn Recorder + 'r>) {
        if r.wants_cleaned() && self.dirt.cleaned_log.is_none() {
            self.dirt.cleaned_log = Some(Vec::new());
        }
        self.recorders.sinks.push(r);
    }

    /// Whether the run is over: the room is clean or `max_steps` time units have passed.
    pub fn done(&self) -> bool {
        self.progress.time_to_clean().is_some()
            || self.t >= self.cfg.max_steps
            || self
                .power
                .as_ref()
                .is_some_and(|p| p.ran_out.iter().all(|&r| r))
    }

    /// `f` with this run, on the run's threads when its ticks are shared out over them, else here: the
    /// same bytes either way. Called from a thread of the pool, each parallel phase of a tick starts at
    /// once on that thread while the others join it; called from outside, every phase waits for the
    /// pool's sleeping threads to wake, tens of microseconds each on this machine, against phases of a
    /// few hundred at a thousand robots (docs/log/scale.md, "The session of 2026-12-24's evening"). So step
    /// many ticks in one call.
    pub fn on_threads<R: Send>(&mut self, f: impl FnOnce(&mut Self) -> R + Send) -> R {
        match self.pool.clone() {
            Some(pool) => pool.install(|| f(self)),
            None => f(self),
        }
    }

    /// Advance one time unit; returns whether the run goes on.
    pub fn tick(&mut self) -> bool {
        self.tick_timed(None)
    }

    /// [`Sim::tick`], adding the time each phase took to `clock` when given: the same time unit, to the
    /// byte. Phase after phase, each marked on the clock as it ends.
    // (one copy for both: the phases, each called from here alone, stay inlined)
    #[inline(never)]
    pub fn tick_timed(&mut self, mut clock: Option<&mut PhaseTimes>) -> bool {
        self.start_recorders();
        if self.done() {
            return false;
        }
        clock.start();
        self.t += 1;
        self.dirt.now = self.t as u32;
        self.index_team();
        clock.ended(Phase::IndexTeam);
        self.deliver_messages();
        clock.ended(Phase::DeliverMessages);
        self.clutter_comes_and_goes();
        clock.ended(Phase::ClutterComesAndGoes);
        self.sense_and_decide();
        clock.ended(Phase::SenseAndDecide);
        self.actuate_and_move();
        if let Some(p) = &mut self.power {
            p.record();
        }
        clock.ended(Phase::ActuateAndMove);
        self.people_and_pets_move();
        clock.ended(Phase::PeopleAndPetsMove);
        self.clean();
        clock.ended(Phase::Clean);
        self.send();
        clock.ended(Phase::Send);
        self.record();
        clock.ended(Phase::Record);
        !self.done()
    }

    /// Whether every cleanable cell not under clutter is clean.
    pub fn is_clean(&self) -> bool {
        self.progress.time_to_clean().is_some()
    }

    /// Whether every robot's battery has run out (never, without a battery).
    pub fn all_ran_out(&self) -> bool {
        self.power
            .as_ref()
            .is_some_and(|p| p.ran_out.iter().all(|&r| r))
    }

    /// The cells agent `a` has vacuumed so far.
    pub fn cells_cleaned(&self, a: usize) -> u64 {
        u64::from(self.tallies[a].cells_cleaned)
    }

    /// Which cells can be cleaned at all (those a robot can reach, not under solids).
    pub fn cleanable(&self) -> &Cleanable {
        &self.cleanable
    }

    /// The run as it stands.
    pub fn observe(&self) -> Observation<'_> {
        Observation {
            t: self.t,
            positions: &self.agents.pos,
            headings: &self.agents.heading,
            states: &self.agents.state,
            state_names: &self.team.state_names,
            vacuum: &self.agents.vacuum,
            clean_cells: self.dirt.clean_cells(),
            cleanable_cells: self.dirt.cleanable_cells(),
            world: &self.world,
            dirt: &self.dirt,
        }
    }

    fn frame<'a>(&'a self, cleaned: &'a [u32]) -> Frame<'a> {
        Frame {
            t: self.t,
            positions: &self.agents.pos,
            headings: &self.agents.heading,
            states: &self.agents.state,
            vacuum: &self.agents.vacuum,
            cleaned,
            vectors: &self.telemetry.vectors,
            goals: &self.telemetry.goals,
            discs: self.household.as_ref().map_or(&[][..], |h| h.discs()),
            actors: self.household.as_ref().map_or(0, |h| h.actor_count()),
            battery: self.power.as_ref().map_or(&[][..], |p| p.now()),
        }
    }

    /// Hand this tick's frame to every recorder (`start` says whether it is the first, `t = 0`).
    fn hand_to_recorders(&mut self, start: bool) {
        if self.recorders.is_empty() {
            return;
        }
        let mut recorders = std::mem::take(&mut self.recorders);
        let log = self.dirt.cleaned_log.take();
        {
            let frame = self.frame(log.as_deref().unwrap_or(&[]));
            if start {
                let info = RunInfo {
                    world: &self.world,
                    cleanable: &self.cleanable,
                    state_names: &self.team.state_names,
                    vector_labels: &self.team.vector_labels,
                };
                recorders.each(|r| r.start(&info, &frame));
            } else {
                recorders.each(|r| r.tick(&frame));
            }
        }
        self.recorders = recorders;
        self.dirt.cleaned_log = log.map(|mut l| {
            l.clear();
            l
        });
    }

    /// Frame `t = 0` to every recorder, once.
    fn start_recorders(&mut self) {
        if !self.started {
            self.started = true;
            self.hand_to_recorders(true);
        }
    }

    /// Phase 0: a large team is sorted into buckets from where it stands now; until the next tick a robot
    /// moves at most the maximum speed from there, which the lookups allow for.
    fn index_team(&mut self) {
        if let Some(g) = &mut self.team_index {
            g.rebuild(&self.agents.pos, self.world.max_speed() + 1e-9);
        }
    }

    /// The team as the lookups see it: every centre, through the buckets when the team is large; `still`:
    /// as it stood when it was sorted into buckets (phase 0), before anyone has moved.
    fn teammates<'a>(index: &'a Option<TeamIndex>, pos: &'a [Vec2], still: bool) -> Teammates<'a> {
        match index {
            Some(g) if still => Teammates::indexed_still(pos, g),
            Some(g) => Teammates::indexed(pos, g),
            None => Teammates::all(pos),
        }
    }

    /// Phase 1: the medium delivers the messages due now, in the order they were sent.
    fn deliver_messages(&mut self) {
        if self.team.talking {
            let team = Sim::teammates(&self.team_index, &self.agents.pos, true);
            self.medium.deliver(self.t, team);
        }
    }

    /// Phase 2: in a household, the clutter due now appears where it fits and the clutter whose stay is
    /// over is taken away.
    fn clutter_comes_and_goes(&mut self) {
        if let Some(h) = &mut self.household {
            h.come_and_go(self.t, &self.world, &self.agents.pos, &mut self.dirt);
        }
    }

    /// Phase 3: every controller senses the same snapshot and decides, on the run's threads for a large
    /// team.
    fn sense_and_decide(&mut self) {
        let n = self.agents.pos.len();
        let team = if n > 1 {
            Sim::teammates(&self.team_index, &self.agents.pos, true)
        } else {
            Teammates::none()
        };
        let discs = self.household.as_ref().map_or(&[][..], |h| h.discs());
        let (world, dirt, medium, map, power) = (
            &self.world,
            &self.dirt,
            &self.medium,
            &self.known_map,
            &self.power,
        );
        let (pos, heading, t) = (&self.agents.pos, &self.agents.heading, self.t);
        let maps = &self.team.maps;
        let kind = &self.team.kind;
        // (the state it decided in is read while the mind is at hand: a large team's minds lie in bucket
        // order, and a pass in index order would find each one afresh)
        type Item<'a> = (&'a mut Box<dyn Controller>, (&'a mut Action, &'a mut u16));
        let decide = |(a, (c, (act, state))): (usize, Item<'_>)| {
            let s = Sensors {
                world,
                dirt,
                position: pos[a],
                heading_dir: heading[a],
                others: team,
                me: a as u32,
                inbox: medium.inbox(a),
                t,
                map,
                battery: power.as_ref().map(|p| p.share(a)),
                discs,
            };
            *act = c.decide(&s);
            *state = maps[kind[a] as usize].0[c.state()];
        };
        let controllers = &mut self.team.controllers;
        let acts = self
            .agents
            .actions
            .iter_mut()
            .zip(self.agents.state.iter_mut());
        match (&self.team_index, &self.pool) {
            // (a team shared out over the threads is always in buckets: see `shared_out`)
            (None, _) => controllers
                .iter_mut()
                .zip(acts)
                .enumerate()
                .for_each(decide),
            (Some(g), pool) => {
                // a large team decides in bucket order: neighbours one after another read the same
                // squares' lists and dirt blocks, which stay in the caches (each decision is its own, so the
                // order changes nothing else)
                // (each robot put at its rank, which the buckets' sort gave it: no sort of our own)
                let mut work: Vec<Option<_>> = std::iter::repeat_with(|| None).take(n).collect();
                for item in controllers.iter_mut().zip(acts).enumerate() {
                    let place = g.rank(item.0) as usize;
                    work[place] = Some(item);
                }
                // each robot decides while a word of each block the next one will read (its mind's, its
                // square's lists, the dirt round it) is read into the caches, and the lines that point
                // to those blocks for the one after: a large team's data lies far apart in memory, and
                // a robot's misses one after another cost more than its work (docs/scale.md)
                let run = |chunk: &mut [Option<(usize, Item<'_>)>]| {
                    for k in 0..chunk.len() {
                        let (two, one) = (chunk.get(k + 2), chunk.get(k + 1));
                        let at = |r: Option<&Option<(usize, Item<'_>)>>| {
                            r.and_then(|r| r.as_ref()).map(|(b, _)| pos[*b])
                        };
                        read_squares_ahead(world, at(two), at(one));
                        if let Some(Some((_, (c, _)))) = two {
                            c.touch(false);
                        }
                        if let Some(Some((b, (c, _)))) = one {
                            c.touch(true);
                            dirt.touch(pos[*b]);
                        }
                        decide(chunk[k].take().expect("every rank is a robot's"));
                    }
                };
                match pool {
                    Some(pool) => pool.install(|| work.par_chunks_mut(TOUCHED_RUN).for_each(run)),
                    None => run(&mut work),
                }
            }
        }
        self.gather_telemetry();
    }

    /// The controllers' telemetry of this tick (only what is recorded).
    fn gather_telemetry(&mut self) {
        let want_vectors = self.recorders.vectors.is_some();
        let want_goals = self.recorders.goals.is_some();
        if !want_vectors && !want_goals {
            return;
        }
        let tel = &mut self.telemetry;
        tel.vectors.clear();
        tel.goals.clear();
        for a in 0..self.agents.pos.len() {
            let mut v = Visit {
                agent: a as u32,
                labels: self.team.labels(a),
                vectors: want_vectors.then_some(&mut tel.vectors),
                goals: want_goals.then(|| (&mut tel.goals, &mut tel.last_goal[a])),
            };
            self.team.controllers[a].visit(&mut v);
            if want_vectors {
                let c = self.agents.actions[a].v.clip(self.world.max_speed());
                tel.vectors.push((a as u32, 0, c.x, c.y));
            }
        }
    }

    /// Phase 4: agent by agent, clip the command and move with contact against the others' current
    /// positions (and the household's people, pets and clutter); a cut move is a collision, the heading
    /// follows any non-zero motion. A large team on several threads moves in waves, to the same bytes
    /// (see [`crate::waves`]).
    fn actuate_and_move(&mut self) {
        let ag = &mut self.agents;
        let n = ag.pos.len();
        // a robot whose battery ran out stays where it is, vacuum off
        if let Some(p) = &self.power {
            for a in (0..n).filter(|&a| p.ran_out[a]) {
                ag.actions[a] = Action::NONE;
            }
        }
        let top = self.world.max_speed();
        self.disp.clear();
        self.disp
            .extend(ag.actions.iter().map(|act| act.v.clip(top)));
        self.moved.resize(n, motion::Moved::default());
        let discs = self.household.as_ref().map_or(&[][..], |h| h.discs());
        match (&self.team_index, &self.pool) {
            (Some(index), Some(pool)) => {
                let scene = Scene {
                    world: &self.world,
                    index,
                    discs,
                    disp: &self.disp,
                };
                self.waves
                    .move_all(&scene, pool, &mut ag.pos, &mut ag.prev, &mut self.moved)
            }
            _ => {
                let large = self.team_index.is_some();
                for a in 0..n {
                    // (a large team's next robots' squares read ahead, as in sense and decide)
                    if large {
                        read_squares_ahead(
                            &self.world,
                            ag.pos.get(a + 2).copied(),
                            ag.pos.get(a + 1).copied(),
                        );
                    }
                    let team = Sim::teammates(&self.team_index, &ag.pos, false);
                    let m =
                        motion::advance_among(&self.world, team, a, discs, ag.pos[a], self.disp[a]);
                    ag.prev[a] = ag.pos[a];
                    ag.pos[a] = m.end;
                    self.moved[a] = m;
                }
            }
        }
        for a in 0..n {
            self.settle(a);
        }
    }

    /// What robot `a`'s move did: its heading, its tallies, its battery, the impacts and the regions'.
    fn settle(&mut self, a: usize) {
        let ag = &mut self.agents;
        let moved = self.moved[a];
        let act = &ag.actions[a];
        let delta = ag.pos[a] - ag.prev[a];
        if delta.norm2() > 1e-18 {
            let was = ag.heading[a];
            ag.heading[a] = delta.unit();
            self.tallies[a].turns += u32::from(was.dot(ag.heading[a]) < self.turn_cos);
        }
        ag.vacuum[a] = act.vacuum;
        self.tallies[a].moved(delta.norm(), moved.cut, ag.state[a] as usize, act.vacuum);
        if let Some(p) = &mut self.power {
            p.spend(a, act, ag.pos[a], self.world.dock());
        }
        if let Some(i) = &moved.impact {
            self.impacts.add(i);
        }
        if !self.region_tally.is_empty() {
            if let Some(r) = self.world.region_at(ag.pos[a]) {
                let t = &mut self.region_tally[r];
                t.agent_time += 1;
                t.collisions += u64::from(moved.cut);
                t.impact_energy += moved.impact.map_or(0.0, |i| i.speed * i.speed);
            }
        }
    }

    /// Phase 5: in a household, people and pets move (in sub-steps, against the robots' new positions),
    /// and the robots' clearance to them is measured.
    fn people_and_pets_move(&mut self) {
        if let Some(h) = &mut self.household {
            h.move_actors(self.t, &self.world, &self.agents.pos);
            h.measure(&self.agents.pos, &self.world);
        }
    }

    /// Phase 6: clean the swept swaths, then mop (mopping counts only floor that is already clean).
    fn clean(&mut self) {
        let half = self.world.swath_width() / 2.0;
        match self.pool.take() {
            Some(pool) => {
                self.clean_on(&pool, half);
                self.pool = Some(pool);
            }
            pool => {
                self.pool = pool;
                let ag = &self.agents;
                for a in 0..ag.pos.len() {
                    if ag.actions[a].vacuum {
                        // (a segment cleans a few cells; an agent's total is below the world's cell
                        // count)
                        self.tallies[a].cells_cleaned +=
                            self.dirt.clean_segment(ag.prev[a], ag.pos[a], half) as u32;
                    }
                }
            }
        }
        let ag = &self.agents;
        for a in 0..ag.pos.len() {
            if ag.actions[a].mop {
                self.tallies[a].cells_mopped +=
                    self.dirt.mop_segment(ag.prev[a], ag.pos[a], half) as u32;
                self.tallies[a].mop_on += 1;
            }
        }
    }

    /// Phase 6 for a team on `pool`'s threads: every vacuuming robot's cells are found at once, from
    /// the dirt as the moves left it, stretch by stretch on the threads; then the robots clean them in
    /// index order, each the cells that earlier robots have not. That is what cleaning one robot after
    /// another cleans, cell for cell and in the same order (a robot cleans the dirty cells near its
    /// path, and cleaning only takes dirt away), so the trace does not change.
    fn clean_on(&mut self, pool: &rayon::ThreadPool, half: f64) {
        let ag = &self.agents;
        let n = ag.pos.len();
        let stretches = n.div_ceil(CLEAN_STRETCH);
        self.to_clean.resize_with(stretches, Default::default);
        let dirt = &self.dirt;
        pool.install(|| {
            self.to_clean
                .par_iter_mut()
                .enumerate()
                .for_each(|(k, (cells, ends))| {
                    cells.clear();
                    ends.clear();
                    for a in k * CLEAN_STRETCH..((k + 1) * CLEAN_STRETCH).min(n) {
                        if ag.actions[a].vacuum {
                            dirt.dirty_near_segment_into(ag.prev[a], ag.pos[a], half, cells);
                        }
                        ends.push(cells.len() as u32);
                    }
                })
        });
        for (k, (cells, ends)) in self.to_clean.iter().enumerate() {
            let mut from = 0;
            for (a, &end) in (k * CLEAN_STRETCH..).zip(ends) {
                let mine = &cells[from..end as usize];
                from = end as usize;
                if !mine.is_empty() {
                    self.tallies[a].cells_cleaned += self.dirt.clean_listed(mine) as u32;
                }
            }
        }
    }

    /// Phase 7: what each agent broadcast this cycle goes on the medium, from where it is now.
    fn send(&mut self) {
        if !self.team.talking {
            return;
        }
        let ag = &self.agents;
        for a in 0..ag.pos.len() {
            if ag.actions[a].broadcast {
                self.medium.send(
                    self.t,
                    Heard {
                        sender: a as u32,
                        position: ag.pos[a],
                        state: ag.state[a],
                        vacuuming: ag.actions[a].vacuum,
                        claim: ag.actions[a].claim,
                        heard_at: 0,
                    },
                );
            }
        }
    }

    /// Phase 8: the frame to every recorder; the clean count, milestones and completion.
    fn record(&mut self) {
        self.hand_to_recorders(false);
        self.progress
            .record(self.t, self.dirt.clean_cells(), self.dirt.occluded_cells());
    }

    /// Per region: cleanable and clean cells (by the region of each cell's centre), the time all of them
    /// were clean, agent time and collisions.
    fn region_summary(&self) -> serde_json::Map<String, serde_json::Value> {
        let regions = self.world.regions();
        let (nx, ny) = self.world.cells();
        let times = self.dirt.clean_times();
        let mut cleanable = vec![0u64; regions.len()];
        let mut clean = vec![0u64; regions.len()];
        let mut last = vec![0u32; regions.len()];
        for j in 0..ny {
            for i in 0..nx {
                if !self.cleanable.is_cleanable(i, j) {
                    continue;
                }
                if let Some(r) = self
                    .world
                    .region_at(Vec2::new(i as f64 + 0.5, j as f64 + 0.5))
                {
                    cleanable[r] += 1;
                    let t = times[j * nx + i];
                    if t != u32::MAX {
                        clean[r] += 1;
                        last[r] = last[r].max(t);
                    }
                }
            }
        }
        regions
            .iter()
            .enumerate()
            .map(|(r, reg)| {
                let done = cleanable[r] > 0 && clean[r] == cleanable[r];
                (
                    reg.name.clone(),
                    serde_json::json!({
                        "kind": reg.kind,
                        "cleanable_cells": cleanable[r],
                        "clean_cells": clean[r],
                        "time_to_clean": done.then_some(last[r]),
                        "agent_time": self.region_tally[r].agent_time,
                        "collisions": self.region_tally[r].collisions,
                        "impact_energy": self.region_tally[r].impact_energy,
                    }),
                )
            })
            .collect()
    }

    /// At the close, the minds and the moves' working lists are done with: they go before the summary's
    /// per-agent figures are built, so that a swarm's close does not hold both at once (its peak of
    /// memory would be there).
    fn let_go_of_the_minds(&mut self) {
        self.team.controllers = Vec::new();
        self.team_index = None;
        self.pool = None;
        self.disp = Vec::new();
        self.moved = Vec::new();
        self.waves = Waves::default();
        self.telemetry = Telemetries::default();
    }

    /// Close the run: its summary and records.
    pub fn finish(mut self) -> Run {
        self.start_recorders();
        self.let_go_of_the_minds();
        let total = self.dirt.cleanable_cells();
        let mut summary = Summary::new(
            self.cfg.seed,
            &self.world,
            &self.team.state_names,
            &self.tallies,
            total,
            self.dirt.clean_cells(),
            self.t,
            self.progress.time_to_clean(),
            self.progress.milestones(),
        );
        if self.tallies.iter().any(|t| t.mop_on > 0) {
            summary.mopped_coverage = Some(if total == 0 {
                1.0
            } else {
                self.dirt.mopped_cells() as f64 / total as f64
            });
        }
        if self.team.talking {
            summary.messages = Some(self.medium.stats());
        }
        summary.impacts = self.impacts.clone();
        summary.battery = self.power.as_ref().map(|p| p.stats.clone());
        let battery = self.power.take().map(|p| p.track).unwrap_or_default();
        if !self.world.regions().is_empty() {
            summary.regions = Some(self.region_summary());
        }
        let mut household = HouseholdRecord::default();
        if let Some(h) = self.household.take() {
            if h.actor_count() > 0 {
                summary.actors = Some(h.safety.figures.clone());
            }
            if h.has_clutter() {
                summary.occluded_at_end = Some(h.cells_under_clutter() as u64);
            }
            household.actors = h.actor_info();
            household.clutter = h.clutter_records();
            household.track = h.into_track();
        }
        let cleaned_at = self.dirt.clean_times().to_vec();
        Run {
            seed: self.cfg.seed,
            world: self.world,
            starts: self.starts,
            cleanable: self.cleanable,
            state_names: self.team.state_names,
            trace: self.recorders.trace.map(|r| r.rows).unwrap_or_default(),
            clean_counts: self.progress.into_counts(),
            summary,
            goals: self.recorders.goals.map(|r| r.rows).unwrap_or_default(),
            cleaned_at,
            vectors: self.recorders.vectors.map(|r| r.rows).unwrap_or_default(),
            vector_labels: if self.cfg.record_vectors {
                self.team.vector_labels
            } else {
                Vec::new()
            },
            household,
            battery,
        }
    }
}

/// A look at a run in progress ([`Sim::observe`]).
pub struct Observation<'a> {
    pub t: u64,
    pub positions: &'a [Vec2],
    pub headings: &'a [Vec2],
    pub states: &'a [u16],
    pub state_names: &'a [String],
    pub vacuum: &'a [bool],
    pub clean_cells: usize,
    pub cleanable_cells: usize,
    pub world: &'a World,
    pub dirt: &'a DirtGrid,
}

impl Observation<'_> {
    /// Clean cleanable cells over cleanable cells.
    pub fn coverage(&self) -> f64 {
        if self.cleanable_cells == 0 {
            1.0
        } else {
            self.clean_cells as f64 / self.cleanable_cells as f64
        }
    }
}

/// The agents' batteries (`--battery T`): a full charge is `full` time units of running.
struct Power {
    full: f64,
    charge: Vec<f64>,
    /// Every agent's charge (a share of a full one) at every time unit from 0, time-major: battery.csv.
    track: Vec<f64>,
    ran_out: Vec<bool>,
    charging: Vec<bool>,
    stats: BatteryStats,
}

/// How far from the dock's point a robot charges.
pub const DOCK_REACH: f64 = 0.6;

impl Power {
    fn new(full: f64, agents: usize) -> Power {
        Power {
            full,
            charge: vec![full; agents],
            track: vec![1.0; agents],
            ran_out: vec![false; agents],
            charging: vec![false; agents],
            stats: BatteryStats::default(),
        }
    }

    fn share(&self, a: usize) -> f64 {
        self.charge[a] / self.full
    }

    /// Every agent's charge now as a share of a full one (the last time unit recorded).
    fn now(&self) -> &[f64] {
        &self.track[self.track.len() - self.charge.len()..]
    }

    /// Every agent's charge now, for battery.csv.
    fn record(&mut self) {
        for a in 0..self.charge.len() {
            self.track.push(self.charge[a] / self.full);
        }
    }

    /// One time unit of agent `a`: charging at the dock adds 2% of a full charge; otherwise running costs
    /// one unit of charge, 1.5 with the vacuum on. A battery that empties stops its robot for good.
    fn spend(&mut self, a: usize, act: &Action, at: Vec2, dock: Option<Vec2>) {
        if self.ran_out[a] {
            return;
        }
        let docked = act.charge && dock.is_some_and(|d| (d - at).norm() <= DOCK_REACH);
        if docked {
            if !self.charging[a] {
                self.stats.charges += 1;
            }
            self.charge[a] = (self.charge[a] + 0.02 * self.full).min(self.full);
            self.stats.time_charging += 1;
        } else {
            self.charge[a] -= if act.vacuum { 1.5 } else { 1.0 };
            if self.charge[a] <= 0.0 {
                self.charge[a] = 0.0;
                self.ran_out[a] = true;
                self.stats.ran_out = true;
            }
        }
        self.charging[a] = docked;
    }
}

/// The phases of a time unit, in the order [`Sim::tick`] runs them (ARCHITECTURE.md, "One tick", 0 to 8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    IndexTeam,
    DeliverMessages,
    ClutterComesAndGoes,
    SenseAndDecide,
    ActuateAndMove,
    PeopleAndPetsMove,
    Clean,
    Send,
    Record,
}

impl Phase {
    /// Every phase, in order.
    pub const ALL: [Phase; 9] = [
        Phase::IndexTeam,
        Phase::DeliverMessages,
        Phase::ClutterComesAndGoes,
        Phase::SenseAndDecide,
        Phase::ActuateAndMove,
        Phase::PeopleAndPetsMove,
        Phase::Clean,
        Phase::Send,
        Phase::Record,
    ];

    /// The phase's name, in the paper's words where it has them.
    pub fn name(self) -> &'static str {
        match self {
            Phase::IndexTeam => "index the team",
            Phase::DeliverMessages => "deliver messages",
            Phase::ClutterComesAndGoes => "clutter comes and goes",
            Phase::SenseAndDecide => "sense and decide",
            Phase::ActuateAndMove => "actuate and move",
            Phase::PeopleAndPetsMove => "people and pets move",
            Phase::Clean => "clean",
            Phase::Send => "send",
            Phase::Record => "record",
        }
    }
}

/// What a time unit tells of its phases as they end: nothing without a clock ([`Sim::tick`]).
trait PhaseClock {
    fn start(&mut self);
    fn ended(&mut self, phase: Phase);
}

impl PhaseClock for Option<&mut PhaseTimes> {
    #[inline(always)]
    fn start(&mut self) {
        if let Some(times) = self {
            times.ticks += 1;
            times.last = std::time::Instant::now();
        }
    }

    #[inline(always)]
    fn ended(&mut self, phase: Phase) {
        if let Some(times) = self {
            let now = std::time::Instant::now();
            times.secs[phase as usize] += (now - times.last).as_secs_f64();
            times.last = now;
        }
    }
}

/// The wall time spent in each phase over the time units given to [`Sim::tick_timed`].
#[derive(Clone, Debug)]
pub struct PhaseTimes {
    last: std::time::Instant,
    secs: [f64; Phase::ALL.len()],
    ticks: u64,
}

impl Default for PhaseTimes {
    fn default() -> Self {
        PhaseTimes {
            last: std::time::Instant::now(),
            secs: [0.0; Phase::ALL.len()],
            ticks: 0,
        }
    }
}

impl PhaseTimes {
    /// The time units timed.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The seconds spent in `phase` so far.
    pub fn secs(&self, phase: Phase) -> f64 {
        self.secs[phase as usize]
    }

    /// The seconds spent in every phase so far.
    pub fn total(&self) -> f64 {
        self.secs.iter().sum()
    }
}

/// A large team's reads ahead of a robot's turn (docs/scale.md): where the short lists start for the
/// square of the robot two turns ahead (`two`), and the lists' first entries for the one a turn ahead
/// (`one`), whose starts were read a turn before.
#[inline]
fn read_squares_ahead(world: &World, two: Option<Vec2>, one: Option<Vec2>) {
    if let Some(q) = two {
        world.touch(q, false);
    }
    if let Some(q) = one {
        world.touch(q, true);
    }
}

/// The pool that shares out the ticks on `threads` threads (0: every core); none when one thread is asked for
/// or the team is not to be shared out ([`shared_out`]).
fn thread_pool(
    threads: usize,
    shared: bool,
) -> Result<Option<Arc<rayon::ThreadPool>>, ConfigError> {
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    };
    if threads <= 1 || !shared {
        return Ok(None);
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map(|pool| Some(Arc::new(pool)))
        .map_err(|e| ConfigError::Threads(format!("could not start {threads} threads: {e}")))
}
