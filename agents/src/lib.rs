//! `surveil-agents`: the mind of one UAV. The [`agent::Agent`] state
//! machine keeps its own map copy and asks its [`decide::Policy`] where to
//! fly; the policies live in [`policy`], one file each, behind one trait
//! ([`policy::def::PolicyDef`]) and a registry of them by name
//! ([`policy::registry`]), which a user's crate can add its own to.
//! Distances, optimizers and assignment algorithms live beside them;
//! [`radio`], [`gossip`] and [`membership`] are the agent's links, what it
//! learns and passes on beyond them, and its belief of who is alive. No
//! I/O, no clock: the runtime drives it with messages.

pub mod agent;
pub mod assign;
pub mod decide;
pub mod distance;
pub mod endurance;
pub mod gossip;
pub mod membership;
pub mod memo;
pub mod optimize;
pub mod partition;
pub mod policy;
pub mod pose_log;
pub mod radio;
pub mod scale;
pub mod search;
#[cfg(test)]
pub(crate) mod swarm;

pub use agent::{Agent, AgentConfig};
pub use decide::{BuildArgs, Context, Policy, default_w0};
pub use policy::def::{PolicyDef, Tunable, TuneEnv};
pub use policy::registry::Registry;
pub use policy::spec::PolicySpec;
