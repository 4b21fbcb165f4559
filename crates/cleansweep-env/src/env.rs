//! Episodes driven by policies: [`Env`] (one episode of one run) and [`VecEnv`] (many at once).

use crate::observe::{self, Layout};
use crate::policy::{ActionKind, Exchange, PolicyController};
use cleansweep_behavior::mind::Steering;
use cleansweep_behavior::{Assemblage, Controller};
use cleansweep_sim::config::MAX_STEPS_LIMIT;
use cleansweep_sim::{ConfigError, RunConfig, Sim};
use cleansweep_world::Vec2;
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{0}")]
    Spec(String),
}

/// The largest patch side (cells).
pub const MAX_PATCH: usize = 63;
/// A gains action's range: each multiplier is clipped to `[0, MAX_GAIN]`.
pub const MAX_GAIN: f64 = 5.0;

/// What an environment is: the run (its world, behavior, agents; the seed is each episode's), how a
/// policy acts, and what it observes and earns.
#[derive(Clone, Debug)]
pub struct EnvSpec {
    pub cfg: RunConfig,
    pub kind: ActionKind,
    /// The observation patches' side, in cells (odd).
    pub patch: usize,
    /// Subtracted from each agent's reward every step.
    pub time_cost: f64,
    /// Steps after which an episode is truncated.
    pub max_steps: u64,
    /// Whether the observation carries what each agent heard from its teammates.
    pub messages: bool,
}

/// What a checked [`EnvSpec`] offers: the action's and observation's shapes and their names.
#[derive(Clone, Debug)]
pub struct EnvInfo {
    /// Numbers in one agent's action (velocity 2, gains one per sum member, select 1).
    pub action_width: usize,
    /// For `select`: how many members the root chooses among.
    pub choices: Option<usize>,
    /// For `select`: the names of those choices; for `gains`: the members scaled.
    pub action_names: Vec<String>,
    pub percept_names: Vec<String>,
    pub state_names: Vec<String>,
    pub layout: Layout,
    pub max_speed: f64,
}

fn node_name(g: &Assemblage, id: usize) -> String {
    use cleansweep_behavior::assemblage::Node;
    match (&g.names[id], &g.nodes[id]) {
        (Some(n), _) => n.clone(),
        (None, Node::Schema { spec, .. }) => spec.name.to_string(),
        (None, Node::Coordinator { op, .. }) => format!("@{}", op.name()),
    }
}

impl EnvSpec {
    /// Check the spec and describe what it offers.
    pub fn check(&self) -> Result<EnvInfo, EnvError> {
        let bad = |m: String| Err(EnvError::Spec(m));
        if !self.cfg.team.is_empty() {
            return bad(
                "an environment runs one behavior for every agent, not a team of several".into(),
            );
        }
        if self.patch.is_multiple_of(2) || self.patch == 0 || self.patch > MAX_PATCH {
            return bad(format!(
                "patch must be an odd number of cells from 1 to {MAX_PATCH}, got {}",
                self.patch
            ));
        }
        if !(self.time_cost.is_finite() && self.time_cost >= 0.0) {
            return bad(format!(
                "time_cost must be a number at least 0, got {}",
                self.time_cost
            ));
        }
        if self.max_steps == 0 || self.max_steps >= MAX_STEPS_LIMIT {
            return bad(format!(
                "max_steps must be from 1 to {}, got {}",
                MAX_STEPS_LIMIT - 1,
                self.max_steps
            ));
        }
        self.cfg.check()?;
        let g = self.cfg.build_behavior()?;
        if self.messages && cleansweep_sim::config::uses_messages(&g).is_none() {
            return bad("messages=True puts what each robot heard in its observation, but this behavior does not broadcast: use one that does (team_state, team_goal)".into());
        }
        let choices = Steering::choices(&g);
        let (action_width, action_names) = match self.kind {
            ActionKind::Velocity => (2, vec!["vx".into(), "vy".into()]),
            ActionKind::Gains => {
                let m = Steering::gain_members(&g);
                if m.is_empty() {
                    return bad("action `gains` scales the members of the behavior's `@sum` assemblages, and this behavior has none: use `velocity` or `select`".into());
                }
                (m.len(), m.iter().map(|&id| node_name(&g, id)).collect())
            }
            ActionKind::Select => {
                if choices.is_none() {
                    return bad(format!(
                        "action `select` chooses among the members of the behavior's top-level competitive operator (`@fsa`, `@activation`, `@priority`, `@max`), but its root is {}: use `velocity` or `gains`",
                        node_name(&g, g.root)
                    ));
                }
                let names = match &g.nodes[g.root] {
                    cleansweep_behavior::assemblage::Node::Coordinator { members, op } => {
                        match op {
                            cleansweep_behavior::assemblage::Operator::Fsa(_)
                            | cleansweep_behavior::assemblage::Operator::Activation(_) => {
                                g.top_states()
                            }
                            _ => members.iter().map(|m| node_name(&g, m.node)).collect(),
                        }
                    }
                    _ => unreachable!("a competitive root is a coordinator"),
                };
                (1, names)
            }
        };
        let percept_names: Vec<String> = (0..g.nodes.len())
            .filter(|&id| g.percept_type(id).is_some())
            .map(|id| node_name(&g, id))
            .collect();
        Ok(EnvInfo {
            action_width,
            choices,
            action_names,
            layout: Layout {
                patch: self.patch,
                percepts: percept_names.len(),
                messages: if self.messages {
                    self.cfg.agents - 1
                } else {
                    0
                },
            },
            percept_names,
            state_names: g.top_states(),
            max_speed: self.cfg.build_world()?.max_speed(),
        })
    }
}

/// One step's outcome: each agent's reward, and whether the episode ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub rewards: Vec<f64>,
    /// The room is clean (or every battery ran out).
    pub terminated: bool,
    /// The step limit was reached first.
    pub truncated: bool,
}

/// One episode: a run whose agents are steered by policies.
pub struct Env {
    spec: Arc<EnvSpec>,
    info: Arc<EnvInfo>,
    sim: Sim<'static>,
    exchange: Vec<Arc<Mutex<Exchange>>>,
    cleaned: Vec<u64>,
    steps: u64,
}

impl Env {
    /// A fresh episode of `spec` from `seed` (the world, if generated, and every draw come from it).
    pub fn new(spec: Arc<EnvSpec>, info: Arc<EnvInfo>, seed: u64) -> Result<Env, EnvError> {
        let mut cfg = spec.cfg.clone();
        cfg.seed = seed;
        cfg.max_steps = MAX_STEPS_LIMIT;
        cfg.record_trace = false;
        cfg.threads = 1;
        let exchange: Vec<Arc<Mutex<Exchange>>> = (0..cfg.agents)
            .map(|_| {
                Arc::new(Mutex::new(Exchange {
                    gains: vec![1.0; info.action_width],
                    ..Default::default()
                }))
            })
            .collect();
        let controllers = Sim::behavior_controllers(&cfg)?
            .into_iter()
            .zip(&exchange)
            .map(|(c, ex)| {
                Box::new(PolicyController::new(c, spec.kind, ex.clone())) as Box<dyn Controller>
            })
            .collect();
        let sim = Sim::with_controllers(&cfg, controllers)?;
        Ok(Env {
            cleaned: vec![0; cfg.agents],
            spec,
            info,
            sim,
            exchange,
            steps: 0,
        })
    }

    pub fn agents(&self) -> usize {
        self.exchange.len()
    }

    /// Set agent `a`'s command from its action (`info.action_width` numbers; `select` as its index).
    /// Out-of-range numbers are clipped to the action space; a NaN is the neutral command.
    pub fn command(&mut self, a: usize, act: &[f32]) {
        let mut ex = self.exchange[a].lock().expect("never poisoned");
        match self.spec.kind {
            ActionKind::Velocity => {
                let m = self.info.max_speed;
                let c = |v: f32| {
                    if v.is_nan() {
                        0.0
                    } else {
                        (v as f64).clamp(-m, m)
                    }
                };
                ex.velocity = Vec2::new(c(act[0]), c(act[1]));
            }
            ActionKind::Gains => {
                for (g, &v) in ex.gains.iter_mut().zip(act) {
                    *g = if v.is_nan() {
                        1.0
                    } else {
                        (v as f64).clamp(0.0, MAX_GAIN)
                    };
                }
            }
            ActionKind::Select => {
                let k = self.info.choices.unwrap_or(1);
                ex.select = if act[0].is_nan() {
                    0
                } else {
                    (act[0].max(0.0) as usize).min(k - 1)
                };
            }
        }
    }

    /// One time unit with the commands set: each agent's newly cleaned cells minus the time cost.
    pub fn step(&mut self) -> Step {
        self.sim.tick();
        self.steps += 1;
        let rewards = (0..self.agents())
            .map(|a| {
                let now = self.sim.cells_cleaned(a);
                let r = (now - self.cleaned[a]) as f64 - self.spec.time_cost;
                self.cleaned[a] = now;
                r
            })
            .collect();
        let terminated = self.sim.is_clean() || self.sim.all_ran_out();
        Step {
            rewards,
            terminated,
            truncated: !terminated && self.steps >= self.spec.max_steps,
        }
    }

    /// Agent `a`'s observation, written into `out` (`info.layout.len()` numbers).
    pub fn observe(&self, a: usize, out: &mut [f32]) {
        let ex = self.exchange[a].lock().expect("never poisoned");
        self.info.layout.write(&self.sim, a, &ex, out);
    }

    /// The room now, `scale` pixels per cell: `(height, width, rgb)`.
    pub fn render(&self, scale: usize) -> (usize, usize, Vec<u8>) {
        observe::render(&self.sim, scale)
    }

    /// The run as it stands (time, positions, coverage).
    pub fn sim(&self) -> &Sim<'static> {
        &self.sim
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }
}

/// Many single-agent episodes stepped at once, on the machine's cores. An episode that ends is reset on
/// the next step (Gymnasium's next-step autoreset): that step ignores its action and returns the new
/// episode's first observation with reward 0. Episode seeds after the first come from a ChaCha8 stream
/// of each environment's reset seed, so a seed gives the same episodes on any number of threads.
pub struct VecEnv {
    spec: Arc<EnvSpec>,
    info: Arc<EnvInfo>,
    envs: Vec<Env>,
    seeds: Vec<ChaCha8Rng>,
    ended: Vec<bool>,
    pool: Option<rayon::ThreadPool>,
}

/// One environment's work in a vector step: the environment, its episode seeds, whether its episode
/// ended, its action, and where its results go.
type Work<'a> = (
    (((&'a mut Env, &'a mut ChaCha8Rng), &'a mut bool), &'a [f32]),
    Out<'a>,
);

/// One environment's part of a vector step.
struct Out<'a> {
    obs: &'a mut [f32],
    reward: &'a mut f32,
    terminated: &'a mut bool,
    truncated: &'a mut bool,
}

impl VecEnv {
    /// `n` environments of `spec` on `threads` threads (0: every core), all at seed 0 until reset.
    pub fn new(spec: EnvSpec, n: usize, threads: usize) -> Result<VecEnv, EnvError> {
        if n == 0 {
            return Err(EnvError::Spec("num_envs must be at least 1".into()));
        }
        if spec.cfg.agents != 1 {
            return Err(EnvError::Spec(format!(
                "a vector environment runs one agent per environment, not {} (for teams, use the PettingZoo environment)",
                spec.cfg.agents
            )));
        }
        let info = Arc::new(spec.check()?);
        let spec = Arc::new(spec);
        let envs = (0..n)
            .map(|i| Env::new(spec.clone(), info.clone(), i as u64))
            .collect::<Result<Vec<_>, _>>()?;
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |t| t.get())
        } else {
            threads
        };
        let pool = if threads > 1 && n > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| {
                        EnvError::Spec(format!("could not start {threads} threads: {e}"))
                    })?,
            )
        } else {
            None
        };
        Ok(VecEnv {
            seeds: (0..n)
                .map(|i| ChaCha8Rng::seed_from_u64(i as u64))
                .collect(),
            ended: vec![false; n],
            spec,
            info,
            envs,
            pool,
        })
    }

    pub fn info(&self) -> &EnvInfo {
        &self.info
    }

    pub fn len(&self) -> usize {
        self.envs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// Every environment's episode restarted: environment `i` from `seeds[i]`; observations into `obs`.
    pub fn reset(&mut self, seeds: &[u64], obs: &mut [f32]) -> Result<(), EnvError> {
        let d = self.info.layout.len();
        for (i, &s) in seeds.iter().enumerate().take(self.envs.len()) {
            self.envs[i] = Env::new(self.spec.clone(), self.info.clone(), s)?;
            let mut rng = ChaCha8Rng::seed_from_u64(s);
            rng.set_stream(1);
            self.seeds[i] = rng;
            self.ended[i] = false;
            self.envs[i].observe(0, &mut obs[i * d..(i + 1) * d]);
        }
        Ok(())
    }

    /// One step of every environment with `actions` (`info.action_width` numbers each), written into the
    /// output slices (one row of `obs` and one entry of the others per environment).
    pub fn step(
        &mut self,
        actions: &[f32],
        obs: &mut [f32],
        rewards: &mut [f32],
        terminated: &mut [bool],
        truncated: &mut [bool],
    ) -> Result<(), EnvError> {
        let (d, w) = (self.info.layout.len(), self.info.action_width);
        let outs: Vec<Out<'_>> = obs
            .chunks_mut(d)
            .zip(rewards.iter_mut())
            .zip(terminated.iter_mut().zip(truncated.iter_mut()))
            .map(|((obs, reward), (terminated, truncated))| Out {
                obs,
                reward,
                terminated,
                truncated,
            })
            .collect();
        let (spec, info) = (&self.spec, &self.info);
        let work = self
            .envs
            .iter_mut()
            .zip(self.seeds.iter_mut())
            .zip(self.ended.iter_mut())
            .zip(actions.chunks(w))
            .zip(outs);
        let one = |((((env, seeds), ended), act), out): Work<'_>| -> Result<(), EnvError> {
            if *ended {
                *env = Env::new(spec.clone(), info.clone(), seeds.next_u64())?;
                *ended = false;
                *out.reward = 0.0;
                *out.terminated = false;
                *out.truncated = false;
            } else {
                env.command(0, act);
                let s = env.step();
                *out.reward = s.rewards[0] as f32;
                *out.terminated = s.terminated;
                *out.truncated = s.truncated;
                *ended = s.terminated || s.truncated;
            }
            env.observe(0, out.obs);
            Ok(())
        };
        match &self.pool {
            Some(pool) => pool.install(|| {
                work.collect::<Vec<_>>()
                    .into_par_iter()
                    .with_min_len(4)
                    .try_for_each(one)
            }),
            None => work.into_iter().try_for_each(one),
        }
    }

    /// Environment `i`'s room now: `(height, width, rgb)`.
    pub fn render(&self, i: usize, scale: usize) -> (usize, usize, Vec<u8>) {
        self.envs[i].render(scale)
    }
}
