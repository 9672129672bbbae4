//! Transport conformance tests: written once, generic over the backend,
//! instantiated for every backend at the bottom. Agents run on threads
//! (each opening its own endpoint there, as iceoryx2 ports are `!Send`);
//! the world runs on the test thread. Every wait is bounded.

use super::channel::{self, ChannelAgent, ChannelWorld};
use super::iceoryx::{IoxAgent, IoxRun, IoxServices, IoxWorld};
use super::{AgentLink, TransportError, WorldLink};
use std::collections::BTreeSet;
use std::sync::Mutex;
use std::time::{Duration, Instant};
use surveil_world::messages::UavId;

/// Generous bound for anything that should happen at once.
const BOUND: Duration = Duration::from_secs(10);

pub(crate) type AgentMaker<A> = Box<dyn FnOnce() -> A + Send>;

/// The world's end, one opener per agent, and whatever must outlive both.
pub(crate) type Made<W, A> = (W, Vec<AgentMaker<A>>, Box<dyn std::any::Any>);

/// A backend under test: the world's end plus one opener per agent.
pub(crate) trait Backend {
    type W: WorldLink;
    type A: AgentLink;
    fn make(n: usize) -> Made<Self::W, Self::A>;
}

struct Channels;
impl Backend for Channels {
    type W = ChannelWorld;
    type A = ChannelAgent;
    fn make(
        n: usize,
    ) -> (
        ChannelWorld,
        Vec<AgentMaker<ChannelAgent>>,
        Box<dyn std::any::Any>,
    ) {
        let (w, agents) = channel::link(n);
        let makers = agents
            .into_iter()
            .map(|a| Box::new(move || a) as AgentMaker<ChannelAgent>)
            .collect();
        (w, makers, Box::new(()))
    }
}

struct Iceoryx;
impl Backend for Iceoryx {
    type W = IoxWorld;
    type A = IoxAgent;
    fn make(n: usize) -> Made<IoxWorld, IoxAgent> {
        iceoryx_make(IoxRun::new(n, "surveil_conf_"))
    }
}

/// The world's end and agent openers of the iceoryx2 run `run`.
fn iceoryx_make(run: IoxRun) -> Made<IoxWorld, IoxAgent> {
    super::iceoryx::quiet_logs();
    let n = run.agents;
    let services = IoxServices::create(&run).expect("services");
    let world = IoxWorld::open(&run, vec![None; n]).expect("world end");
    let makers = (0..n)
        .map(|k| {
            let run = run.clone();
            Box::new(move || IoxAgent::open(&run, k as UavId).expect("agent end"))
                as AgentMaker<IoxAgent>
        })
        .collect();
    (world, makers, Box::new(RunFiles(Some(services), run)))
}

/// A conformance run's services, and once they are gone every file the
/// run left under its prefix (iceoryx2's node counter stays after the
/// last node; a processes-mode run removes it the same way).
struct RunFiles(Option<IoxServices>, IoxRun);

impl Drop for RunFiles {
    fn drop(&mut self) {
        drop(self.0.take());
        super::iceoryx::cleanup::remove_run_files(&self.1.prefix, &self.1.run_id);
    }
}

/// Runs `agent(uav, link)` on one thread per agent and `world(link)` here.
fn run<B: Backend>(
    n: usize,
    agent: impl Fn(UavId, &mut B::A) + Sync,
    world: impl FnOnce(&mut B::W),
) {
    run_made(B::make(n), agent, world);
}

/// [`run`] with endpoints already made.
fn run_made<W: WorldLink, A: AgentLink>(
    made: Made<W, A>,
    agent: impl Fn(UavId, &mut A) + Sync,
    world: impl FnOnce(&mut W),
) {
    let (mut w, makers, _keep) = made;
    std::thread::scope(|s| {
        let agent = &agent;
        let handles: Vec<_> = makers
            .into_iter()
            .enumerate()
            .map(|(k, make)| {
                s.spawn(move || {
                    let mut link = make();
                    agent(k as UavId, &mut link);
                })
            })
            .collect();
        w.wait_ready(BOUND).expect("all endpoints connect");
        world(&mut w);
        drop(w);
        for h in handles {
            h.join().expect("agent thread");
        }
    });
}

/// Stays until the world closes the link (bounded): with iceoryx2, what
/// an endpoint sent may be lost once it is dropped.
fn linger<A: AgentLink>(a: &mut A) {
    let until = Instant::now() + BOUND;
    loop {
        match a.recv_tick(until) {
            Err(TransportError::Closed) => return,
            Ok(None) => panic!("world did not close within the bound"),
            other => {
                other.unwrap();
            }
        }
    }
}

fn recv_tick<A: AgentLink>(a: &mut A) -> Vec<u8> {
    a.recv_tick(Instant::now() + BOUND)
        .expect("recv")
        .expect("a tick within the bound")
}

/// Collects `n` commands (bounded) as a set.
/// The world's side of two lockstep steps: a tick to each of the `n`
/// agents, the wake-up, then every agent's command.
fn two_steps<W: WorldLink>(w: &mut W, n: usize) {
    for round in 0..2 {
        for k in 0..n as UavId {
            w.send_tick(k, &[round]).unwrap();
        }
        w.wake_agents().unwrap();
        assert_eq!(commands(w, n).len(), n);
    }
}

fn commands<W: WorldLink>(w: &mut W, n: usize) -> BTreeSet<Vec<u8>> {
    let until = Instant::now() + BOUND;
    let mut got = BTreeSet::new();
    while got.len() < n {
        match w.recv_command(until).expect("recv") {
            Some(m) => {
                got.insert(m);
            }
            None => panic!("only {} of {n} commands arrived", got.len()),
        }
    }
    got
}

pub(crate) fn tick_reaches_its_agent_and_command_returns<B: Backend>() {
    let n = 3;
    run::<B>(
        n,
        |k, a| {
            let tick = recv_tick(a);
            assert_eq!(tick, vec![k as u8, 7], "agent {k} got another's tick");
            a.send_command(&[100 + k as u8]).unwrap();
            linger(a);
        },
        |w| {
            for k in 0..n as UavId {
                w.send_tick(k, &[k as u8, 7]).unwrap();
            }
            w.wake_agents().unwrap();
            let want: BTreeSet<Vec<u8>> = (0..n as u8).map(|k| vec![100 + k]).collect();
            assert_eq!(commands(w, n), want);
        },
    );
}

/// The lockstep argument: updates sent before a command are all there
/// when the next tick arrives.
pub(crate) fn peer_updates_precede_the_next_tick<B: Backend>() {
    let n = 4;
    let seen = Mutex::new(vec![]);
    run::<B>(
        n,
        |k, a| {
            recv_tick(a);
            a.broadcast(&[k as u8; 3]).unwrap();
            a.send_command(&[k as u8]).unwrap();
            recv_tick(a);
            let mut got = vec![];
            a.drain_peers(&mut got).unwrap();
            let others: BTreeSet<u8> = got.iter().map(|m| m[0]).filter(|&j| j != k as u8).collect();
            seen.lock().unwrap().push((k, others));
            a.send_command(&[k as u8]).unwrap();
            linger(a);
        },
        |w| two_steps(w, n),
    );
    let seen = seen.into_inner().unwrap();
    assert_eq!(seen.len(), n);
    for (k, others) in seen {
        let want: BTreeSet<u8> = (0..n as u8).filter(|&j| j != k as u8).collect();
        assert_eq!(others, want, "agent {k} missed peer updates");
    }
}

pub(crate) fn receive_returns_none_at_the_deadline<B: Backend>() {
    // The test orders the two ends (not thread start): the agent answers
    // once the world's wait ended empty, leaves once it read the answer.
    let step = Step::default();
    run::<B>(
        1,
        |_, a| {
            let until = Instant::now() + Duration::from_millis(30);
            assert_eq!(a.recv_tick(until).unwrap(), None);
            assert!(Instant::now() >= until);
            step.wait_for(1);
            a.send_command(&[1]).unwrap();
            step.wait_for(2); // no tick, so stay until the command was read
        },
        |w| {
            let until = Instant::now() + Duration::from_millis(10);
            assert_eq!(w.recv_command(until).unwrap(), None);
            assert!(Instant::now() >= until);
            step.reach(1);
            assert_eq!(commands(w, 1).len(), 1);
            step.reach(2);
        },
    );
}

/// A step counter one end raises and the other waits for (bounded).
#[derive(Default)]
struct Step {
    at: Mutex<u8>,
    moved: std::sync::Condvar,
}

impl Step {
    fn reach(&self, step: u8) {
        *self.at.lock().unwrap() = step;
        self.moved.notify_all();
    }

    fn wait_for(&self, step: u8) {
        let at = self.at.lock().unwrap();
        let (_at, t) = self
            .moved
            .wait_timeout_while(at, BOUND, |at| *at < step)
            .unwrap();
        assert!(!t.timed_out(), "step {step} not reached");
    }
}

pub(crate) fn an_agent_that_leaves_is_gone_and_others_are_not<B: Backend>() {
    run::<B>(
        2,
        |k, a| {
            recv_tick(a);
            a.send_command(&[k as u8]).unwrap();
            if k == 0 {
                linger(a);
            } else {
                // Agent 1 leaves (drops its endpoint) on its second tick.
                recv_tick(a);
            }
        },
        |w| {
            for k in 0..2 {
                w.send_tick(k, &[0]).unwrap();
            }
            w.wake_agents().unwrap();
            commands(w, 2);
            w.send_tick(1, &[1]).unwrap();
            w.wake_agents().unwrap();
            let until = Instant::now() + BOUND;
            while !w.agent_gone(1) {
                assert!(Instant::now() < until, "agent 1 never seen gone");
                std::thread::sleep(Duration::from_millis(2));
            }
            assert!(!w.agent_gone(0));
        },
    );
}

pub(crate) fn large_messages_pass_whole<B: Backend>() {
    let big: Vec<u8> = (0..200_000u32).map(|i| (i % 251) as u8).collect();
    run::<B>(
        2,
        |k, a| {
            let mut t = recv_tick(a);
            t.push(k as u8);
            a.send_command(&t).unwrap();
            linger(a);
        },
        |w| {
            for k in 0..2 {
                w.send_tick(k, &big).unwrap();
            }
            w.wake_agents().unwrap();
            let want: BTreeSet<Vec<u8>> = (0..2u8)
                .map(|k| big.iter().copied().chain([k]).collect())
                .collect();
            assert!(
                commands(w, 2) == want,
                "a large message was cut or mixed up"
            );
        },
    );
}

macro_rules! conformance {
    ($modname:ident, $backend:ty) => {
        mod $modname {
            use super::*;
            #[test]
            fn tick_reaches_its_agent_and_command_returns() {
                crate::runtime::transport::tests::tick_reaches_its_agent_and_command_returns::<
                    $backend,
                >();
            }
            #[test]
            fn peer_updates_precede_the_next_tick() {
                crate::runtime::transport::tests::peer_updates_precede_the_next_tick::<$backend>();
            }
            #[test]
            fn receive_returns_none_at_the_deadline() {
                crate::runtime::transport::tests::receive_returns_none_at_the_deadline::<$backend>(
                );
            }
            #[test]
            fn an_agent_that_leaves_is_gone_and_others_are_not() {
                crate::runtime::transport::tests::an_agent_that_leaves_is_gone_and_others_are_not::<
                    $backend,
                >();
            }
            #[test]
            fn large_messages_pass_whole() {
                crate::runtime::transport::tests::large_messages_pass_whole::<$backend>();
            }
        }
    };
}

/// iceoryx2 connects every publisher of a service to every subscriber,
/// each pair with a shared-memory file of its own: a run has one such
/// connection per tick, command and relayed-peer port pair, 3 a UAV.
/// Agents publishing to one another would add a connection per pair of
/// agents (n², 10⁴ at 100 UAVs), which made 100-process runs unusable.
#[test]
fn an_iceoryx_run_makes_three_connections_a_uav_not_one_a_pair() {
    let n = 12;
    let run = IoxRun::new(n, "surveil_conf_");
    let mine = run.file_prefix();
    let connections = || {
        std::fs::read_dir("/dev/shm")
            .expect("the shared-memory folder")
            .flatten()
            .filter(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                name.starts_with(&mine) && name.ends_with(".connection")
            })
            .count()
    };
    let mut counted = None;
    run_made(
        iceoryx_make(run.clone()),
        |k, a| {
            for _ in 0..2 {
                recv_tick(a);
                a.drain_peers(&mut vec![]).unwrap();
                a.broadcast(&[k as u8]).unwrap();
                a.send_command(&[k as u8]).unwrap();
            }
            linger(a);
        },
        |w| {
            // Two steps: every port has sent once (the relay in the second).
            two_steps(w, n);
            counted = Some(connections());
        },
    );
    assert_eq!(counted, Some(3 * n), "connections of {n} UAVs");
}

// For the zenoh backend (runtime/zenoh/transport/support.rs), when built.
#[allow(unused_imports)]
pub(crate) use conformance;

conformance!(channels, Channels);
conformance!(iceoryx, Iceoryx);
