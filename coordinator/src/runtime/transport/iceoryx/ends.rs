//! The two endpoints of the iceoryx2 transport: [`IoxWorld`] in the world
//! process, [`IoxAgent`] in each agent process.

use super::*;
use crate::runtime::transport::busy;

/// The world's end: publishes ticks, collects commands, relays peer
/// updates, kills agents.
pub struct IoxWorld {
    run: IoxRun,
    ticks: Vec<Publisher<Svc, [u8], ()>>,
    tick_topics: Vec<Topic>,
    cmds: Vec<Subscriber<Svc, [u8], ()>>,
    cmd_topics: Vec<Topic>,
    peer_topic: Topic,
    peer_out: Publisher<Svc, [u8], ()>,
    /// Peer updates received since the last relay (see [`bundle_push`]).
    relay: Vec<u8>,
    tick_ready: Notifier<Svc>,
    tick_ready_svc: EventFactory<Svc>,
    cmd_ready: Listener<Svc>,
    cmd_ready_svc: EventFactory<Svc>,
    /// Process id of each agent, for crash injection.
    pids: Vec<Option<i32>>,
    pending: VecDeque<Vec<u8>>,
    _node: Node<Svc>,
}

impl IoxWorld {
    /// Opens the world's ports. `pids[k]` is agent `k`'s process (none in
    /// tests that run agents as threads: a crash then only disconnects).
    pub fn open(run: &IoxRun, pids: Vec<Option<i32>>) -> Result<Self, TransportError> {
        let node = run.node("world")?;
        let n = run.agents;
        let mut ticks = vec![];
        let mut tick_topics = vec![];
        let mut cmds = vec![];
        let mut cmd_topics = vec![];
        for k in 0..n {
            let t = open_topic(&node, run.name(&format!("tick/{k}"))?)?;
            ticks.push(publisher(&t)?);
            tick_topics.push(t);
            let c = open_topic(&node, run.name(&format!("cmd/{k}"))?)?;
            cmds.push(subscriber(&c)?);
            cmd_topics.push(c);
        }
        let peer_topic = open_topic(&node, run.name("peer")?)?;
        let tick_ready_svc = open_event(&node, run.name("tick-ready")?)?;
        let cmd_ready_svc = open_event(&node, run.name("cmd-ready")?)?;
        Ok(Self {
            run: run.clone(),
            ticks,
            tick_topics,
            cmds,
            cmd_topics,
            peer_out: publisher(&peer_topic)?,
            peer_topic,
            relay: vec![],
            tick_ready: tick_ready_svc
                .notifier_builder()
                .create()
                .map_err(iox("create notifier"))?,
            tick_ready_svc,
            cmd_ready: cmd_ready_svc
                .listener_builder()
                .create()
                .map_err(iox("create listener"))?,
            cmd_ready_svc,
            pids,
            pending: VecDeque::new(),
            _node: node,
        })
    }

    /// What is still missing before tick 0, or `None` when all is there.
    fn missing(&self) -> Option<String> {
        let n = self.run.agents;
        let mut gaps = vec![];
        for k in 0..n {
            if self.tick_topics[k].dynamic_config().number_of_subscribers() < 1 {
                gaps.push(format!("tick/{k} subscriber"));
            }
            if self.cmd_topics[k].dynamic_config().number_of_publishers() < 1 {
                gaps.push(format!("cmd/{k} publisher"));
            }
        }
        let peer = self.peer_topic.dynamic_config();
        let (p, s) = (peer.number_of_publishers(), peer.number_of_subscribers());
        if p < 1 || s < n {
            gaps.push(format!("peer: {p}/1 publishers, {s}/{n} subscribers"));
        }
        let l = self.tick_ready_svc.dynamic_config().number_of_listeners();
        let m = self.cmd_ready_svc.dynamic_config().number_of_notifiers();
        if l < n || m < n {
            gaps.push(format!("events: {l}/{n} listeners, {m}/{n} notifiers"));
        }
        (!gaps.is_empty()).then(|| gaps.join(", "))
    }
}

impl WorldLink for IoxWorld {
    fn wait_ready(&mut self, timeout: Duration) -> Result<(), TransportError> {
        let until = Instant::now() + timeout;
        loop {
            match self.missing() {
                None => return Ok(()),
                Some(gaps) if Instant::now() >= until => {
                    return Err(TransportError::NotReady(timeout, gaps));
                }
                Some(_) => std::thread::sleep(Duration::from_millis(2)),
            }
        }
    }

    fn send_tick(&mut self, uav: UavId, msg: &[u8]) -> Result<(), TransportError> {
        // The first tick of a step: the updates of the last go out first.
        if !self.relay.is_empty() {
            send(&self.peer_out, &self.relay)?;
            self.relay.clear();
        }
        let p = self
            .ticks
            .get(uav as usize)
            .ok_or(TransportError::NoSuchUav(uav))?;
        send(p, msg)
    }

    fn wake_agents(&mut self) -> Result<(), TransportError> {
        self.tick_ready.notify().map_err(iox("notify"))?;
        Ok(())
    }

    fn recv_command(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError> {
        loop {
            if let Some(m) = self.pending.pop_front() {
                return Ok(Some(m));
            }
            // Drain before waiting: a notification that came in between
            // is still counted, so no wake-up is lost.
            for s in &self.cmds {
                while let Some(sample) = s.receive().map_err(iox("receive"))? {
                    match sample.payload().split_first() {
                        Some((&PEER, msg)) => bundle_push(&mut self.relay, msg),
                        Some((&COMMAND, msg)) => self.pending.push_back(msg.to_vec()),
                        _ => {}
                    }
                }
            }
            if !self.pending.is_empty() {
                continue;
            }
            if Instant::now() >= until {
                return Ok(None);
            }
            wait(&self.cmd_ready, until)?;
        }
    }

    fn crash(&mut self, uav: UavId) -> Result<(), TransportError> {
        let pid = *self
            .pids
            .get(uav as usize)
            .ok_or(TransportError::NoSuchUav(uav))?;
        if let Some(pid) = pid {
            use nix::sys::signal::{Signal, kill};
            kill(nix::unistd::Pid::from_raw(pid), Signal::SIGKILL).map_err(|e| {
                TransportError::Crash {
                    uav,
                    detail: e.to_string(),
                }
            })?;
        }
        Ok(())
    }

    /// Gone once its dead node was cleaned out of its command service:
    /// a killed process holds no file lock, so iceoryx2 sees it dead;
    /// nobody cleans it unless asked, so this asks.
    fn agent_gone(&mut self, uav: UavId) -> bool {
        let Some(topic) = self.cmd_topics.get(uav as usize) else {
            return false;
        };
        topic.try_cleanup_dead_nodes();
        topic.dynamic_config().number_of_publishers() == 0
    }

    /// Busy when the agent's process is running or runnable; an agent
    /// run as a thread (no pid) never is.
    fn agent_busy(&mut self, uav: UavId) -> bool {
        let pid = self.pids.get(uav as usize).copied().flatten();
        pid.is_some_and(|p| busy::running(&busy::of_process(p)))
    }
}

/// One agent's end.
pub struct IoxAgent {
    uav: UavId,
    tick: Subscriber<Svc, [u8], ()>,
    tick_topic: Topic,
    tick_ready: Listener<Svc>,
    peer_in: Subscriber<Svc, [u8], ()>,
    cmd: Publisher<Svc, [u8], ()>,
    cmd_ready: Notifier<Svc>,
    /// Whether a tick arrived yet: before that, no world publisher is
    /// normal (the world starts after the agents).
    heard_world: bool,
    _node: Node<Svc>,
}

/// How often an idle agent checks whether the world is still there.
const WORLD_CHECK: Duration = Duration::from_millis(100);

impl IoxAgent {
    pub fn open(run: &IoxRun, uav: UavId) -> Result<Self, TransportError> {
        if uav as usize >= run.agents {
            return Err(TransportError::NoSuchUav(uav));
        }
        let node = run.node(&format!("agent-{uav}"))?;
        let tick_topic = open_topic(&node, run.name(&format!("tick/{uav}"))?)?;
        let cmd_topic = open_topic(&node, run.name(&format!("cmd/{uav}"))?)?;
        let peer = open_topic(&node, run.name("peer")?)?;
        let tick_ready = open_event(&node, run.name("tick-ready")?)?;
        let cmd_ready = open_event(&node, run.name("cmd-ready")?)?;
        Ok(Self {
            uav,
            tick: subscriber(&tick_topic)?,
            tick_ready: tick_ready
                .listener_builder()
                .create()
                .map_err(iox("create listener"))?,
            tick_topic,
            peer_in: subscriber(&peer)?,
            cmd: publisher(&cmd_topic)?,
            cmd_ready: cmd_ready
                .notifier_builder()
                .create()
                .map_err(iox("create notifier"))?,
            heard_world: false,
            _node: node,
        })
    }

    pub fn uav(&self) -> UavId {
        self.uav
    }

    fn world_gone(&self) -> bool {
        self.tick_topic.try_cleanup_dead_nodes();
        self.tick_topic.dynamic_config().number_of_publishers() == 0
    }
}

impl AgentLink for IoxAgent {
    fn recv_tick(&mut self, until: Instant) -> Result<Option<Vec<u8>>, TransportError> {
        loop {
            if let Some(s) = self.tick.receive().map_err(iox("receive tick"))? {
                self.heard_world = true;
                return Ok(Some(s.payload().to_vec()));
            }
            let now = Instant::now();
            if now >= until {
                return Ok(None);
            }
            wait(&self.tick_ready, until.min(now + WORLD_CHECK))?;
            if self.heard_world && !self.tick.has_samples().unwrap_or(true) && self.world_gone() {
                return Err(TransportError::Closed);
            }
        }
    }

    fn drain_peers(&mut self, out: &mut Vec<Vec<u8>>) -> Result<(), TransportError> {
        while let Some(sample) = self.peer_in.receive().map_err(iox("receive peers"))? {
            bundle_split(sample.payload(), out).ok_or_else(|| TransportError::Iceoryx {
                op: "receive peers".into(),
                detail: "a cut bundle of peer updates".into(),
            })?;
        }
        Ok(())
    }

    fn broadcast(&mut self, msg: &[u8]) -> Result<(), TransportError> {
        // Relayed by the world to every agent, this one too; receivers
        // drop their own updates (the radio ignores `from == self`).
        send_tagged(&self.cmd, PEER, msg)
    }

    fn send_command(&mut self, msg: &[u8]) -> Result<(), TransportError> {
        send_tagged(&self.cmd, COMMAND, msg)?;
        self.cmd_ready.notify().map_err(iox("notify"))?;
        Ok(())
    }
}
