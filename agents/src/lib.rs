//! `surveil-agents`: the mind of one UAV. The [`agent::Agent`] state
//! machine keeps its own map copy and asks its [`decide::Policy`] where to
//! fly; the policies live in [`policy`], one file each, and [`spec`] is
//! the scenario's choice among them. Distances, optimizers and assignment
//! algorithms live beside them; [`radio`], [`gossip`] and [`membership`]
//! are the agent's links, what it learns and passes on beyond them, and
//! its belief of who is alive. No I/O, no clock: the
//! runtime drives it with messages.

pub mod agent;
pub mod assign;
pub mod decide;
pub mod distance;
pub mod gossip;
pub mod membership;
pub mod optimize;
pub mod partition;
pub mod policy;
pub mod pose_log;
pub mod radio;
pub mod search;
pub mod spec;
#[cfg(test)]
pub(crate) mod swarm;
pub mod tuned;

pub use agent::{Agent, AgentConfig};
pub use decide::{Policy, default_w0};
pub use spec::{PolicyKind, PolicySpec};
pub use tuned::{Layout, Weights};
