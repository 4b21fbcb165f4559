//! # cleansweep-behavior
//!
//! The robot's mind, in the paper's vocabulary (MacKenzie & Balch 1993, sections II-IV):
//!
//! - [`perceptual`]: perceptual schemas (find-obstacle, detect-dirt, over-dirt, detect-current-heading).
//!   They read a read-only [`percept::Sensors`] view and produce percepts.
//! - [`motor`]: motor schemas (avoid-static-obstacle, noise, move-to-goal, probe, vacuum-dirt, null-motor).
//!   They see only the percepts of their embedded perceptual schemas and produce an [`Action`].
//! - [`assemblage`]: the recursive assemblage graph `A -> [@op A1, ..., An]` and its [`assemblage::Builder`],
//!   the one public way to make a graph (the behavior language compiles to it too).
//! - [`coordination`]: the coordination operators: cooperative `@sum`, competitive `@priority`, `@max`, `@fsa`
//!   and `@activation` (spreading activation, Maes 1989).
//! - [`spec`] (a leaf: what an entry is) and [`registry`]: one entry per schema and operator: name, parameters with units, defaults and ranges, doc, paper reference.
//! - [`controller`]: the engine's boundary: a [`Controller`] decides each agent's action; the assemblage
//!   controller (a graph and its [`Mind`]) is the paper's, baselines and policies are others.
//! - [`mind`]: one agent's running state (schema memories, the FSA's state, an activation network's levels, its
//!   seeded RNG) and the per-tick evaluation; a policy can steer it ([`mind::Steering`]).
//! - [`task`]: the paper's vacuuming task `A_vt` (equations 2-7), built through the builder, with its presets.

pub mod assemblage;
pub mod controller;
pub mod coordination;
pub mod mind;
pub mod motor;
pub mod percept;
pub mod perceptual;
pub mod random;
pub mod registry;
pub mod spec;
pub mod task;

pub use assemblage::{Assemblage, BuildError, Builder, Condition, NodeId};
pub use controller::{AssemblageController, Controller, Telemetry};
pub use mind::{Action, Mind};
pub use percept::Sensors;
pub use task::TaskParams;
