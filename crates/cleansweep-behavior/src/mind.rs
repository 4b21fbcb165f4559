//! One agent's mind: the running state of an assemblage graph, and its evaluation once per cycle.
//!
//! Per cycle: the root is evaluated top-down. Percepts are computed lazily, at most once per cycle per
//! perceptual node, from the [`Sensors`] snapshot taken before anyone moves. An FSA first follows its
//! transitions (chaining within the cycle, never revisiting a state; SCHEMAS.md pitfall 5), then runs
//! the member of the state it ends in; an activation network senses its propositions, spreads activation
//! once ([`crate::coordination::spread`]) and runs the most active executable module's member. Only the
//! members actually run advance their memories (noise's held direction, detect-dirt's target).

pub use crate::motor::Action;

use crate::assemblage::{
    Activation, Assemblage, Condition, Fsa, Member, Node, NodeId, Operator, Proposition,
};
use crate::coordination;
use crate::motor;
use crate::percept::{PerceptValue, Sensors};
use crate::perceptual;
use crate::random::RandomStream;
use crate::registry::SchemaKind;
use rand_chacha::ChaCha8Rng;
use std::sync::{Arc, OnceLock};

/// Values for some of a graph's nodes, indexed by node: only the nodes that have one get a slot, so a
/// mind's memory grows with its perceptual and stateful schemas, not with its whole graph (a swarm has
/// thousands of minds).
#[derive(Clone, Debug)]
struct ByNode<T> {
    /// Per node, its index in `values` (`u32::MAX`: none); shared by every mind of the graph.
    slot: Arc<[u32]>,
    /// (A boxed slice: as long as the graph's nodes that keep one, with no room to grow.)
    values: Box<[T]>,
}

impl<T> ByNode<T> {
    /// The first and last values' discriminant-bearing words, read (see [`Mind::touch`]).
    #[inline]
    fn touch(&self, word: impl Fn(&T) -> u64) -> u64 {
        self.values.first().map_or(0, &word) ^ self.values.last().map_or(0, &word)
    }

    /// A value for each node that `of` gives one, in node order; the table of slots is `shared`'s, or
    /// made now (the first mind of a graph) and kept there.
    fn new(
        graph: &Assemblage,
        shared: &OnceLock<Arc<[u32]>>,
        mut of: impl FnMut(&Node) -> Option<T>,
    ) -> ByNode<T> {
        let known = shared.get().cloned();
        let mut values = Vec::new();
        let mut slot = Vec::new();
        for n in &graph.nodes {
            let v = of(n);
            if known.is_none() {
                slot.push(if v.is_some() {
                    values.len() as u32
                } else {
                    u32::MAX
                });
            }
            values.extend(v);
        }
        let slot = known.unwrap_or_else(|| shared.get_or_init(|| slot.into()).clone());
        debug_assert_eq!(
            slot.iter().filter(|&&k| k != u32::MAX).count(),
            values.len(),
            "every mind of a graph has the same slots"
        );
        ByNode {
            slot,
            values: values.into_boxed_slice(),
        }
    }

    /// Node `id`'s value, if it has one.
    #[inline]
    fn get(&self, id: NodeId) -> Option<&T> {
        self.values.get(self.slot(id))
    }

    /// Where node `id`'s value lies in `values` (`u32::MAX as usize` for a node without one).
    #[inline]
    fn slot(&self, id: NodeId) -> usize {
        self.slot[id] as usize
    }
}

impl<T> std::ops::Index<NodeId> for ByNode<T> {
    type Output = T;
    #[inline]
    fn index(&self, id: NodeId) -> &T {
        &self.values[self.slot[id] as usize]
    }
}

impl<T> std::ops::IndexMut<NodeId> for ByNode<T> {
    #[inline]
    fn index_mut(&mut self, id: NodeId) -> &mut T {
        &mut self.values[self.slot[id] as usize]
    }
}

#[derive(Clone, Debug)]
enum NodeState {
    Noise(motor::noise::State),
    Bounce(motor::bounce::State),
    Spiral(motor::spiral::State),
    WallFollow(motor::wall_follow::State),
    // the large memories are boxed, so that a mind costs little per node (a swarm has thousands)
    DetectDirt(Box<perceptual::detect_dirt::State>),
    PlanPath(Box<perceptual::plan_path::State>),
    CoveragePath(Box<perceptual::coverage_path::State>),
    Fsa { current: usize },
    Activation(Box<Levels>),
}

/// An activation network's running state: each module's activation, scratch for one cycle's
/// increments, and the module that acted last (the first before any has).
#[derive(Clone, Debug)]
struct Levels {
    levels: Vec<f64>,
    inc: Vec<f64>,
    current: usize,
}

/// The running state of one agent's assemblage.
#[derive(Clone, Debug)]
pub struct Mind {
    /// The memories of the schemas and coordinators that keep one.
    states: ByNode<NodeState>,
    /// The percepts of the perceptual schemas, and (by the same slots: one table of them, not two) the
    /// cycle each was last computed in.
    percepts: ByNode<PerceptValue>,
    stamps: Box<[u64]>,
    tick: u64,
    rng: RandomStream,
    /// When on, the output vector of every motor schema that ran this cycle, by node (for the viewer).
    /// (Boxed: a swarm's minds do not record, and keep a pointer, not a list.)
    #[allow(clippy::box_collection)]
    recorder: Option<Box<Vec<(NodeId, cleansweep_world::Vec2)>>>,
    /// What a learned policy sets from outside (none in a plain run).
    steering: Option<Box<Steering>>,
}

/// What a policy sets in a mind each cycle, besides the mind's own workings
/// ([`Mind::steer`]): the gains of the cooperative sums, or which member the root's competitive
/// operator runs.
#[derive(Clone, Debug, Default)]
pub struct Steering {
    /// Per node, its slot in `gains` when it is a member of a `@sum` (`u32::MAX` otherwise).
    slot: Vec<u32>,
    /// A multiplier on each sum member's own gain (1: as written).
    pub gains: Vec<f64>,
    /// The root's choice: an FSA's state, an activation network's module, a `@priority` or `@max`
    /// member; `None`: the root chooses for itself.
    pub select: Option<usize>,
}

impl Steering {
    /// The members of the graph's cooperative sums, once each, in node order: what [`Steering::gains`]
    /// scales, one multiplier each.
    pub fn gain_members(g: &Assemblage) -> Vec<NodeId> {
        let mut out: Vec<NodeId> = Vec::new();
        for n in &g.nodes {
            if let Node::Coordinator {
                op: Operator::Sum,
                members,
            } = n
            {
                for m in members {
                    if !out.contains(&m.node) {
                        out.push(m.node);
                    }
                }
            }
        }
        out.sort_unstable();
        out
    }

    /// How many choices the root's competitive operator has (`None`: the root is not competitive).
    pub fn choices(g: &Assemblage) -> Option<usize> {
        match &g.nodes[g.root] {
            Node::Coordinator { op, members } => match op {
                Operator::Fsa(f) => Some(f.states.len()),
                Operator::Activation(n) => Some(n.modules.len()),
                Operator::Priority | Operator::Max => Some(members.len()),
                Operator::Sum | Operator::Trivial => None,
            },
            Node::Schema { .. } => None,
        }
    }

    /// Steering for `g` that changes nothing: every gain 1, no choice made.
    pub fn neutral(g: &Assemblage) -> Steering {
        let members = Steering::gain_members(g);
        let mut slot = vec![u32::MAX; g.nodes.len()];
        for (k, &m) in members.iter().enumerate() {
            slot[m] = k as u32;
        }
        Steering {
            slot,
            gains: vec![1.0; members.len()],
            select: None,
        }
    }

    #[inline]
    fn gain(&self, node: NodeId) -> f64 {
        self.gains
            .get(self.slot[node] as usize)
            .copied()
            .unwrap_or(1.0)
    }
}

impl Mind {
    /// Read a word of the mind's own lines (`blocks` false), or of each of its blocks (its memories,
    /// percepts and stamps, and detect-dirt's state), so that they are in the caches when it next
    /// decides ([`crate::Controller::touch`]). Changes nothing.
    pub fn touch(&self, blocks: bool) {
        if !blocks {
            // the mind's own lines: its first and last words
            std::hint::black_box(self.states.values.len() ^ self.steering.is_some() as usize);
            return;
        }
        let states = self.states.touch(|s| match s {
            NodeState::DetectDirt(d) => d.touch(),
            NodeState::Fsa { current } => *current as u64,
            _ => 1,
        });
        let percepts = self.percepts.touch(|p| match p {
            PerceptValue::Unsensed => 0,
            _ => 1,
        });
        let stamps =
            self.stamps.first().copied().unwrap_or(0) ^ self.stamps.last().copied().unwrap_or(0);
        std::hint::black_box(states ^ percepts ^ stamps ^ self.tick);
    }

    /// A fresh mind for `graph`; every random draw comes from `rng`.
    pub fn new(graph: &Assemblage, rng: ChaCha8Rng) -> Mind {
        let states = ByNode::new(graph, &graph.mind_slots.states, |n| match n {
            Node::Schema { spec, .. } => match spec.kind {
                SchemaKind::Noise => Some(NodeState::Noise(Default::default())),
                SchemaKind::Bounce => Some(NodeState::Bounce(Default::default())),
                SchemaKind::Spiral => Some(NodeState::Spiral(Default::default())),
                SchemaKind::WallFollow => Some(NodeState::WallFollow(Default::default())),
                SchemaKind::DetectDirt => Some(NodeState::DetectDirt(Default::default())),
                SchemaKind::PlanPath => Some(NodeState::PlanPath(Default::default())),
                SchemaKind::CoveragePath => Some(NodeState::CoveragePath(Default::default())),
                _ => None,
            },
            Node::Coordinator {
                op: Operator::Fsa(f),
                ..
            } => Some(NodeState::Fsa { current: f.start }),
            Node::Coordinator {
                op: Operator::Activation(n),
                ..
            } => Some(NodeState::Activation(Box::new(Levels {
                levels: vec![0.0; n.modules.len()],
                inc: vec![0.0; n.modules.len()],
                current: 0,
            }))),
            Node::Coordinator { .. } => None,
        });
        let perceives = |n: &Node| matches!(n, Node::Schema { spec, .. } if spec.output.is_some());
        let percepts = ByNode::new(graph, &graph.mind_slots.percepts, |n| {
            perceives(n).then(PerceptValue::default)
        });
        Mind {
            states,
            stamps: vec![0; percepts.values.len()].into_boxed_slice(),
            percepts,
            tick: 0,
            rng: RandomStream::new(&rng),
            recorder: None,
            steering: None,
        }
    }

    /// Steer this mind from outside from now on (a learned policy); [`Mind::steering`] changes it.
    pub fn steer(&mut self, s: Steering) {
        self.steering = Some(Box::new(s));
    }

    /// The steering set with [`Mind::steer`], to change between cycles.
    pub fn steering(&mut self) -> Option<&mut Steering> {
        self.steering.as_deref_mut()
    }

    /// Each perceptual schema's number as last sensed, in node order, into `out`: obstacles and teammates
    /// as counts, a goal as its distance (-1 when there is none), a flag as 0 or 1, a heading in radians.
    /// Nothing is sensed for it (a schema the behavior did not consult this cycle keeps its last value; 0
    /// before it is first sensed), so observing a mind never changes what it does.
    pub fn percept_numbers(&self, g: &Assemblage, out: &mut Vec<f64>) {
        out.clear();
        for id in 0..g.nodes.len() {
            if let Some(t) = g.percept_type(id) {
                let v = if self.stamps[self.percepts.slot(id)] == 0 {
                    0.0
                } else {
                    self.percepts[id].number(t)
                };
                out.push(if v.is_finite() { v } else { -1.0 });
            }
        }
    }

    /// Record every motor schema's output vector from now on (see [`Mind::recorded`]).
    pub fn record_vectors(&mut self) {
        self.recorder = Some(Box::default());
    }

    /// The motor schemas' outputs of the last cycle, as `(node, vector)`, in evaluation order.
    pub fn recorded(&self) -> &[(NodeId, cleansweep_world::Vec2)] {
        self.recorder.as_deref().map_or(&[], |r| r.as_slice())
    }

    /// Run one control cycle and return the assemblage's action (not yet clipped to the maximum speed).
    pub fn step(&mut self, g: &Assemblage, s: &Sensors) -> Action {
        self.tick += 1;
        if let Some(r) = &mut self.recorder {
            r.clear();
        }
        let a = self.decide(g, s);
        for p in &mut self.percepts.values {
            p.give_back();
        }
        a
    }

    /// The cycle's action: the root's, or the member a policy chose for it.
    fn decide(&mut self, g: &Assemblage, s: &Sensors) -> Action {
        // a policy's choice for the root (checked once a cycle, not at every coordinator)
        if let Some(k) = self.steering.as_ref().and_then(|st| st.select) {
            if let Node::Coordinator { op, members } = &g.nodes[g.root] {
                let a = self.chosen(g, g.root, op, members, k, s);
                return Mind::capped(g, g.root, a);
            }
        }
        self.action(g, g.root, s)
    }

    /// The top-level coordinator's state index (into [`Assemblage::top_states`]); 0 if it is no FSA.
    pub fn top_state(&self, g: &Assemblage) -> usize {
        match self.states.get(g.root) {
            Some(NodeState::Fsa { current }) => *current,
            Some(NodeState::Activation(l)) => l.current,
            _ => 0,
        }
    }

    /// The target of each detect-dirt module, in node order (for logging what agents chose).
    pub fn detect_dirt_targets(&self) -> impl Iterator<Item = Option<usize>> + '_ {
        self.states.values.iter().filter_map(|s| match s {
            NodeState::DetectDirt(d) => Some(d.target()),
            _ => None,
        })
    }

    /// The percept a perceptual node produced this cycle, if it ran (an obstacle percept as its count:
    /// its list went back to the thread at the end of the cycle, [`PerceptValue::give_back`]).
    pub fn percept(&self, id: NodeId) -> Option<&PerceptValue> {
        let stamp = self.stamps.get(self.percepts.slot(id));
        (stamp == Some(&self.tick) && self.tick > 0).then(|| &self.percepts[id])
    }

    /// Run perceptual node `id` (and first its inputs) unless it already ran this cycle: a percept used by
    /// several schemas and conditions is sensed once.
    #[inline(always)]
    fn sense(&mut self, g: &Assemblage, id: NodeId, s: &Sensors) {
        let stamp = &mut self.stamps[self.percepts.slot(id)];
        if *stamp != self.tick {
            *stamp = self.tick;
            self.sense_now(g, id, s);
        }
    }

    /// [`Mind::sense`]'s work, out of line: the check above is inlined where percepts are asked for.
    #[inline(never)]
    fn sense_now(&mut self, g: &Assemblage, id: NodeId, s: &Sensors) {
        let Node::Schema {
            spec,
            params,
            inputs,
        } = &g.nodes[id]
        else {
            unreachable!("the builder lets only perceptual nodes be sensed")
        };
        for &i in inputs {
            self.sense(g, i, s);
        }
        match spec.kind {
            SchemaKind::FindObstacle => {
                perceptual::find_obstacle::sense(params, s, &mut self.percepts[id])
            }
            SchemaKind::Clock => perceptual::clock::sense(params, s, &mut self.percepts[id]),
            SchemaKind::CoveragePath => {
                let NodeState::CoveragePath(st) = &mut self.states[id] else {
                    unreachable!()
                };
                perceptual::coverage_path::sense(params, s, st, &mut self.percepts[id])
            }
            SchemaKind::FindPeople => {
                perceptual::find_people::sense(params, s, &mut self.percepts[id])
            }
            SchemaKind::OverDirt => perceptual::over_dirt::sense(params, s, &mut self.percepts[id]),
            SchemaKind::DetectCurrentHeading => {
                perceptual::detect_current_heading::sense(s, &mut self.percepts[id])
            }
            SchemaKind::OverUnmopped => {
                perceptual::over_unmopped::sense(params, s, &mut self.percepts[id])
            }
            SchemaKind::HearTeam => perceptual::hear_team::sense(params, s, &mut self.percepts[id]),
            SchemaKind::InRegion => perceptual::in_region::sense(params, s, &mut self.percepts[id]),
            SchemaKind::BatteryLow => {
                perceptual::battery::sense_low(params, s, &mut self.percepts[id])
            }
            SchemaKind::AtDock => {
                perceptual::battery::sense_at_dock(params, s, &mut self.percepts[id])
            }
            SchemaKind::DockGoal => perceptual::battery::sense_dock_goal(s, &mut self.percepts[id]),
            SchemaKind::DockTaken => {
                perceptual::battery::sense_dock_taken(params, s, &mut self.percepts[id])
            }
            SchemaKind::DockAwaited => {
                perceptual::battery::sense_dock_awaited(params, s, &mut self.percepts[id])
            }
            SchemaKind::RegionAhead => {
                perceptual::in_region::sense_ahead(params, s, &mut self.percepts[id])
            }
            SchemaKind::FragileNear => {
                perceptual::fragile_near::sense(params, s, &mut self.percepts[id])
            }
            SchemaKind::DetectDirt => {
                // the team percept is borrowed out of its slot for the call (it is another node's)
                let team = inputs
                    .first()
                    .map(|&i| std::mem::take(&mut self.percepts[i]));
                let out = &mut self.percepts[id];
                let NodeState::DetectDirt(st) = &mut self.states[id] else {
                    unreachable!()
                };
                perceptual::detect_dirt::sense(params, s, st, team.as_ref(), out);
                if let (Some(&i), Some(t)) = (inputs.first(), team) {
                    self.percepts[i] = t;
                }
            }
            SchemaKind::PlanPath => {
                // the embedded goal is borrowed out of its slot for the call (it is another node's)
                let goal = std::mem::take(&mut self.percepts[inputs[0]]);
                let NodeState::PlanPath(st) = &mut self.states[id] else {
                    unreachable!()
                };
                perceptual::plan_path::sense(params, s, st, &goal, &mut self.percepts[id]);
                self.percepts[inputs[0]] = goal;
            }
            _ => unreachable!("motor schemas are not sensed"),
        }
    }

    fn condition(&mut self, g: &Assemblage, c: &Condition, s: &Sensors) -> bool {
        match c {
            Condition::Percept(id) => {
                let src = g.source(*id);
                self.sense(g, src, s);
                let t = g.percept_type(src).expect("a source is a perceptual node");
                self.percepts[src].truth(t)
            }
            Condition::Compare(id, op, v) => {
                let src = g.source(*id);
                self.sense(g, src, s);
                let t = g.percept_type(src).expect("a source is a perceptual node");
                op.holds(self.percepts[src].number(t), *v)
            }
            Condition::Not(a) => !self.condition(g, a, s),
            Condition::And(a, b) => self.condition(g, a, s) && self.condition(g, b, s),
            Condition::Or(a, b) => self.condition(g, a, s) || self.condition(g, b, s),
        }
    }

    /// The action of node `id`: a motor schema acts, a coordinator combines its members.
    fn action(&mut self, g: &Assemblage, id: NodeId, s: &Sensors) -> Action {
        match &g.nodes[id] {
            Node::Schema {
                spec,
                params,
                inputs,
            } => self.motor(id, spec.kind, params, inputs, g, s),
            Node::Coordinator { op, members } => {
                let a = self.coordinate(g, id, op, members, s);
                Mind::capped(g, id, a)
            }
        }
    }

    /// An operating state's speed cap (`@sum(max_speed: 0.3)`) applied to node `id`'s action.
    #[inline]
    fn capped(g: &Assemblage, id: NodeId, mut a: Action) -> Action {
        if let Some(cap) = g.caps.get(id).copied().flatten() {
            a.v = a.v.clip(cap);
        }
        a
    }

    /// A coordinator's own choice among (or combination of) its members.
    fn coordinate(
        &mut self,
        g: &Assemblage,
        id: NodeId,
        op: &Operator,
        members: &[Member],
        s: &Sensors,
    ) -> Action {
        match op {
            Operator::Trivial => self.action(g, members[0].node, s),
            Operator::Sum => self.sum(g, members, s),
            Operator::Max => self.max(g, members, s),
            Operator::Priority => self.priority(g, members, s),
            Operator::Fsa(f) => self.fsa(g, id, f, members, s),
            Operator::Activation(n) => self.activation(g, id, n, members, s),
        }
    }

    /// The member a policy chose for the root runs (an FSA's state `k`, an activation network's module
    /// `k`, member `k` of `@priority` or `@max`); the operator's own logic is skipped, and its state
    /// follows the choice.
    fn chosen(
        &mut self,
        g: &Assemblage,
        id: NodeId,
        op: &Operator,
        members: &[Member],
        k: usize,
        s: &Sensors,
    ) -> Action {
        let member = match op {
            Operator::Fsa(f) => {
                let k = k.min(f.states.len() - 1);
                self.states[id] = NodeState::Fsa { current: k };
                f.states[k].member
            }
            Operator::Activation(n) => {
                let k = k.min(n.modules.len() - 1);
                if let NodeState::Activation(l) = &mut self.states[id] {
                    l.current = k;
                }
                n.modules[k].member
            }
            _ => k.min(members.len() - 1),
        };
        let m = &members[member];
        let a = self.action(g, m.node, s);
        Action {
            v: a.v * m.gain,
            ..a
        }
    }

    /// A motor schema: sense its embedded perceptual schemas, then act on their percepts.
    fn motor(
        &mut self,
        id: NodeId,
        kind: SchemaKind,
        params: &[f64],
        inputs: &[NodeId],
        g: &Assemblage,
        s: &Sensors,
    ) -> Action {
        for &i in inputs {
            self.sense(g, i, s);
        }
        let p = |k: usize| &self.percepts[inputs[k]];
        let out = match kind {
            SchemaKind::AvoidStaticObstacle => motor::avoid_static_obstacle::act(params, p(0)),
            SchemaKind::AvoidPeople => motor::avoid_people::act(params, p(0)),
            SchemaKind::Wait => motor::wait::act(params, p(0)),
            SchemaKind::MoveToGoal => motor::move_to_goal::act(params, p(0)),
            SchemaKind::Probe => {
                motor::probe::act(params, p(0), inputs.get(1).map(|&i| &self.percepts[i]))
            }
            SchemaKind::VacuumDirt => motor::vacuum_dirt::act(),
            SchemaKind::NullMotor => motor::null_motor::act(),
            SchemaKind::MopFloor => motor::mop_floor::act(),
            SchemaKind::Charge => motor::charge::act(),
            SchemaKind::BroadcastState => motor::broadcast::act_state(),
            SchemaKind::BroadcastGoal => motor::broadcast::act_goal(p(0)),
            SchemaKind::Noise => {
                let NodeState::Noise(st) = &mut self.states[id] else {
                    unreachable!()
                };
                motor::noise::act(params, st, &mut self.rng)
            }
            SchemaKind::Bounce => {
                let NodeState::Bounce(st) = &mut self.states[id] else {
                    unreachable!()
                };
                motor::bounce::act(params, &self.percepts[inputs[0]], st, &mut self.rng)
            }
            SchemaKind::Spiral => {
                let NodeState::Spiral(st) = &mut self.states[id] else {
                    unreachable!()
                };
                motor::spiral::act(params, st, self.tick, &mut self.rng)
            }
            SchemaKind::WallFollow => {
                let NodeState::WallFollow(st) = &mut self.states[id] else {
                    unreachable!()
                };
                motor::wall_follow::act(params, &self.percepts[inputs[0]], st, &mut self.rng)
            }
            _ => unreachable!("the builder lets only motor schemas act"),
        };
        if let Some(r) = &mut self.recorder {
            if out.present && out.v != cleansweep_world::Vec2::ZERO {
                r.push((id, out.v));
            }
        }
        out
    }

    /// `@sum`: every member runs (in order), so each keeps its memory current; the weighted sum.
    fn sum(&mut self, g: &Assemblage, members: &[Member], s: &Sensors) -> Action {
        let mut acc = Action::NONE;
        for m in members {
            let a = self.action(g, m.node, s);
            let gain = match &self.steering {
                Some(st) => m.gain * st.gain(m.node),
                None => m.gain,
            };
            coordination::sum_into(&mut acc, gain, a);
        }
        acc
    }

    /// `@max`: every member runs; the strongest weighted output wins (the first of equals).
    fn max(&mut self, g: &Assemblage, members: &[Member], s: &Sensors) -> Action {
        let mut best = Action::NONE;
        for m in members {
            let a = self.action(g, m.node, s);
            best = coordination::max([(1.0, best), (m.gain, a)].into_iter());
        }
        best
    }

    /// `@priority`: lazily, in order; the first member with an output wins and the rest do not run.
    fn priority(&mut self, g: &Assemblage, members: &[Member], s: &Sensors) -> Action {
        for m in members {
            let a = self.action(g, m.node, s);
            if a.present {
                return coordination::priority(std::iter::once((m.gain, a)));
            }
        }
        Action::NONE
    }

    /// `@activation`: sense every proposition, spread activation for one cycle, and run the member of
    /// the most active executable module (none runs when no module is executable).
    fn activation(
        &mut self,
        g: &Assemblage,
        id: NodeId,
        n: &Activation,
        members: &[Member],
        s: &Sensors,
    ) -> Action {
        let mut truth = 0u64;
        for (k, p) in n.propositions.iter().enumerate() {
            if let Proposition::Sensed(c) = p {
                if self.condition(g, c, s) {
                    truth |= 1 << k;
                }
            }
        }
        let NodeState::Activation(l) = &mut self.states[id] else {
            unreachable!()
        };
        let Levels {
            levels,
            inc,
            current,
        } = l.as_mut();
        let Some(chosen) = crate::coordination::spread(n, truth, levels, inc) else {
            return Action::NONE;
        };
        *current = chosen;
        let m = &members[n.modules[chosen].member];
        let a = self.action(g, m.node, s);
        Action {
            v: a.v * m.gain,
            ..a
        }
    }

    /// `@fsa`: follow the transitions first (chaining within the cycle, never revisiting a state),
    /// then run the member of the state it ends in.
    fn fsa(
        &mut self,
        g: &Assemblage,
        id: NodeId,
        f: &Fsa,
        members: &[Member],
        s: &Sensors,
    ) -> Action {
        let NodeState::Fsa { current } = self.states[id] else {
            unreachable!()
        };
        let mut cur = current;
        let mut visited: u64 = 1 << cur;
        'chain: loop {
            for &k in &f.outgoing[cur] {
                let t = &f.transitions[k];
                if self.condition(g, &t.when, s) {
                    if visited & (1 << t.to) != 0 {
                        break 'chain;
                    }
                    cur = t.to;
                    visited |= 1 << cur;
                    continue 'chain;
                }
            }
            break;
        }
        // (in place: assigning a whole state would drop the old one first)
        if let NodeState::Fsa { current } = &mut self.states[id] {
            *current = cur;
        }
        let m = &members[f.states[cur].member];
        let a = self.action(g, m.node, s);
        Action {
            v: a.v * m.gain,
            ..a
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Builder;
    use rand::SeedableRng;

    /// detect-dirt steering move-to-goal, with noise, summed; and with `extra`, an over-dirt before them.
    fn graph(extra: bool) -> Assemblage {
        let mut b = Builder::new();
        if extra {
            let od = b.schema("over_dirt", &[], &[]).unwrap();
            b.schema("null_motor", &[od], &[]).unwrap();
        }
        let dd = b.schema("detect_dirt", &[], &[]).unwrap();
        let go = b.schema("move_to_goal", &[dd], &[]).unwrap();
        let noise = b.schema("noise", &[], &[]).unwrap();
        let root = b.coordinate("sum", &[(go, 1.0), (noise, 0.2)]).unwrap();
        b.finish(root).unwrap()
    }

    #[test]
    fn the_minds_of_a_graph_share_its_tables_of_slots() {
        let (g, other) = (graph(false), graph(true));
        let rng = |s| ChaCha8Rng::seed_from_u64(s);
        let (a, b, c) = (
            Mind::new(&g, rng(1)),
            Mind::new(&g, rng(2)),
            Mind::new(&other, rng(1)),
        );
        assert!(Arc::ptr_eq(&a.states.slot, &b.states.slot));
        assert!(Arc::ptr_eq(&a.percepts.slot, &b.percepts.slot));
        assert!(!Arc::ptr_eq(&a.percepts.slot, &c.percepts.slot));
        // each table says where this graph's values lie: detect-dirt perceives, noise and detect-dirt
        // keep a state; the other graph's over-dirt comes first
        let of = |m: &Mind, g: &Assemblage| -> Vec<Option<usize>> {
            (0..g.nodes.len())
                .map(|id| m.percepts.get(id).map(|_| m.percepts.slot(id)))
                .collect()
        };
        assert_eq!(of(&a, &g).iter().flatten().count(), 1);
        assert_eq!(
            of(&c, &other).iter().flatten().copied().collect::<Vec<_>>(),
            vec![0, 1]
        );
        assert_eq!(a.stamps.len(), 1);
        assert_eq!(c.stamps.len(), 2);
        assert_eq!(a.states.values.len(), 2);
    }
}
