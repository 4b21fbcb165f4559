//! Perceptual schemas: feature detectors that turn what the robot senses into percepts.
//! Each reads only the read-only [`crate::percept::Sensors`] view.

pub mod battery;
pub mod clock;
pub mod coverage;
pub mod coverage_path;
pub mod detect_current_heading;
pub mod detect_dirt;
pub mod find_obstacle;
pub mod find_people;
pub mod fragile_near;
pub mod hear_team;
pub mod in_region;
pub mod known_map;
pub mod over_dirt;
pub mod over_unmopped;
pub mod plan_path;
