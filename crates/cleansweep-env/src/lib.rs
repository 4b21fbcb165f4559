//! # cleansweep-env
//!
//! Learning environments over the steppable engine (Gymnasium's and PettingZoo's shapes; the Python
//! classes in `cleansweep.gym` and `cleansweep.pettingzoo` are thin wrappers of these).
//!
//! - [`policy`]: a policy is one more [`cleansweep_behavior::Controller`]: it wraps the behavior's
//!   assemblage controller and steers it by one of three [`policy::ActionKind`]s: a velocity, the gains
//!   of the cooperative sums, or the root's competitive choice.
//! - [`observe`]: what an agent observes (egocentric patches of dirt and obstacles, its heading, its
//!   behavior's percepts, optionally what it heard) and a picture of the room.
//! - [`env`]: one episode of a [`cleansweep_sim::Sim`] driven by policies ([`env::Env`]), and many
//!   episodes stepped at once on the machine's cores ([`env::VecEnv`]), each reset as Gymnasium's
//!   next-step autoreset documents.
//!
//! Nothing of the simulation is re-implemented here: an environment step is one [`cleansweep_sim::Sim::tick`].

pub mod env;
pub mod observe;
pub mod policy;

pub use env::{Env, EnvError, EnvSpec, Step, VecEnv};
pub use observe::Layout;
pub use policy::ActionKind;
