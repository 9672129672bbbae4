//! The in-process transport: crossbeam channels between threads.
//!
//! One channel per agent carries its ticks, one per agent its peers'
//! updates, and one shared channel the commands. Channels are unbounded:
//! the lockstep protocol already bounds what is in flight (one tick per
//! agent, `n - 1` peer updates, `n` commands).
//!
//! A crash drops the world's tick sender of that agent: the agent's next
//! receive sees the channel closed and its thread ends, as a crashed
//! computer would, without a goodbye. An agent endpoint marks itself gone
//! when dropped, which is how the world learns a thread has ended, and
//! names its thread's `stat` file at its first receive, which is how the
//! world tells a busy agent from a stalled one ([`super::busy`]).

use super::{AgentLink, TransportError, WorldLink};
use crossbeam_channel::{Receiver, RecvTimeoutError, Sender, TryRecvError, unbounded};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};
use surveil_world::messages::UavId;

/// The world's end.
pub struct ChannelWorld {
    ticks: Vec<Option<Sender<Vec<u8>>>>,
    commands: Receiver<Vec<u8>>,
    alive: Vec<Arc<AtomicBool>>,
    stats: Vec<Arc<OnceLock<Option<PathBuf>>>>,
}

/// One agent's end. `Send`: move it into the agent's thread.
pub struct ChannelAgent {
    uav: UavId,
    ticks: Receiver<Vec<u8>>,
    peers_in: Receiver<Vec<u8>>,
    /// Senders into every agent's peer channel (index = uav).
    peers_out: Vec<Sender<Vec<u8>>>,
    commands: Sender<Vec<u8>>,
    alive: Arc<AtomicBool>,
    /// The `stat` file of the thread that receives this agent's ticks.
    stat: Arc<OnceLock<Option<PathBuf>>>,
}

/// Creates the links of a run with `n` agents.
pub fn link(n: usize) -> (ChannelWorld, Vec<ChannelAgent>) {
    let (cmd_tx, cmd_rx) = unbounded();
    type Pair = (Sender<Vec<u8>>, Receiver<Vec<u8>>);
    let peers: Vec<Pair> = (0..n).map(|_| unbounded()).collect();
    let peer_txs: Vec<Sender<Vec<u8>>> = peers.iter().map(|(s, _)| s.clone()).collect();
    let mut tick_txs = vec![];
    let mut alive = vec![];
    let mut stats = vec![];
    let agents = peers
        .into_iter()
        .enumerate()
        .map(|(i, (_, peers_in))| {
            let (tx, rx) = unbounded();
            tick_txs.push(Some(tx));
            let flag = Arc::new(AtomicBool::new(true));
            alive.push(flag.clone());
            let stat = Arc::new(OnceLock::new());
            stats.push(stat.clone());
            ChannelAgent {
                uav: i as UavId,
                ticks: rx,
                peers_in,
                peers_out: peer_txs.clone(),
                commands: cmd_tx.clone(),
                alive: flag,
                stat,
            }
        })
        .collect();
    let world = ChannelWorld {
        ticks: tick_txs,
        commands: cmd_rx,
        alive,
        stats,
    };
    (world, agents)
}

impl WorldLink for ChannelWorld {
    fn wait_ready(&mut self, _timeout: Duration) -> Result<(), TransportError> {
        Ok(()) // channels exist before any thread starts
    }

    fn send_tick(&mut self, uav: UavId, msg: &[u8]) -> Result<(), TransportError> {
        let tx = self
            .ticks
            .get(uav as usize)
            .ok_or(TransportError::NoSuchUav(uav))?;
        match tx {
            // A gone agent is detected through `agent_gone`, not here.
            Some(tx) => {
                let _ = tx.send(msg.to_vec());
                Ok(())
            }
            None => Ok(()),
        }
    }

    fn wake_agents(&mut self) -> Result<(), TransportError> {
        Ok(()) // a channel send wakes its receiver
    }

    fn recv_command(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError> {
        let wait = until.saturating_duration_since(Instant::now());
        match self.commands.recv_timeout(wait) {
            Ok(m) => Ok(Some(m)),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => {
                // Every agent is gone: behave as a timeout so the deadline
                // logic declares them, without spinning.
                std::thread::sleep(wait);
                Ok(None)
            }
        }
    }

    fn crash(&mut self, uav: UavId) -> Result<(), TransportError> {
        let slot = self
            .ticks
            .get_mut(uav as usize)
            .ok_or(TransportError::NoSuchUav(uav))?;
        *slot = None;
        Ok(())
    }

    /// Closes the agent's tick channel, as a crash does: its thread sees
    /// the world gone and ends.
    fn forget(&mut self, uav: UavId) -> Result<(), TransportError> {
        self.crash(uav)
    }

    fn agent_gone(&mut self, uav: UavId) -> bool {
        self.alive
            .get(uav as usize)
            .is_some_and(|a| !a.load(Ordering::Acquire))
    }

    fn agent_busy(&mut self, uav: UavId) -> bool {
        let stat = self.stats.get(uav as usize).and_then(|s| s.get());
        stat.and_then(Option::as_deref)
            .is_some_and(super::busy::running)
    }
}

impl AgentLink for ChannelAgent {
    fn recv_tick(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError> {
        self.stat.get_or_init(super::busy::of_this_thread);
        let wait = until.saturating_duration_since(Instant::now());
        match self.ticks.recv_timeout(wait) {
            Ok(m) => Ok(Some(m)),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => Err(TransportError::Closed),
        }
    }

    fn drain_peers(&mut self, out: &mut Vec<Vec<u8>>) -> Result<(), TransportError> {
        loop {
            match self.peers_in.try_recv() {
                Ok(m) => out.push(m),
                Err(TryRecvError::Empty) => return Ok(()),
                // Unreachable while we hold a sender to ourselves.
                Err(TryRecvError::Disconnected) => return Ok(()),
            }
        }
    }

    fn broadcast(&mut self, msg: &[u8]) -> Result<(), TransportError> {
        for (i, tx) in self.peers_out.iter().enumerate() {
            if i as UavId != self.uav {
                // A crashed peer's channel may be closed: like a radio
                // message to a lost aircraft, it simply goes nowhere.
                let _ = tx.send(msg.to_vec());
            }
        }
        Ok(())
    }

    fn send_command(&mut self, msg: &[u8]) -> Result<(), TransportError> {
        self.commands
            .send(msg.to_vec())
            .map_err(|_| TransportError::Closed)
    }
}

impl Drop for ChannelAgent {
    fn drop(&mut self) {
        self.alive.store(false, Ordering::Release);
    }
}
