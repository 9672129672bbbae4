//! `surveil-world`: the shared vocabulary and the ground truth of a
//! persistent-surveillance run (after Nigam & Kroo, IEEE Aerospace 2008).
//!
//! Everything here is a sans-IO state machine or plain data: no threads,
//! no files, no clock. The runtime in `surveil-coordinator` drives it.

pub mod age_map;
pub mod aircraft;
pub mod bound;
pub mod check;
pub mod comms;
pub mod dubins;
pub mod energy;
pub mod failure;
pub mod geometry;
pub mod grid;
pub mod health;
pub mod initial;
pub mod link;
pub mod messages;
pub mod metrics;
pub mod motion;
pub mod paths;
pub mod priority;
pub mod pyramid;
pub mod reach;
pub mod reports;
pub mod rng;
pub mod sensor;
pub mod tour;
pub mod trace;
pub mod world;

pub use age_map::{AgeMap, Tick};
pub use bound::lower_bound;
pub use geometry::{Point, Pose, TimedPoint};
pub use grid::{CellId, Grid};
pub use world::{World, WorldConfig};
