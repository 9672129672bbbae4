//! One agent's end of the zenoh transport: reads `down/<k>` (ticks and
//! relayed peer updates, in the order the world sent them), publishes on
//! `up/<k>`, and holds the token `alive/<k>` the world watches.

use super::{BYE, COMMAND, KILL, PEER, TICK, ZenohRun, framed, zerr};
use crate::runtime::transport::{AgentLink, TransportError};
use crossbeam_channel::{Receiver, RecvTimeoutError, unbounded};
use std::time::Instant;
use surveil_world::messages::UavId;
use zenoh::Wait;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::sample::Sample;

/// One agent's end of one trial.
pub struct ZenohAgent {
    uav: UavId,
    /// Frames of `down/<k>`, whole (tag first), in arrival order.
    inbox: Receiver<Vec<u8>>,
    /// Peer updates read while looking for a tick.
    peers: Vec<Vec<u8>>,
    closed: bool,
    // Field order is drop order: the token goes first, so the world sees
    // the agent leave before its keys do.
    _token: LivelinessToken,
    up: Publisher<'static>,
    _down: Subscriber<()>,
    _session: zenoh::Session,
}

impl ZenohAgent {
    /// Declares agent `uav`'s keys on `session` (connected to the world):
    /// subscriber and publisher first, the token last, so that once the
    /// world sees the token nothing it sends is lost.
    pub fn open(
        session: &zenoh::Session,
        run: &ZenohRun,
        uav: UavId,
    ) -> Result<Self, TransportError> {
        if uav as usize >= run.agents {
            return Err(TransportError::NoSuchUav(uav));
        }
        let (tx, inbox) = unbounded();
        let down_key = run.key(&format!("down/{uav}"));
        let down = session
            .declare_subscriber(down_key.clone())
            .callback(move |s: Sample| {
                let _ = tx.send(s.payload().to_bytes().into_owned());
            })
            .wait()
            .map_err(zerr(format!("subscriber {down_key}")))?;
        let up_key = run.key(&format!("up/{uav}"));
        let up = session
            .declare_publisher(up_key.clone())
            .congestion_control(CongestionControl::Drop)
            .wait()
            .map_err(zerr(format!("publisher {up_key}")))?;
        let token_key = run.key(&format!("alive/{uav}"));
        let token = session
            .liveliness()
            .declare_token(token_key.clone())
            .wait()
            .map_err(zerr(format!("token {token_key}")))?;
        Ok(Self {
            uav,
            inbox,
            peers: vec![],
            closed: false,
            _token: token,
            up,
            _down: down,
            _session: session.clone(),
        })
    }

    pub fn uav(&self) -> UavId {
        self.uav
    }

    fn put(&self, tag: u8, msg: &[u8]) -> Result<(), TransportError> {
        self.up
            .put(framed(tag, msg))
            .wait()
            .map_err(zerr(format!("put from uav {}", self.uav)))
    }
}

impl AgentLink for ZenohAgent {
    /// [`TransportError::Closed`] after the world's `bye` (or `kill`):
    /// silence alone never closes, since a network link may come back.
    fn recv_tick(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError> {
        while !self.closed {
            let mut frame = match self.inbox.recv_deadline(until) {
                Ok(f) => f,
                Err(RecvTimeoutError::Timeout) => return Ok(None),
                Err(RecvTimeoutError::Disconnected) => break,
            };
            match frame.first() {
                Some(&TICK) => {
                    frame.remove(0);
                    return Ok(Some(frame));
                }
                Some(&PEER) => {
                    frame.remove(0);
                    self.peers.push(frame);
                }
                Some(&BYE) | Some(&KILL) => self.closed = true,
                _ => {}
            }
        }
        self.closed = true;
        Err(TransportError::Closed)
    }

    /// The updates that came before the last tick: by the relay's order,
    /// every `PeerUpdate(t-1)` of a peer that answered `Tick(t-1)` in time.
    fn drain_peers(&mut self, out: &mut Vec<Vec<u8>>) -> Result<(), TransportError> {
        out.append(&mut self.peers);
        Ok(())
    }

    fn broadcast(&mut self, msg: &[u8]) -> Result<(), TransportError> {
        self.put(PEER, msg)
    }

    fn send_command(&mut self, msg: &[u8]) -> Result<(), TransportError> {
        self.put(COMMAND, msg)
    }
}
