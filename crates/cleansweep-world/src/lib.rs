//! # cleansweep-world
//!
//! The physical side of the simulation, with no knowledge of behaviors:
//!
//! - [`geometry`]: 2-D vectors and the few exact primitives the rest needs (segment distance, ray/circle).
//! - [`world`]: the room (a walled rectangle), circular obstacles and the robot body constants.
//! - [`generate`]: the seeded generator of the paper's room (64 x 64, 15% covered by circles, connected).
//! - [`cleanable`]: which dirt cells a robot can ever clean, and the robot position ("approach point") that cleans each.
//! - [`dirt`]: the dirt grid, cleaning of the swept swath, and a block index for nearest-dirt queries.
//! - [`actors`]: the household's people, pets and clutter, as a world file gives them, and the discs they are.
//! - [`motion`]: moving a disc robot with contact: a move is cut short at the first surface and slides along it.
//!
//! Units are the paper's abstract "units"; time advances in whole time units.

pub mod actors;
pub mod cleanable;
pub mod dirt;
pub mod file;
pub mod generate;
pub mod geometry;
pub mod import;
pub mod motion;
pub mod shape;
mod suggest;
pub mod team;
pub mod world;

pub use dirt::DirtGrid;
pub use geometry::Vec2;
pub use suggest::suggest;
pub use world::{Circle, CircleRecord, SolidInfo, World, WorldData, WorldError};
