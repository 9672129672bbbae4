//! The world's end of the zenoh transport: publishes on every `down/<k>`,
//! relays and collects from `up/*`, watches the agents' tokens.

use super::{BYE, COMMAND, KILL, PEER, TICK, ZenohRun, framed, uav_of, zerr};
use crate::runtime::transport::{TransportError, WorldLink};
use crossbeam_channel::{Receiver, RecvTimeoutError, unbounded};
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::{Duration, Instant};
use surveil_world::messages::UavId;
use zenoh::Wait;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::sample::{Sample, SampleKind};

/// An agent's token was never seen (still starting).
const UNSEEN: u8 = 0;
/// Its token is there.
const ALIVE: u8 = 1;
/// Its token was there and is gone: the agent is dead or unreachable.
const GONE: u8 = 2;

/// How long the world, done with a trial, waits for the agents to take
/// their `bye` and leave before it lets go of the trial's keys. Agents
/// leave at once; 5 s covers a loaded machine, and a missing agent costs
/// no more than this.
const LEAVE_WAIT: Duration = Duration::from_secs(5);

/// What the world learns of an agent's presence, for whoever shows it.
pub type PresenceHook = Arc<dyn Fn(UavId, bool) + Send + Sync>;

/// The world's end of one trial.
pub struct ZenohWorld {
    down: Arc<Vec<Publisher<'static>>>,
    commands: Receiver<Vec<u8>>,
    presence: Arc<Vec<AtomicU8>>,
    /// Agent processes the world may `SIGKILL` (its own siblings); an
    /// agent without one is stopped by a `kill` message.
    pids: Vec<Option<i32>>,
    crashed: Vec<bool>,
    /// At most one tick per `pace` (real-time runs); `None`: flat out.
    pace: Option<Duration>,
    step_at: Option<Instant>,
    in_step: bool,
    _up: Subscriber<()>,
    _alive: Subscriber<()>,
    _session: zenoh::Session,
}

impl ZenohWorld {
    /// Declares the trial's keys on `session` (the world's, listening).
    /// `hook` hears every token that appears (`true`) or goes (`false`).
    pub fn open(
        session: &zenoh::Session,
        run: &ZenohRun,
        hook: Option<PresenceHook>,
    ) -> Result<Self, TransportError> {
        let n = run.agents;
        let mut down = vec![];
        for k in 0..n {
            let key = run.key(&format!("down/{k}"));
            down.push(
                session
                    .declare_publisher(key.clone())
                    .congestion_control(CongestionControl::Drop)
                    .wait()
                    .map_err(zerr(format!("publisher {key}")))?,
            );
        }
        let down = Arc::new(down);
        let (tx, commands) = unbounded();
        let relay = down.clone();
        let up_key = run.key("up/*");
        let up = session
            .declare_subscriber(up_key.clone())
            .callback(move |s: Sample| {
                let Some(from) = uav_of(s.key_expr().as_str()) else {
                    return;
                };
                let bytes = s.payload().to_bytes();
                match bytes.first() {
                    // Relayed before the command that follows it on `up`
                    // is handed on: see the module above.
                    Some(&PEER) => {
                        for (k, p) in relay.iter().enumerate() {
                            if k as UavId != from {
                                let _ = p.put(s.payload().clone()).wait();
                            }
                        }
                    }
                    Some(&COMMAND) => {
                        let _ = tx.send(bytes[1..].to_vec());
                    }
                    _ => {}
                }
            })
            .wait()
            .map_err(zerr(format!("subscriber {up_key}")))?;
        let presence: Arc<Vec<AtomicU8>> =
            Arc::new((0..n).map(|_| AtomicU8::new(UNSEEN)).collect());
        let seen = presence.clone();
        let alive_key = run.key("alive/*");
        let alive = session
            .liveliness()
            .declare_subscriber(alive_key.clone())
            .history(true)
            .callback(move |s: Sample| {
                let Some(k) = uav_of(s.key_expr().as_str()) else {
                    return;
                };
                let Some(slot) = seen.get(k as usize) else {
                    return;
                };
                let up = s.kind() == SampleKind::Put;
                slot.store(if up { ALIVE } else { GONE }, Ordering::Release);
                if let Some(h) = &hook {
                    h(k, up);
                }
            })
            .wait()
            .map_err(zerr(format!("liveliness subscriber {alive_key}")))?;
        Ok(Self {
            down,
            commands,
            presence,
            pids: vec![None; n],
            crashed: vec![false; n],
            pace: None,
            step_at: None,
            in_step: false,
            _up: up,
            _alive: alive,
            _session: session.clone(),
        })
    }

    /// Lets the world crash agent `uav` with a real `SIGKILL` of `pid`.
    pub fn set_pid(&mut self, uav: UavId, pid: i32) {
        if let Some(p) = self.pids.get_mut(uav as usize) {
            *p = Some(pid);
        }
    }

    /// Starts at most one tick every `pace` (a swarm flying in real time);
    /// the results do not change.
    pub fn set_pace(&mut self, pace: Option<Duration>) {
        self.pace = pace;
    }

    /// The presence of every agent, shared with whoever admits agents.
    pub fn presence(&self) -> Arc<Vec<AtomicU8>> {
        self.presence.clone()
    }

    fn state(&self, uav: UavId) -> u8 {
        self.presence
            .get(uav as usize)
            .map_or(UNSEEN, |p| p.load(Ordering::Acquire))
    }

    /// UAVs not connected yet, or `None` when everyone is.
    fn missing(&self) -> Option<Vec<UavId>> {
        let missing: Vec<UavId> = (0..self.down.len() as UavId)
            .filter(|&k| {
                let matched = self.down[k as usize]
                    .matching_status()
                    .wait()
                    .is_ok_and(|m| m.matching());
                self.state(k) != ALIVE || !matched
            })
            .collect();
        (!missing.is_empty()).then_some(missing)
    }

    fn put(&self, uav: UavId, frame: Vec<u8>) -> Result<(), TransportError> {
        let p = self
            .down
            .get(uav as usize)
            .ok_or(TransportError::NoSuchUav(uav))?;
        p.put(frame)
            .wait()
            .map_err(zerr(format!("put to uav {uav}")))
    }

    /// Whether agent `uav`'s token is there now.
    pub fn is_alive(presence: &[AtomicU8], uav: UavId) -> bool {
        presence
            .get(uav as usize)
            .is_some_and(|p| p.load(Ordering::Acquire) == ALIVE)
    }
}

/// "uavs 1, 4" or "uav 2".
pub fn list_uavs(uavs: &[UavId]) -> String {
    let ids: Vec<String> = uavs.iter().map(|u| u.to_string()).collect();
    let noun = if uavs.len() == 1 { "uav" } else { "uavs" };
    format!("{noun} {}", ids.join(", "))
}

impl WorldLink for ZenohWorld {
    /// Ready when every agent's token is seen and its `down` subscriber
    /// matched (an agent declares its token last, after its subscriber).
    fn wait_ready(&mut self, timeout: Duration) -> Result<(), TransportError> {
        let until = Instant::now() + timeout;
        loop {
            match self.missing() {
                None => return Ok(()),
                Some(m) if Instant::now() >= until => {
                    return Err(TransportError::NotReady(
                        timeout,
                        format!("{} did not join", list_uavs(&m)),
                    ));
                }
                Some(_) => std::thread::sleep(Duration::from_millis(5)),
            }
        }
    }

    fn send_tick(&mut self, uav: UavId, msg: &[u8]) -> Result<(), TransportError> {
        if !self.in_step {
            self.in_step = true;
            if let Some(pace) = self.pace {
                if let Some(at) = self.step_at {
                    std::thread::sleep((at + pace).saturating_duration_since(Instant::now()));
                }
                self.step_at = Some(Instant::now());
            }
        }
        if self.crashed.get(uav as usize) == Some(&true) {
            return Ok(());
        }
        self.put(uav, framed(TICK, msg))
    }

    fn wake_agents(&mut self) -> Result<(), TransportError> {
        // A put is on its way when it returns.
        self.in_step = false;
        Ok(())
    }

    fn recv_command(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError> {
        match self.commands.recv_deadline(until) {
            Ok(m) => Ok(Some(m)),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            // The subscriber (holding the sender) lives as long as we do.
            Err(RecvTimeoutError::Disconnected) => Err(TransportError::Closed),
        }
    }

    fn crash(&mut self, uav: UavId) -> Result<(), TransportError> {
        let pid = *self
            .pids
            .get(uav as usize)
            .ok_or(TransportError::NoSuchUav(uav))?;
        self.crashed[uav as usize] = true;
        match pid {
            Some(pid) => {
                use nix::sys::signal::{Signal, kill};
                kill(nix::unistd::Pid::from_raw(pid), Signal::SIGKILL).map_err(|e| {
                    TransportError::Crash {
                        uav,
                        detail: e.to_string(),
                    }
                })
            }
            None => self.put(uav, vec![KILL]),
        }
    }

    fn agent_gone(&mut self, uav: UavId) -> bool {
        self.state(uav) == GONE
    }
}

impl Drop for ZenohWorld {
    /// Says `bye` to every agent, then waits (bounded) until their tokens
    /// are gone: the `bye` must leave before the keys do, and an agent
    /// that leaves first has read everything it was sent.
    fn drop(&mut self) {
        for k in 0..self.down.len() as UavId {
            if !self.crashed[k as usize] {
                let _ = self.put(k, vec![BYE]);
            }
        }
        let until = Instant::now() + LEAVE_WAIT;
        while Instant::now() < until
            && (0..self.down.len() as UavId).any(|k| self.state(k) == ALIVE)
        {
            std::thread::sleep(Duration::from_millis(2));
        }
    }
}
