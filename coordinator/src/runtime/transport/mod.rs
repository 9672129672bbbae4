//! Transports: how encoded messages travel between the world and the
//! agents in the concurrent run modes. There are three:
//! - [`channel`]: crossbeam channels between threads of one process;
//! - [`iceoryx`]: iceoryx2 shared-memory services between processes;
//! - `zenoh` (cargo feature `zenoh`): zenoh sessions over the network,
//!   between hosts.
//!
//! All carry opaque bytes made by `surveil_world::messages::codec`, so a
//! transport knows nothing of the message types. The lockstep protocol
//! needs no wake-up for peer updates: an agent publishes `PeerUpdate(t)`
//! before `Command(t)`, and the world publishes `Tick(t+1)` only after
//! every `Command(t)`, so when `Tick(t+1)` arrives every `PeerUpdate(t)`
//! is already waiting (channels deliver a send before it returns; iceoryx2
//! and zenoh keep the same order by relaying peer updates through the
//! world, which publishes those of a step before the next step's ticks).
//!
//! The conformance tests in `tests.rs` are written once and run for each
//! backend.

pub mod busy;
pub mod channel;
pub mod iceoryx;
#[cfg(test)]
pub(crate) mod tests;

use std::time::{Duration, Instant};
use surveil_world::messages::UavId;

/// Why a transport operation failed.
#[derive(Debug, thiserror::Error)]
pub enum TransportError {
    /// The other side is gone for good (the world ended, a thread exited).
    #[error("the other side closed the link")]
    Closed,
    /// The UAV id is outside the run.
    #[error("no uav {0} in this run")]
    NoSuchUav(UavId),
    /// An iceoryx2 call failed; `op` names what was attempted.
    #[error("iceoryx2 {op}: {detail}")]
    Iceoryx { op: String, detail: String },
    /// A zenoh call failed; `op` names what was attempted.
    #[error("zenoh {op}: {detail}")]
    Zenoh { op: String, detail: String },
    /// The peers did not all connect within the bound.
    #[error("not all endpoints connected within {0:?}: {1}")]
    NotReady(Duration, String),
    /// Stopping an agent failed.
    #[error("could not stop agent {uav}: {detail}")]
    Crash { uav: UavId, detail: String },
}

/// The world's end of a run's links.
pub trait WorldLink {
    /// Returns once every agent endpoint is connected, so that nothing
    /// sent from tick 0 on is lost; fails after `timeout`.
    fn wait_ready(&mut self, timeout: Duration) -> Result<(), TransportError>;
    /// Queues `Tick` bytes for one agent.
    fn send_tick(&mut self, uav: UavId, msg: &[u8]) -> Result<(), TransportError>;
    /// Wakes the agents once all ticks of a step are sent.
    fn wake_agents(&mut self) -> Result<(), TransportError>;
    /// The next `Command` bytes from any agent, or `None` once `until`
    /// has passed.
    fn recv_command(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError>;
    /// Stops an agent the way a crash does: no goodbye, nothing flushed.
    fn crash(&mut self, uav: UavId) -> Result<(), TransportError>;
    /// The world will send this agent nothing more (it was declared
    /// failed): a transport that can tell the agent so lets it end
    /// instead of waiting out its idle bound. Default: nothing.
    fn forget(&mut self, _uav: UavId) -> Result<(), TransportError> {
        Ok(())
    }
    /// Whether the agent's endpoint is known to be gone (it can never
    /// answer again). `false` when in doubt.
    fn agent_gone(&mut self, uav: UavId) -> bool;
    /// Whether the agent is computing right now (running or waiting for
    /// a CPU), so that a deadline it missed is the machine's load, not a
    /// failure (see [`busy`]). `false` when in doubt, the default.
    fn agent_busy(&mut self, _uav: UavId) -> bool {
        false
    }
}

/// One agent's end of a run's links.
///
/// What an endpoint sent may be lost if it is dropped before the other
/// side received it (iceoryx2 takes a publisher's samples with it), so an
/// agent keeps its endpoint until the world is gone.
pub trait AgentLink {
    /// The next `Tick` bytes for this agent, or `None` once `until` has
    /// passed; [`TransportError::Closed`] once the world is gone.
    fn recv_tick(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError>;
    /// Appends every `PeerUpdate` received since the last call, in any
    /// order.
    fn drain_peers(&mut self, out: &mut Vec<Vec<u8>>) -> Result<(), TransportError>;
    /// Sends `PeerUpdate` bytes to every other agent.
    fn broadcast(&mut self, msg: &[u8]) -> Result<(), TransportError>;
    /// Sends `Command` bytes to the world.
    fn send_command(&mut self, msg: &[u8]) -> Result<(), TransportError>;
}
