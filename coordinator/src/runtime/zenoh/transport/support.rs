//! Test support for the zenoh transport: sessions on free loopback ports,
//! and the zenoh backend of the transport conformance tests
//! (`crate::runtime::transport::tests`), which run it like every other.

use crate::runtime::transport::tests::{AgentMaker, Backend, Made};
use surveil_world::messages::UavId;

/// A world session listening on a free loopback port, agents connecting
/// to it, every endpoint on a session of its own as on separate hosts.
pub(crate) struct Zenoh;
impl Backend for Zenoh {
    type W = crate::runtime::zenoh::transport::ZenohWorld;
    type A = crate::runtime::zenoh::transport::ZenohAgent;
    fn make(n: usize) -> Made<Self::W, Self::A> {
        let (session, endpoint) = zenoh_support::listening();
        let run = crate::runtime::zenoh::transport::ZenohRun {
            run_id: crate::runtime::zenoh::transport::run_id(),
            trial: 0,
            agents: n,
        };
        let world = crate::runtime::zenoh::transport::ZenohWorld::open(&session, &run, None)
            .expect("world end");
        let makers = (0..n)
            .map(|k| {
                let (run, endpoint) = (run.clone(), endpoint.clone());
                Box::new(move || {
                    let s = zenoh_support::connected(&endpoint);
                    crate::runtime::zenoh::transport::ZenohAgent::open(&s, &run, k as UavId)
                        .expect("agent end")
                }) as AgentMaker<Self::A>
            })
            .collect();
        (world, makers, Box::new(session))
    }
}

pub(crate) mod zenoh_support {
    use std::time::Duration;

    /// A session listening on `tcp/127.0.0.1:<free port>`, and that endpoint.
    pub fn listening() -> (zenoh::Session, String) {
        let mut last = None;
        for _ in 0..5 {
            let port = std::net::TcpListener::bind("127.0.0.1:0")
                .and_then(|l| l.local_addr())
                .expect("a free port")
                .port();
            let endpoint = format!("tcp/127.0.0.1:{port}");
            match crate::runtime::zenoh::transport::open(
                std::slice::from_ref(&endpoint),
                &[],
                Duration::ZERO,
            ) {
                Ok(s) => return (s, endpoint),
                Err(e) => last = Some(e),
            }
        }
        panic!("cannot listen on a free port: {}", last.expect("tried"));
    }

    pub fn connected(endpoint: &str) -> zenoh::Session {
        crate::runtime::zenoh::transport::open(
            &[],
            &[endpoint.to_string()],
            Duration::from_secs(10),
        )
        .expect("connects")
    }
}

crate::runtime::transport::tests::conformance!(conformance, Zenoh);
