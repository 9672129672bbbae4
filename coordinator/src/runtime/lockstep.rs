//! The lockstep loops of the concurrent run modes, written once over the
//! transport traits: [`drive_world`] runs the world's side (ticks out,
//! answers in up to the deadline, failures injected and declared by the
//! sans-IO [`Referee`]), [`drive_agent`] one agent's side (its agent's
//! radio decides which peer updates it hears, and when). Threads and
//! processes mode differ only in where these run and which transport they
//! are given; inline mode follows the same protocol without a transport.
//!
//! [`Referee`]: surveil_world::failure::Referee

use super::{LatencyStats, RunError, Timing, TrialOutcome, TrialSetup};
use crate::runtime::transport::busy::longest_wait;
use crate::runtime::transport::{AgentLink, TransportError, WorldLink};
use std::time::{Duration, Instant};
use surveil_agents::{Agent, AgentConfig};
use surveil_world::failure::FailurePlan;
use surveil_world::messages::codec::{decode, encode};
use surveil_world::messages::{Answer, PeerUpdate, TickMsg, UavId};

/// How long the world waits for every agent to connect before tick 0.
/// 30 s: starting 30 agent processes on a loaded 2-core machine takes a
/// few seconds; more than this means something is broken.
pub const READY_TIMEOUT: Duration = Duration::from_secs(30);

/// While commands are missing, how often the world asks whether the
/// missing agents are gone (crashed), to stop waiting early. It changes
/// only the wall time of a detection, never its tick.
const GONE_POLL: Duration = Duration::from_millis(2);

/// How long an agent waits for its next tick before giving up: the
/// world's start-up bound plus the longest wait for a busy peer
/// ([`BUSY_LIMIT`](crate::runtime::transport::busy::BUSY_LIMIT), or the deadline if longer) and one deadline more for
/// the world's own step.
pub fn agent_idle_bound(setup: &TrialSetup) -> Duration {
    let deadline = Duration::from_millis(setup.deadline_ms.max(1));
    READY_TIMEOUT + longest_wait(deadline) + deadline
}

fn decode_as<T: serde::de::DeserializeOwned>(what: &'static str, b: &[u8]) -> Result<T, RunError> {
    decode(b).map_err(|source| RunError::Decode { what, source })
}

/// Runs the world's side of a trial over `link` and returns the outcome.
pub fn drive_world<L: WorldLink>(
    setup: &TrialSetup,
    link: &mut L,
    mode: super::RunMode,
) -> Result<TrialOutcome, RunError> {
    let n = setup.uavs();
    let (_, mut referee) = setup.referee()?;
    let mut world = setup.new_world();
    link.wait_ready(READY_TIMEOUT)?;
    let deadline = Duration::from_millis(setup.deadline_ms);
    // One sample per tick, grown as needed: reserving `ticks` up front would
    // take 800 MB before tick 0 of a 100-million-tick run.
    let mut latency = Vec::with_capacity(setup.world.ticks.clamp(0, 1 << 16) as usize);
    let mut detection = vec![];
    let mut injected: Vec<Option<Instant>> = vec![None; n];
    let mut answers: Vec<Answer> = Vec::with_capacity(n);
    // Unplanned declarations of agents whose link was still up: late
    // answers, not ended processes (those are reported with their exit
    // status by whoever reaps them).
    let mut late: Vec<(UavId, surveil_world::Tick)> = vec![];
    let start = Instant::now();
    while !world.finished() {
        let t = world.now();
        for u in referee.begin_tick(&mut world) {
            link.crash(u)?;
            injected[u as usize] = Some(Instant::now());
        }
        let sent = Instant::now();
        for tick in world.tick_messages() {
            link.send_tick(tick.uav, &encode(&tick))?;
        }
        link.wake_agents()?;
        answers.clear();
        let complete = collect(link, t, referee.awaited(), (sent, deadline), &mut answers)?;
        if complete {
            latency.push(sent.elapsed().as_secs_f64() * 1e6);
        }
        for u in referee.end_tick(&mut world, &answers) {
            let planned = setup.failures.iter().any(|f| f.uav == u && f.tick <= t);
            if !planned && !link.agent_gone(u) {
                late.push((u, t));
            }
            let from = injected[u as usize].unwrap_or(sent);
            detection.push((u, from.elapsed().as_secs_f64() * 1e3));
            // A declared UAV gets no more ticks; a healthy but late agent
            // would otherwise wait for one until its idle bound and fail
            // the run.
            link.forget(u)?;
        }
    }
    let run_ms = start.elapsed().as_secs_f64() * 1e3;
    warn_late(&late, setup.deadline_ms);
    let timing = Timing {
        mode,
        run_ms,
        tick_latency_us: LatencyStats::of(&mut latency),
        detection_ms: detection,
    };
    Ok(TrialOutcome::of(&world, referee, setup.warmup, timing))
}

/// Says on stderr when healthy agents (`late`: UAV and tick, their link
/// still up) were declared failed because their answers came after the
/// deadline: the summary records them as unplanned failures, and the
/// cause is the machine or the swarm's size, not the agents. An agent
/// whose process ended (killed by a signal, say) is not late: its link
/// says it is gone, and its exit status is reported where it is reaped.
fn warn_late(late: &[(UavId, surveil_world::Tick)], deadline_ms: u64) {
    if let Some(&(uav, tick)) = late.first() {
        eprintln!(
            "surveil: warning: {} agent(s) did not answer within the {deadline_ms} ms deadline and were declared failed \
             (unplanned failures in the summary; first: uav {uav} at tick {tick}); raise `[runtime] deadline_ms` if they were only slow",
            late.len(),
        );
    }
}

/// Collects `Answer(t)`s into `out` until every UAV of `pending` answered,
/// the deadline passed, or every UAV still missing is known gone. Returns
/// whether all answered. A deadline that passes while a missing agent is
/// computing ([`WorldLink::agent_busy`]) is moved on by one more
/// `deadline`, up to [`BUSY_LIMIT`](crate::runtime::transport::busy::BUSY_LIMIT) in all: the load of the machine
/// must not decide who is declared failed.
fn collect<L: WorldLink>(
    link: &mut L,
    t: surveil_world::Tick,
    mut pending: Vec<UavId>,
    (sent, deadline): (Instant, Duration),
    out: &mut Vec<Answer>,
) -> Result<bool, RunError> {
    let mut until = sent + deadline;
    let last = sent + longest_wait(deadline);
    while !pending.is_empty() {
        let slice = until.min(Instant::now() + GONE_POLL);
        match link.recv_command(slice)? {
            Some(bytes) => {
                let a: Answer = decode_as("answer", &bytes)?;
                if a.command.t == t {
                    pending.retain(|&u| u != a.command.uav);
                    out.push(a);
                }
            }
            None => {
                let now = Instant::now();
                if pending.iter().all(|&u| link.agent_gone(u)) {
                    return Ok(false);
                }
                if now >= until {
                    if now >= last || !pending.iter().any(|&u| link.agent_busy(u)) {
                        return Ok(false);
                    }
                    until = (now + deadline).min(last);
                }
            }
        }
    }
    Ok(true)
}

/// Runs one agent over `link` until the world is gone (after the last
/// tick, or a crash closing the link), or (an error) until no tick came
/// for `idle`. A silent agent (per
/// `plan`) keeps receiving but sends nothing.
pub fn drive_agent<L: AgentLink>(
    cfg: AgentConfig,
    plan: &FailurePlan,
    link: &mut L,
    idle: Duration,
) -> Result<(), RunError> {
    let uav = cfg.uav;
    let mut agent = Agent::new(cfg);
    let mut raw = vec![];
    loop {
        let bytes = match link.recv_tick(Instant::now() + idle) {
            Ok(Some(b)) => b,
            Ok(None) => {
                return Err(RunError::Timeout {
                    what: format!("a tick for agent {uav}"),
                    ms: idle.as_millis() as u64,
                });
            }
            Err(TransportError::Closed) => return Ok(()),
            Err(e) => return Err(e.into()),
        };
        let tick: TickMsg = decode_as("tick", &bytes)?;
        raw.clear();
        link.drain_peers(&mut raw)?;
        let silent = plan.silent(uav, tick.t);
        // A faster peer may already have answered this same tick, and
        // with a delay updates wait longer: the agent's radio keeps each
        // until the tick it is due and decides there, in (tick, sender)
        // order, so arrival order and wall time change nothing. A silent
        // agent's radio is dead too.
        for b in &raw {
            let u: PeerUpdate = decode_as("peer update", b)?;
            if !silent {
                agent.receive(u);
            }
        }
        if !silent {
            let (update, answer) = agent.on_tick(&tick);
            let failed = |op, source| RunError::AgentLink {
                uav,
                t: tick.t,
                op,
                source,
            };
            if let Some(update) = update {
                link.broadcast(&encode(&update))
                    .map_err(|e| failed("broadcasting its peer update", e))?;
            }
            match link.send_command(&encode(&answer)) {
                Ok(()) => {}
                // The world is gone: it stopped waiting for this answer at
                // the deadline (declaring this agent failed, which the
                // summary records) and the run ended. Nothing is left to
                // answer, as when the world is gone before a tick.
                Err(TransportError::Closed) => return Ok(()),
                Err(e) => return Err(failed("sending its command", e)),
            }
        }
        // After the last tick the agent stays until the world is gone:
        // its command must outlive nothing, and leaving first could drop
        // a sample the world has not read yet.
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::scenario::Scenario;
    use crate::runtime::transport::channel;

    /// An agent whose answer comes after the world ended the run (the
    /// world stopped waiting at the deadline, declaring it) ends cleanly:
    /// the run's outcome already records it, and a closed link there is
    /// no error of the run.
    #[test]
    fn an_answer_after_the_world_ended_is_not_an_error() {
        let text = "ticks = 5\n[area]\nr_sensor = 0.1\n[uav]\ncount = 1\nspeed = 0.2\n[policy]\npolicy = \"target\"\n";
        let sc = Scenario::parse(text, std::path::Path::new("late.toml")).unwrap();
        let setup = sc.trial(&sc.variants()[0], 1, 0);
        let plan = FailurePlan::new(&setup.failures, setup.uavs()).unwrap();
        let (mut world, mut agents) = channel::link(1);
        let tick = setup.new_world().tick_messages().remove(0);
        world.send_tick(0, &encode(&tick)).unwrap();
        // The world is gone before the agent answers: the tick is still
        // delivered, the answer has nowhere to go.
        drop(world);
        let mut link = agents.remove(0);
        let r = drive_agent(setup.agent(0), &plan, &mut link, Duration::from_secs(5));
        assert!(r.is_ok(), "{r:?}");
    }
}
