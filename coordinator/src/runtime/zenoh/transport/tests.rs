//! What only the zenoh transport promises, beyond the conformance tests:
//! runs sharing one network (here: one world session every agent connects
//! to) never see each other's messages, because every key carries the run
//! id.

use super::{ZenohAgent, ZenohRun, ZenohWorld, run_id};
use crate::runtime::transport::{AgentLink, TransportError, WorldLink};
use crate::runtime::zenoh::transport::support::zenoh_support::{connected, listening};
use std::collections::BTreeSet;
use std::time::{Duration, Instant};
use surveil_world::messages::UavId;

const BOUND: Duration = Duration::from_secs(10);

/// Agent `k` of run `tag`: answers each tick with `[tag, k, tick...]` and
/// tells its peers `[tag]`; fails on anything of another run.
fn agent(endpoint: &str, run: &ZenohRun, k: UavId, tag: u8) {
    let s = connected(endpoint);
    let mut a = ZenohAgent::open(&s, run, k).unwrap();
    let (mut rounds, mut heard) = (0, 0);
    loop {
        let tick = match a.recv_tick(Instant::now() + BOUND) {
            Err(TransportError::Closed) => break,
            other => other.unwrap().expect("a tick within the bound"),
        };
        assert_eq!(
            tick[0], tag,
            "agent {k} of run {tag} got a tick of run {}",
            tick[0]
        );
        let mut peers = vec![];
        a.drain_peers(&mut peers).unwrap();
        for p in &peers {
            assert_eq!(p[0], tag, "agent {k} of run {tag} heard run {}", p[0]);
        }
        // By tick r the peer's r updates are all here (its update of
        // tick r too, if it answered first).
        heard += peers.len();
        assert!(
            heard >= rounds,
            "agent {k} of run {tag}: {heard} updates by tick {rounds}"
        );
        a.broadcast(&[tag]).unwrap();
        let mut cmd = vec![tag, k as u8];
        cmd.extend_from_slice(&tick);
        a.send_command(&cmd).unwrap();
        rounds += 1;
    }
    assert_eq!(rounds, 3);
}

/// World of run `tag`: three rounds, each expecting exactly its own two
/// agents' commands and nothing else within a short grace.
fn world(w: &mut ZenohWorld, tag: u8) {
    w.wait_ready(BOUND).unwrap();
    for round in 0..3u8 {
        for k in 0..2 {
            w.send_tick(k, &[tag, round]).unwrap();
        }
        w.wake_agents().unwrap();
        let until = Instant::now() + BOUND;
        let mut got = BTreeSet::new();
        while got.len() < 2 {
            let c = w
                .recv_command(until)
                .unwrap()
                .expect("commands within the bound");
            assert_eq!(c[0], tag, "world {tag} got a command of run {}", c[0]);
            got.insert(c);
        }
        let want: BTreeSet<Vec<u8>> = (0..2u8).map(|k| vec![tag, k, tag, round]).collect();
        assert_eq!(got, want);
    }
    let grace = Instant::now() + Duration::from_millis(200);
    assert_eq!(w.recv_command(grace).unwrap(), None, "a stray command");
}

#[test]
fn two_runs_on_one_network_never_see_each_other() {
    let (session, endpoint) = listening();
    let runs: Vec<ZenohRun> = (0..2)
        .map(|_| ZenohRun {
            run_id: run_id(),
            trial: 0,
            agents: 2,
        })
        .collect();
    std::thread::scope(|s| {
        for (tag, run) in runs.iter().enumerate() {
            for k in 0..2 {
                let endpoint = &endpoint;
                s.spawn(move || agent(endpoint, run, k, tag as u8));
            }
        }
        let worlds: Vec<_> = runs
            .iter()
            .enumerate()
            .map(|(tag, run)| {
                let session = &session;
                s.spawn(move || {
                    let mut w = ZenohWorld::open(session, run, None).unwrap();
                    world(&mut w, tag as u8);
                })
            })
            .collect();
        for w in worlds {
            w.join().unwrap();
        }
    });
}

/// A killed agent (here: one told to stop, as a world does for agents on
/// other hosts) is gone for the world; the others are not.
#[test]
fn an_agent_told_to_stop_stops_and_is_gone() {
    let (session, endpoint) = listening();
    let run = ZenohRun {
        run_id: run_id(),
        trial: 0,
        agents: 2,
    };
    let mut w = ZenohWorld::open(&session, &run, None).unwrap();
    std::thread::scope(|s| {
        for k in 0..2 {
            let (endpoint, run) = (&endpoint, &run);
            s.spawn(move || {
                let s = connected(endpoint);
                let mut a = ZenohAgent::open(&s, run, k).unwrap();
                let mut ticks = 0;
                while let Ok(t) = a.recv_tick(Instant::now() + BOUND) {
                    t.expect("a tick within the bound");
                    ticks += 1;
                }
                assert_eq!(ticks, if k == 1 { 0 } else { 1 }, "agent {k}");
            });
        }
        w.wait_ready(BOUND).unwrap();
        w.crash(1).unwrap();
        w.send_tick(0, &[0]).unwrap();
        w.wake_agents().unwrap();
        let until = Instant::now() + BOUND;
        while !w.agent_gone(1) {
            assert!(Instant::now() < until, "agent 1 never seen gone");
            std::thread::sleep(Duration::from_millis(2));
        }
        assert!(!w.agent_gone(0));
        drop(w);
    });
}
