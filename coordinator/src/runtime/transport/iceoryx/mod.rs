//! The inter-process transport: iceoryx2 0.10 shared-memory services.
//!
//! Services of one run, every name under `surveil/<run id>/` so that two
//! runs on one machine never see each other:
//! - `tick/<k>`: world → agent `k`, one publisher, one subscriber;
//! - `cmd/<k>`: agent `k` → world, its peer updates and its commands,
//!   each sample tagged by its first byte (one service per agent, so the
//!   world can tell *which* agent died from its publisher count);
//! - `peer`: world → every agent: the peer updates of a step, relayed in
//!   one sample (a bundle) published before the next step's ticks;
//! - events `tick-ready` (world wakes all agents once per step) and
//!   `cmd-ready` (each agent wakes the world after its command). Peer
//!   updates need no event: see the lockstep argument in the module
//!   above.
//!
//! The world relays peer updates, as it does over zenoh, because iceoryx2
//! connects every publisher of a service to every subscriber, each pair
//! with shared memory of its own: agents publishing to one another would
//! make n² connections (10⁴ at 100 agents, set up during tick 0 and torn
//! down, slowly, at the end), where the relay makes 3n. The order stays
//! the lockstep's: an agent's update precedes its command on its `cmd`
//! service, so once the world has every `Command(t)` it holds every
//! `PeerUpdate(t)`, and it publishes them before any `Tick(t+1)`.
//!
//! Payloads are `[u8]` slices holding codec bytes, with a dynamic
//! (power-of-two) allocation so a large tick never fails to loan. Every
//! service is sized for the swarm and has safe overflow *off*: in
//! lockstep a reader never falls behind, and overwriting would silently
//! lose a message. A full queue can then only belong to a dead reader, so
//! publishers discard rather than block (`DiscardData`).
//!
//! Only [`IoxServices::create`] creates services (in the coordinator,
//! before any child starts): QoS is fixed by the creator, so children
//! only open. Ports are `!Send`: each endpoint is opened on the thread
//! that uses it.
//!
//! Every file of a run starts with its own prefix, `<prefix><run id>_`,
//! and the run id names the coordinator that owns it, so what a killed
//! run left is recognisable by name alone, at whatever moment it was
//! killed (see [`sweep`]).
//!
//! A signal can interrupt any blocking iceoryx2 call: a child stopped
//! (`SIGSTOP`) and continued, by a loaded machine, a debugger or a closed
//! laptop lid, gets `InterruptSignal` from the wait it was in, and opening
//! a service can report `Interrupt`. Neither is a failure: every such call
//! is retried, and only a missed deadline declares a UAV failed.

use super::{AgentLink, TransportError, WorldLink};
use iceoryx2::port::listener::{Listener, ListenerWaitError};
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::builder::event::{EventCreateError, EventOpenError};
use iceoryx2::service::builder::publish_subscribe::{
    PublishSubscribeCreateError, PublishSubscribeOpenError,
};
use iceoryx2::service::port_factory::event::PortFactory as EventFactory;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory as TopicFactory;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};
use surveil_world::messages::UavId;

type Svc = ipc::Service;
type Topic = TopicFactory<Svc, [u8], ()>;

/// Bytes first reserved per sample: a tick or peer update of a 5×5-cell
/// footprint is ~100 bytes; larger ones grow the segment by powers of two.
const INITIAL_SLICE: usize = 1024;

/// The file prefix used unless a run asks for another: distinct from
/// iceoryx2's default `iox2_`, so surveil's files are recognisable.
pub const DEFAULT_PREFIX: &str = "surveil_";

/// Identity and size of one run's services; passed to the children.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct IoxRun {
    /// Unique per run and naming its owner: the coordinator's pid and
    /// start time, and a process-wide counter (see [`cleanup::RunId`]).
    pub run_id: String,
    pub agents: usize,
    /// The prefix shared by the runs of one user or test; each run's
    /// files start with [`IoxRun::file_prefix`], which extends it.
    pub prefix: String,
}

fn iox<E: std::fmt::Debug>(op: impl Into<String>) -> impl FnOnce(E) -> TransportError {
    let op = op.into();
    move |e| TransportError::Iceoryx {
        op,
        detail: format!("{e:?}"),
    }
}

/// How often an interrupted iceoryx2 call is retried before the interrupt
/// is reported: each retry is immediate, and a signal storm is the only
/// thing that can exhaust 100, so this is only a bound, never a limit.
const INTERRUPT_RETRIES: usize = 100;

/// Runs `f` again while it fails with an interrupt (see the module docs).
fn retry_interrupted<T, E>(
    is_interrupt: impl Fn(&E) -> bool,
    mut f: impl FnMut() -> Result<T, E>,
) -> Result<T, E> {
    let mut tries = 0;
    loop {
        match f() {
            Err(e) if is_interrupt(&e) && tries < INTERRUPT_RETRIES => tries += 1,
            r => return r,
        }
    }
}

/// Keeps iceoryx2 quiet unless `IOX2_LOG_LEVEL` asks otherwise (it warns
/// "No config file was loaded" at every start, and we load none on
/// purpose: the config is built in code).
pub fn quiet_logs() {
    set_log_level_from_env_or(LogLevel::Error);
}

impl IoxRun {
    pub fn new(agents: usize, prefix: &str) -> Self {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        Self {
            run_id: cleanup::RunId::mine(n).to_string(),
            agents,
            prefix: prefix.to_string(),
        }
    }

    /// The iceoryx2 `global.prefix` of every file this run creates.
    pub fn file_prefix(&self) -> String {
        cleanup::file_prefix(&self.prefix, &self.run_id)
    }

    /// The iceoryx2 config of this run: defaults plus its file prefix.
    pub fn config(&self) -> Result<Config, TransportError> {
        config_for(&self.file_prefix())
    }

    fn name(&self, what: &str) -> Result<ServiceName, TransportError> {
        let s = format!("surveil/{}/{what}", self.run_id);
        ServiceName::new(&s).map_err(iox(format!("service name {s}")))
    }

    /// A node of this run; `role` names it (`coordinator`, `world`,
    /// `agent-3`, ...).
    ///
    /// Only the coordinator cleans dead nodes implicitly (on creating,
    /// opening and dropping): concurrent cleaners of one dead node were
    /// seen to leave it half removed, its details gone and the rest
    /// unreachable. The world still cleans a crashed agent explicitly
    /// (see `IoxWorld::agent_gone`), the coordinator everything at the
    /// end of a run ([`IoxServices::remove`]); dead runs go whole
    /// ([`sweep`]). The run's own prefix keeps every cleaner inside its
    /// run.
    pub fn node(&self, role: &str) -> Result<Node<Svc>, TransportError> {
        let mut cfg = self.config()?;
        if role != "coordinator" {
            cfg.global.node.cleanup_dead_nodes_on_creation = false;
            cfg.global.node.cleanup_dead_nodes_on_destruction = false;
            cfg.global.service.cleanup_dead_nodes_on_open = false;
        }
        node_with(&cfg, &format!("surveil-{}-{role}", self.run_id))
    }
}

/// The iceoryx2 config for a file prefix.
pub fn config_for(prefix: &str) -> Result<Config, TransportError> {
    let mut cfg = Config::default();
    cfg.global.prefix =
        FileName::new(prefix.as_bytes()).map_err(iox(format!("file prefix {prefix:?}")))?;
    Ok(cfg)
}

fn node_with(cfg: &Config, name: &str) -> Result<Node<Svc>, TransportError> {
    let name = NodeName::new(name).map_err(iox("node name"))?;
    NodeBuilder::new()
        .name(&name)
        .config(cfg)
        // The coordinator owns signals; iceoryx2 must not swallow SIGTERM.
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<Svc>()
        .map_err(iox("create node"))
}

/// How long a cleanup waits for another cleaner of the same dead node
/// (another thread of this process) to finish.
const CLEANUP_WAIT: Duration = Duration::from_secs(5);

/// The coordinator's ownership of a run's services: they live until
/// this is dropped (and every child has let go of them).
pub struct IoxServices {
    _topics: Vec<Topic>,
    _events: Vec<EventFactory<Svc>>,
    node: Node<Svc>,
}

impl IoxServices {
    /// Creates every service of the run, sized for its swarm, after
    /// removing what dead runs of the same prefix left (see [`sweep`]).
    pub fn create(run: &IoxRun) -> Result<Self, TransportError> {
        cleanup::sweep_dead_runs(&run.prefix);
        let node = run.node("coordinator")?;
        let n = run.agents;
        let mut topics = vec![];
        for k in 0..n {
            // One outstanding message in lockstep; 4 leaves slack for a
            // late reader without ever overflowing.
            topics.push(create_topic(
                &node,
                run.name(&format!("tick/{k}"))?,
                1,
                1,
                4,
            )?);
            // A peer update and a command a step.
            topics.push(create_topic(
                &node,
                run.name(&format!("cmd/{k}"))?,
                1,
                1,
                8,
            )?);
        }
        // One bundle a step, read at the next tick; 4 is slack.
        topics.push(create_topic(&node, run.name("peer")?, 1, n, 4)?);
        let events = vec![
            create_event(&node, run.name("tick-ready")?, 1, n)?,
            create_event(&node, run.name("cmd-ready")?, n, 1)?,
        ];
        Ok(Self {
            _topics: topics,
            _events: events,
            node,
        })
    }

    /// Ends the run's services once every child is gone (reaped): cleans
    /// what killed children left, lets go of the services, then removes
    /// every file still carrying the run's prefix (iceoryx2 keeps a node
    /// counter per prefix for good, and a child killed while creating a
    /// port leaves files its cleanup skips). Returns how many were removed.
    pub fn remove(self, run: &IoxRun) -> usize {
        self.node.blocking_cleanup_dead_nodes(CLEANUP_WAIT);
        drop(self);
        cleanup::remove_run_files(&run.prefix, &run.run_id)
    }
}

fn create_topic(
    node: &Node<Svc>,
    name: ServiceName,
    publishers: usize,
    subscribers: usize,
    buffer: usize,
) -> Result<Topic, TransportError> {
    let create = || {
        node.service_builder(&name)
            .publish_subscribe::<[u8]>()
            .max_publishers(publishers)
            .max_subscribers(subscribers)
            // The coordinator, the world and every agent may hold it.
            .max_nodes(publishers + subscribers + 2)
            .subscriber_max_buffer_size(buffer)
            .subscriber_max_borrowed_samples(1)
            .history_size(0)
            .enable_safe_overflow(false)
            .create()
    };
    retry_interrupted(|e| *e == PublishSubscribeCreateError::Interrupt, create)
        .map_err(iox(format!("create {name}")))
}

fn create_event(
    node: &Node<Svc>,
    name: ServiceName,
    notifiers: usize,
    listeners: usize,
) -> Result<EventFactory<Svc>, TransportError> {
    let create = || {
        node.service_builder(&name)
            .event()
            .max_notifiers(notifiers)
            .max_listeners(listeners)
            .max_nodes(notifiers + listeners + 2)
            .create()
    };
    retry_interrupted(|e| *e == EventCreateError::Interrupt, create)
        .map_err(iox(format!("create {name}")))
}

fn open_topic(node: &Node<Svc>, name: ServiceName) -> Result<Topic, TransportError> {
    let open = || {
        node.service_builder(&name)
            .publish_subscribe::<[u8]>()
            .open()
    };
    retry_interrupted(|e| *e == PublishSubscribeOpenError::Interrupt, open)
        .map_err(iox(format!("open {name}")))
}

fn open_event(node: &Node<Svc>, name: ServiceName) -> Result<EventFactory<Svc>, TransportError> {
    let open = || node.service_builder(&name).event().open();
    retry_interrupted(|e| *e == EventOpenError::Interrupt, open)
        .map_err(iox(format!("open {name}")))
}

fn publisher(t: &Topic) -> Result<Publisher<Svc, [u8], ()>, TransportError> {
    t.publisher_builder()
        .initial_max_slice_len(INITIAL_SLICE)
        .allocation_strategy(AllocationStrategy::PowerOfTwo)
        .backpressure_strategy(BackpressureStrategy::DiscardData)
        .create()
        .map_err(iox("create publisher"))
}

fn subscriber(t: &Topic) -> Result<Subscriber<Svc, [u8], ()>, TransportError> {
    t.subscriber_builder()
        .create()
        .map_err(iox("create subscriber"))
}

/// First byte of a `cmd/<k>` sample: a peer update, to be relayed.
const PEER: u8 = 1;
/// First byte of a `cmd/<k>` sample: a command, for the world.
const COMMAND: u8 = 2;

/// Appends `msg` to a bundle of peer updates: its length (4 bytes, little
/// endian), then its bytes.
fn bundle_push(bundle: &mut Vec<u8>, msg: &[u8]) {
    let len = u32::try_from(msg.len()).expect("a peer update under 4 GB");
    bundle.extend_from_slice(&len.to_le_bytes());
    bundle.extend_from_slice(msg);
}

/// The messages of a bundle made by [`bundle_push`]; `None` if it is cut.
fn bundle_split(mut bundle: &[u8], out: &mut Vec<Vec<u8>>) -> Option<()> {
    while !bundle.is_empty() {
        let (len, rest) = bundle.split_first_chunk::<4>()?;
        let len = u32::from_le_bytes(*len) as usize;
        let msg = rest.get(..len)?;
        out.push(msg.to_vec());
        bundle = &rest[len..];
    }
    Some(())
}

/// Sends `tag` followed by `msg` as one sample, written straight into
/// the loaned memory.
fn send_tagged(p: &Publisher<Svc, [u8], ()>, tag: u8, msg: &[u8]) -> Result<(), TransportError> {
    let sample = p.loan_slice_uninit(msg.len() + 1).map_err(iox("loan"))?;
    let byte = |i: usize| if i == 0 { tag } else { msg[i - 1] };
    sample.write_from_fn(byte).send().map_err(iox("send"))?;
    Ok(())
}

fn send(p: &Publisher<Svc, [u8], ()>, msg: &[u8]) -> Result<(), TransportError> {
    let sample = p.loan_slice_uninit(msg.len()).map_err(iox("loan"))?;
    sample.write_from_slice(msg).send().map_err(iox("send"))?;
    Ok(())
}

/// Waits for a wake-up on `l` until `until` at the latest. Returns early,
/// with no error, when a signal interrupts the wait: every caller loops
/// and checks its messages and its deadline again, so an interrupted wait
/// is a spurious wake-up, not a failure (see the module docs).
fn wait(l: &Listener<Svc>, until: Instant) -> Result<(), TransportError> {
    let left = until.saturating_duration_since(Instant::now());
    if !left.is_zero() {
        match l.timed_wait(|_| {}, left) {
            Ok(_) | Err(ListenerWaitError::InterruptSignal) => {}
            Err(e) => return Err(iox("wait")(e)),
        }
    }
    Ok(())
}

mod ends;
pub use ends::{IoxAgent, IoxWorld};
pub mod cleanup;

#[cfg(test)]
mod bundle_tests {
    use super::{bundle_push, bundle_split};

    #[test]
    fn a_bundle_gives_back_its_messages_in_order_and_a_cut_one_fails() {
        let msgs: Vec<Vec<u8>> = vec![vec![1, 2, 3], vec![], vec![9; 300]];
        let mut bundle = vec![];
        for m in &msgs {
            bundle_push(&mut bundle, m);
        }
        let mut out = vec![];
        assert_eq!(bundle_split(&bundle, &mut out), Some(()));
        assert_eq!(out, msgs);
        for cut in [1, 4, 6, bundle.len() - 1] {
            let mut out = vec![];
            assert_eq!(bundle_split(&bundle[..cut], &mut out), None, "cut at {cut}");
        }
    }
}
