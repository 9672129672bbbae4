//! The admission rules of a world, and an agent's own version check.

use super::*;
use crate::runtime::zenoh::transport::support::zenoh_support::{connected, listening};

fn join(protocol: u32, uav: UavId, expect: Option<&str>, after: Option<u64>) -> Vec<u8> {
    let mut v = serde_json::to_value(Join {
        protocol: PROTOCOL,
        uav,
        expect: expect.map(str::to_string),
        after,
        pid: 1,
    })
    .unwrap();
    v["protocol"] = protocol.into();
    serde_json::to_vec(&v).unwrap()
}

fn open_trial(trial: u64) -> Mutex<Admission> {
    Mutex::new(Admission {
        opened: trial,
        open: Some(Open {
            run: ZenohRun {
                run_id: "r".into(),
                trial,
                agents: 3,
            },
            offer: b"the offer".to_vec(),
            presence: Arc::new((0..3).map(|_| AtomicU8::new(0)).collect()),
            pids: vec![None; 3],
        }),
        done: false,
    })
}

fn admitted(a: &Mutex<Admission>, req: &[u8]) -> Result<Vec<u8>, String> {
    admit(a, "abc", 3, Some(std::borrow::Cow::Borrowed(req)))
}

fn offer_of(answer: Result<Vec<u8>, String>) -> Offer {
    serde_json::from_slice::<OfferMsg>(&answer.unwrap())
        .unwrap()
        .offer
}

#[test]
fn another_protocol_version_is_refused_naming_both() {
    let a = open_trial(1);
    let err = admitted(&a, &join(PROTOCOL + 1, 0, None, None)).unwrap_err();
    assert!(err.contains(&format!("version {}", PROTOCOL + 1)), "{err}");
    assert!(err.contains(&format!("this world {PROTOCOL}")), "{err}");
    assert!(!err.contains('\n'));
}

#[test]
fn another_scenario_hash_or_an_unknown_uav_is_refused() {
    let a = open_trial(1);
    let err = admitted(&a, &join(PROTOCOL, 0, Some("abd"), None)).unwrap_err();
    assert!(
        err.contains("hash abc") && err.contains("expects abd"),
        "{err}"
    );
    let err = admitted(&a, &join(PROTOCOL, 3, None, None)).unwrap_err();
    assert!(err.contains("no uav 3"), "{err}");
    assert_eq!(
        admitted(&a, &join(PROTOCOL, 2, Some("abc"), None)).unwrap(),
        b"the offer"
    );
}

#[test]
fn an_agent_waits_for_the_next_trial_and_hears_done_at_the_end() {
    let a = open_trial(4);
    assert!(matches!(
        offer_of(admitted(&a, &join(PROTOCOL, 0, None, Some(4)))),
        Offer::Wait
    ));
    assert_eq!(
        admitted(&a, &join(PROTOCOL, 0, None, Some(3))).unwrap(),
        b"the offer"
    );
    a.lock().unwrap().open = None;
    assert!(matches!(
        offer_of(admitted(&a, &join(PROTOCOL, 0, None, None))),
        Offer::Wait
    ));
    a.lock().unwrap().done = true;
    assert!(matches!(
        offer_of(admitted(&a, &join(PROTOCOL, 0, None, None))),
        Offer::Done
    ));
}

#[test]
fn a_uav_whose_token_is_alive_is_taken() {
    let a = open_trial(1);
    if let Some(o) = &a.lock().unwrap().open {
        o.presence[1].store(1, std::sync::atomic::Ordering::Release);
    }
    let err = admitted(&a, &join(PROTOCOL, 1, None, None)).unwrap_err();
    assert!(err.contains("uav 1 already joined"), "{err}");
}

/// The agent checks the version too, before reading anything else: a
/// world of another version may have changed the offer's shape.
#[test]
fn an_agent_refuses_a_world_of_another_protocol() {
    let (world, endpoint) = listening();
    let _q = world
        .declare_queryable("surveil/old/join")
        .callback(|q: Query| {
            let old = format!(
                r#"{{"protocol":{},"offer":"something else"}}"#,
                PROTOCOL + 1
            );
            let _ = q.reply(q.key_expr().clone(), old).wait();
        })
        .wait()
        .unwrap();
    let agent = connected(&endpoint);
    let req: Join = serde_json::from_slice(&join(PROTOCOL, 0, None, None)).unwrap();
    let err = super::super::join::ask(&agent, &req, &endpoint).unwrap_err();
    let refused = err
        .downcast_ref::<super::super::JoinRefused>()
        .expect("a refusal");
    assert!(
        refused
            .reason
            .contains(&format!("protocol version {}", PROTOCOL + 1)),
        "{refused}"
    );
}
