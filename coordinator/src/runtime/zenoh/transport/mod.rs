//! The network transport: zenoh 1.10 sessions over TCP, so the
//! world and each agent may run on different machines.
//!
//! Topology: a star. The world's session listens; every agent's session
//! connects to it and to nothing else (multicast scouting and gossip are
//! off, so sessions meet only through endpoints named on purpose and runs
//! on one network never discover each other). The world relays peer
//! updates, as a ground station relays radio traffic, which is what keeps
//! the lockstep argument of the module above true over a network:
//! - zenoh delivers the messages of one publisher in order, and nothing
//!   more (a peer update sent straight from agent `j` to agent `k` could
//!   overtake, or be overtaken by, the world's next tick to `k`);
//! - agent `j` sends `PeerUpdate(t)` and then `Command(t)` on its one
//!   publisher `up/j`; the world's subscriber callback re-publishes the
//!   update on `down/k` of every other agent *before* it hands the command
//!   on, and `Tick(t+1)` goes out on the same `down/k` only after every
//!   command: so `k` reads every `PeerUpdate(t)` before `Tick(t+1)`;
//! - a killed agent's last update is already in the world's hands when
//!   its command is, so a crash loses nothing a thread or process run
//!   would deliver.
//!
//! Keys of one trial, all under `surveil/<run id>/<trial>/`:
//! - `down/<k>`: world → agent `k`: ticks, relayed peer updates, and the
//!   end-of-trial `bye` (or a `kill` standing in for a crash when the
//!   world cannot signal the agent's process);
//! - `up/<k>`: agent `k` → world: its peer updates and commands;
//! - `alive/<k>`: agent `k`'s liveliness token: the world's
//!   [`WorldLink::agent_gone`] is "its token was seen and is gone now"
//!   (a killed process's connection closes at once; a lost network link
//!   drops the token when the zenoh lease expires, and a token that comes
//!   back means the agent reconnected).
//!
//! Every message is a one-byte tag and the codec's bytes. Subscribers hand
//! their samples to crossbeam channels from zenoh's own threads, so the
//! world and agents wait with plain `recv_deadline` and no async runtime
//! leaks out of this module; every zenoh call is a blocking `.wait()`.
//!
//! Congestion: every publisher *drops* rather than blocks when a link's
//! queue is full. In lockstep a healthy link holds one tick and `n - 1`
//! updates, far below the 1 MB queue configured in [`config`]; only a
//! stalled link fills it, and blocking there would stall the world's
//! relay for every other agent.

mod agent;
mod world;

pub use agent::ZenohAgent;
pub use world::{PresenceHook, ZenohWorld, list_uavs};

use crate::runtime::transport::TransportError;
use serde::{Deserialize, Serialize};
use std::time::Duration;
use surveil_world::messages::UavId;
use zenoh::Wait;

/// A tick for the agent (world → agent).
const TICK: u8 = b'T';
/// A peer update (agent → world, relayed world → other agents).
const PEER: u8 = b'P';
/// A command (agent → world).
const COMMAND: u8 = b'C';
/// The trial is over; the agent leaves (world → agent).
const BYE: u8 = b'B';
/// The agent must stop as a crash would (world → agent), for agents whose
/// process the world cannot signal (on another host).
const KILL: u8 = b'K';

/// 10 s, zenoh's default: how long a silent link lives before its session
/// is closed (and the tokens it carried disappear). Long against the
/// deadline, so a loaded machine never loses a healthy session.
pub const DEFAULT_LEASE_MS: u64 = 10_000;

/// Where one trial's keys live.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ZenohRun {
    /// Unique per world session (see [`run_id`]): two runs on one network
    /// share no key.
    pub run_id: String,
    /// The trial's sequence number within the run.
    pub trial: u64,
    pub agents: usize,
}

impl ZenohRun {
    /// `surveil/<run id>/<trial>`.
    pub fn root(&self) -> String {
        format!("surveil/{}/{}", self.run_id, self.trial)
    }

    fn key(&self, what: &str) -> String {
        format!("{}/{what}", self.root())
    }
}

/// A fresh run id: pid, a process-wide counter and the wall clock, so ids
/// from different hosts and processes differ too.
pub fn run_id() -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    format!("{}-{n}-{nanos:x}", std::process::id())
}

pub(crate) fn zerr<E: std::fmt::Display>(
    op: impl Into<String>,
) -> impl FnOnce(E) -> TransportError {
    let op = op.into();
    move |e| TransportError::Zenoh {
        op,
        detail: e.to_string(),
    }
}

/// The zenoh configuration of a surveil session: peer mode, listening on
/// `listen` and connecting to `connect` only (no multicast scouting, no
/// gossip, so nothing is discovered by accident). With `connect`, opening
/// fails unless the endpoint answers within `connect_timeout`;
/// afterwards a lost connection is retried for good.
pub fn config(
    listen: &[String],
    connect: &[String],
    connect_timeout: Duration,
) -> Result<zenoh::Config, TransportError> {
    // A malformed value is refused by `env::check` at start-up.
    let lease = crate::env::zenoh_lease_ms()
        .ok()
        .flatten()
        .unwrap_or(DEFAULT_LEASE_MS);
    use serde_json::json;
    let settings = [
        ("mode", json!("peer")),
        ("listen/endpoints", json!(listen)),
        ("connect/endpoints", json!(connect)),
        (
            "connect/timeout_ms",
            json!(connect_timeout.as_millis() as u64),
        ),
        ("connect/exit_on_failure", json!(true)),
        // A lost link is retried every 0.5 s, then every 1 s: a UAV back
        // in range rejoins within a second.
        (
            "connect/retry",
            json!({"period_init_ms": 500, "period_max_ms": 1000, "period_increase_factor": 2}),
        ),
        ("scouting/multicast/enabled", json!(false)),
        ("scouting/gossip/enabled", json!(false)),
        ("scouting/delay", json!(0)),
        ("transport/link/tx/lease", json!(lease)),
        // 16 batches of 64 KB (zenoh's maximum) for data: a large tick
        // never meets a full queue on a healthy link.
        ("transport/link/tx/queue/size/data", json!(16)),
    ];
    let mut cfg = zenoh::Config::default();
    for (path, value) in settings {
        let value = value.to_string();
        cfg.insert_json5(path, &value)
            .map_err(zerr(format!("config {path} = {value}")))?;
    }
    Ok(cfg)
}

/// Opens a session with [`config`].
pub fn open(
    listen: &[String],
    connect: &[String],
    connect_timeout: Duration,
) -> Result<zenoh::Session, TransportError> {
    let cfg = config(listen, connect, connect_timeout)?;
    let what = match (listen.is_empty(), connect.is_empty()) {
        (false, _) => format!("listen on {}", listen.join(", ")),
        (true, false) => format!("connect to {}", connect.join(", ")),
        (true, true) => "open a session".to_string(),
    };
    zenoh::open(cfg).wait().map_err(zerr(what))
}

/// The UAV id that ends a key (`.../up/3` → 3).
fn uav_of(key: &str) -> Option<UavId> {
    key.rsplit('/').next()?.parse().ok()
}

fn framed(tag: u8, msg: &[u8]) -> Vec<u8> {
    let mut v = Vec::with_capacity(msg.len() + 1);
    v.push(tag);
    v.extend_from_slice(msg);
    v
}

#[cfg(test)]
pub(crate) mod support;
#[cfg(test)]
mod tests;
