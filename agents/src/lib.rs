//! `surveil-agents`: the mind of one UAV. The [`agent::Agent`] state
//! machine keeps its own map copy and asks its [`policy::Policy`] where to
//! fly; distances, optimizers and assignment algorithms live beside it.
//! No I/O, no clock: the runtime drives it with messages.

pub mod agent;
pub mod assign;
pub mod distance;
pub mod optimize;
pub mod partition;
pub mod policy;

pub use agent::{Agent, AgentConfig};
pub use policy::{Policy, PolicySpec};
