//! The message vocabulary of a run, split by direction:
//! - [`world_to_agent`]: `Tick`, the world's word to one UAV each tick;
//! - [`agent_to_world`]: `Answer`, the `Command` (where the UAV will fly)
//!   and the `Report` (what it heard) of one tick;
//! - [`agent_to_agent`]: `PeerUpdate`, what a UAV tells its peers, with
//!   the `View` its plan was made from when a peer needs it.
//!
//! [`codec`] holds the one encode/decode pair every transport uses.

pub mod agent_to_agent;
pub mod agent_to_world;
pub mod codec;
pub mod world_to_agent;

pub use agent_to_agent::{Gossip, PeerUpdate, Record, Stale, View, ViewId};
pub use agent_to_world::{Answer, Command, Report};
pub use world_to_agent::TickMsg;

/// Identity of a UAV within a run: `0..uav_count`.
pub type UavId = u32;
