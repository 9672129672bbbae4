//! Joining a world over zenoh: the handshake both sides speak, and the
//! agent's side of it (`surveil agent`).
//!
//! An agent knows only an endpoint and its UAV id. It queries
//! `surveil/*/join` with a [`Join`] (protocol version, UAV, the scenario
//! hash it insists on if any, the last trial it ran); the world answers
//! with an [`Offer`]: the next trial's keys and its whole [`TrialSetup`],
//! or "wait", or "done", or a one-line refusal (another protocol version,
//! another scenario, a UAV the scenario lacks or another agent holds).
//! JSON, like processes mode's `setup.json`: policy specs are internally
//! tagged enums, and `float_roundtrip` keeps every float exact.

use super::super::TrialSetup;
use super::super::lockstep::{agent_idle_bound, drive_agent};
use super::{AgentError, AgentOptions, JoinRefused};
use crate::runtime::zenoh::transport::{self as net, ZenohAgent, ZenohRun};
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};
use surveil_world::failure::FailurePlan;
use surveil_world::messages::UavId;
use zenoh::Wait;

/// Version of the handshake, the frames and the setup's JSON: a world and
/// an agent of different versions refuse each other. Bump it when any of
/// them changes shape.
pub const PROTOCOL: u32 = 1;

/// The key every world's join queryable matches.
pub const JOIN_QUERY: &str = "surveil/*/join";

/// How long one join query waits for the world's answer.
const QUERY_TIMEOUT: Duration = Duration::from_secs(2);

/// How often an agent asks again while the world has no trial open.
const RETRY: Duration = Duration::from_millis(20);

/// An agent's request to join.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Join {
    /// First, so a world of any version can read it.
    pub protocol: u32,
    pub uav: UavId,
    /// The scenario hash the agent insists on (`--scenario-hash`).
    pub expect: Option<String>,
    /// The last trial this agent ran; it wants a later one.
    pub after: Option<u64>,
    /// Its process id, which a world that spawned its agents may signal.
    pub pid: u32,
}

/// The world's answer.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OfferMsg {
    pub protocol: u32,
    pub offer: Offer,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Offer {
    /// Run this trial, then ask again unless it is the `last`.
    Trial {
        scenario_hash: String,
        run: ZenohRun,
        last: bool,
        /// How long the world waits for every agent; an agent waits at
        /// least as long for its first tick.
        wait_agents_ms: u64,
        setup: Box<TrialSetup>,
    },
    /// No trial is open yet: ask again shortly.
    Wait,
    /// The run is over.
    Done,
}

/// Runs agent `opts.uav` for every trial the world offers, until the last.
/// Returns how many trials it flew.
pub fn run_agent(opts: &AgentOptions) -> anyhow::Result<u64> {
    let world = opts.connect.join(", ");
    let no_world = || AgentError::NoWorld {
        world: world.clone(),
        secs: opts.wait.as_secs(),
    };
    let session = net::open(&[], &opts.connect, opts.wait).map_err(|_| no_world())?;
    let mut after = None;
    let mut flown = 0;
    loop {
        let (run, last, wait_agents, setup) = match join(&session, opts, after, &world)? {
            Offer::Trial {
                run,
                last,
                wait_agents_ms,
                setup,
                ..
            } => (run, last, wait_agents_ms, setup),
            Offer::Done => return Ok(flown),
            Offer::Wait => unreachable!("join waits out `Wait`"),
        };
        let plan = FailurePlan::new(&setup.failures, setup.uavs())?;
        let mut link = ZenohAgent::open(&session, &run, opts.uav)?;
        let first = Duration::from_millis(wait_agents + 2 * setup.deadline_ms.max(1));
        let idle = agent_idle_bound(&setup).max(first);
        drive_agent(setup.agent(opts.uav), &plan, &mut link, idle)?;
        drop(link);
        flown += 1;
        if last {
            return Ok(flown);
        }
        after = Some(run.trial);
    }
}

/// Asks until the world offers a trial or says done (bounded by
/// `opts.wait`).
fn join(
    session: &zenoh::Session,
    opts: &AgentOptions,
    after: Option<u64>,
    world: &str,
) -> anyhow::Result<Offer> {
    let join = Join {
        protocol: PROTOCOL,
        uav: opts.uav,
        expect: opts.expect.clone(),
        after,
        pid: std::process::id(),
    };
    let until = Instant::now() + opts.wait;
    loop {
        match ask(session, &join, world)? {
            Some(Offer::Wait) | None => {}
            Some(offer) => return Ok(offer),
        }
        if Instant::now() >= until {
            return Err(AgentError::NoWorld {
                world: world.to_string(),
                secs: opts.wait.as_secs(),
            }
            .into());
        }
        std::thread::sleep(RETRY);
    }
}

/// One query: the world's offer, `None` if no world answered.
pub(crate) fn ask(
    session: &zenoh::Session,
    join: &Join,
    world: &str,
) -> anyhow::Result<Option<Offer>> {
    let replies = session
        .get(JOIN_QUERY)
        .payload(serde_json::to_vec(join)?)
        .timeout(QUERY_TIMEOUT)
        .wait()
        .map_err(|e| anyhow::anyhow!("join query: {e}"))?;
    // The channel closes when the query is complete (or timed out).
    let Ok(reply) = replies.recv() else {
        return Ok(None);
    };
    let bytes = match reply.result() {
        Ok(sample) => sample.payload().to_bytes().into_owned(),
        Err(e) => {
            let reason = e.payload().try_to_string().unwrap_or_default().into_owned();
            return Err(JoinRefused {
                world: world.to_string(),
                reason,
            }
            .into());
        }
    };
    let garbled = |detail: String| AgentError::Garbled {
        world: world.to_string(),
        detail,
    };
    // The version first, alone: a world of another version may have
    // changed everything else.
    let v: serde_json::Value =
        serde_json::from_slice(&bytes).map_err(|e| garbled(e.to_string()))?;
    let theirs = v.get("protocol").and_then(serde_json::Value::as_u64);
    if theirs != Some(PROTOCOL as u64) {
        let theirs = theirs.map_or("none".to_string(), |t| t.to_string());
        return Err(JoinRefused {
            world: world.to_string(),
            reason: format!("the world speaks protocol version {theirs}, this agent {PROTOCOL}"),
        }
        .into());
    }
    let msg: OfferMsg = serde_json::from_value(v).map_err(|e| garbled(e.to_string()))?;
    Ok(Some(msg.offer))
}
