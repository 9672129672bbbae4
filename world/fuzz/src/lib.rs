//! The checks the world's fuzz targets run, apart from libFuzzer so that
//! the world's tests replay the corpus and every crash found with the
//! very same code (they include this file by path).
//!
//! - [`decode_any`]: bytes from another process or host, decoded as each
//!   message type that crosses a transport;
//! - [`referee_answers`]: whatever decodes as an [`Answer`] closing the
//!   ticks of a small world, as the world process does with what agents
//!   send it.

use serde::Serialize;
use serde::de::DeserializeOwned;
use surveil_world::failure::{FailureKind, FailurePlan, FailureSpec, Referee};
use surveil_world::messages::codec::{DecodeError, decode, encode, encoded_len};
use surveil_world::messages::{Answer, PeerUpdate, TickMsg};
use surveil_world::motion::MotionSpec;
use surveil_world::{AgeMap, Grid, Point, Pose, World, WorldConfig};

/// The message types a transport carries, chosen by an input's first
/// byte (modulo their number); the rest of the input is the message.
pub const KINDS: [&str; 3] = ["tick", "answer", "peer-update"];

/// Decodes `data[1..]` as the message type `data[0]` chooses. Bytes that
/// decode must re-encode to no more bytes than they were, decode again to
/// the same encoding (`encode ∘ decode` is stable), have the length
/// [`encoded_len`] says, and be refused with one byte more.
pub fn decode_any(data: &[u8]) {
    let Some((&kind, bytes)) = data.split_first() else {
        return;
    };
    match kind as usize % KINDS.len() {
        0 => round_trip::<TickMsg>(bytes),
        1 => round_trip::<Answer>(bytes),
        _ => round_trip::<PeerUpdate>(bytes),
    }
}

fn round_trip<T: Serialize + DeserializeOwned>(bytes: &[u8]) {
    let Ok(msg) = decode::<T>(bytes) else {
        return;
    };
    let again = encode(&msg);
    assert_eq!(encoded_len(&msg), again.len(), "encoded_len disagrees");
    assert!(again.len() <= bytes.len(), "re-encoded longer than read");
    let back: T = decode(&again).expect("a message's own encoding decodes");
    assert_eq!(encode(&back), again, "encode after decode is not stable");
    let mut longer = bytes.to_vec();
    longer.push(0);
    assert!(
        matches!(
            decode::<T>(&longer),
            Err(DecodeError::TrailingBytes { extra: 1, .. })
        ),
        "a trailing byte is not refused"
    );
}

/// UAVs of the [`referee_answers`] world.
const UAVS: usize = 3;
/// Ticks of the [`referee_answers`] world.
const TICKS: i64 = 12;

/// A world of 3 UAVs on 6 × 6 cells for 12 ticks, set by `data[0]`: bit
/// 0, UAV 1 crashes at tick 4; bits 1-2, the links' delay; bit 3, the
/// UAVs are side-force aircraft (turn-limited) instead of kinematic.
/// Each tick is closed by the answers the input holds for it: a count
/// byte (mod 5), then that many answers, each a length byte and that many
/// bytes, kept if they decode. Whatever they say (other ticks, unknown or
/// duplicate UAVs, any target, any report), the world advances one tick
/// per close and every live UAV's true pose stays finite, a kinematic
/// one inside the area (an aircraft may overshoot an edge while turning).
pub fn referee_answers(data: &[u8]) {
    let Some((&first, mut rest)) = data.split_first() else {
        return;
    };
    let grid = Grid::new(6, 6, 0.1);
    let cfg = WorldConfig {
        grid,
        r_sensor: 0.05,
        speed: 0.04,
        sensing: Default::default(),
        motion: if first >> 3 & 1 == 1 {
            MotionSpec::SideForce {
                mass: 1.0,
                f_ymax: 0.5,
                controller: Default::default(),
                tick_seconds: 1.0,
                substeps: 20,
            }
        } else {
            MotionSpec::Kinematic
        },
        ticks: TICKS,
        fleet: vec![],
        priorities: None,
        energy: None,
    };
    let starts: Vec<Pose> = (0..UAVS)
        .map(|i| Pose {
            pos: Point::new(0.05 + 0.2 * i as f64, 0.05),
            heading: 0.0,
        })
        .collect();
    let crash = FailureSpec {
        uav: 1,
        tick: 4,
        kind: FailureKind::Crash,
    };
    let specs = if first % 2 == 1 { vec![crash] } else { vec![] };
    let plan = FailurePlan::new(&specs, UAVS).expect("a valid plan");
    let mut referee = Referee::new(plan, UAVS).with_delay(u32::from(first >> 1 & 3));
    let mut world = World::new(cfg, &starts, AgeMap::for_grid(&grid));
    while !world.finished() {
        let t = world.now();
        referee.begin_tick(&mut world);
        let mut answers = vec![];
        let count = take(&mut rest, 1).map_or(0, |c| c[0] % 5);
        for _ in 0..count {
            let Some(len) = take(&mut rest, 1) else { break };
            let Some(bytes) = take(&mut rest, len[0] as usize) else {
                break;
            };
            if let Ok(a) = decode::<Answer>(bytes) {
                answers.push(a);
            }
        }
        referee.end_tick(&mut world, &answers);
        assert_eq!(world.now(), t + 1, "one close, one tick");
        let kinematic = world.config().motion == MotionSpec::Kinematic;
        for u in world.live() {
            let pose = world.pose(u);
            let p = pose.pos;
            let finite = p.x.is_finite() && p.y.is_finite() && pose.heading.is_finite();
            assert!(finite, "UAV {u} is at {pose:?} after tick {t}");
            let inside =
                (0.0..=grid.width()).contains(&p.x) && (0.0..=grid.height()).contains(&p.y);
            assert!(inside || !kinematic, "UAV {u} is at {p:?} after tick {t}");
        }
    }
    let events = referee.into_events();
    assert!(events.failures.len() <= UAVS, "a UAV declared twice");
}

/// The next `n` bytes of `rest`, if it holds them.
fn take<'a>(rest: &mut &'a [u8], n: usize) -> Option<&'a [u8]> {
    let (head, tail) = rest.split_at_checked(n)?;
    *rest = tail;
    Some(head)
}

/// Seed inputs for [`decode_any`]: one valid encoding of each message
/// type (a tick with sightings, an answer with a report, a peer update
/// with a view, a digest and a record), by name.
pub fn decode_seeds() -> Vec<(String, Vec<u8>)> {
    use surveil_world::messages::{Command, Gossip, Record, Report, Stale, View, ViewId};
    let pose = Pose {
        pos: Point::new(0.25, 0.5),
        heading: 1.5,
    };
    let tick = TickMsg {
        t: 7,
        uav: 2,
        pose,
        seen: vec![3, 4],
        passed: vec![2],
        last: false,
        energy: None,
    };
    let answer = Answer {
        command: Command {
            t: 7,
            uav: 2,
            target: Point::new(0.35, 0.45),
            plan_hash: 0xFEED,
            land: false,
        },
        report: Report {
            sent: 4,
            delivered: 3,
            lost: 1,
            declared: vec![0],
            rejoined: vec![],
            bytes: 40,
        },
    };
    let update = PeerUpdate {
        t: 7,
        from: 2,
        pose,
        seen: vec![3],
        passed: vec![2],
        plan_hash: 0xFEED,
        view: ViewId { epoch: 2, hash: 9 },
        full_view: Some(View {
            epoch: 2,
            at: 5,
            members: vec![0, 2],
            poses: vec![pose; 2],
        }),
        gossip: Gossip {
            stale: vec![Stale {
                uav: 0,
                age: 3,
                gaps: 0b110,
                hops: 1,
            }],
            records: vec![Record {
                origin: 0,
                back: 2,
                pose,
                seen: vec![9],
                passed: vec![],
            }],
        },
    };
    let tagged = |kind: u8, mut bytes: Vec<u8>| {
        bytes.insert(0, kind);
        bytes
    };
    vec![
        ("tick".into(), tagged(0, encode(&tick))),
        ("answer".into(), tagged(1, encode(&answer))),
        ("peer-update".into(), tagged(2, encode(&update))),
    ]
}

/// A seed input for [`referee_answers`]: every UAV answering every tick
/// with a command toward the far corner.
pub fn referee_seed() -> Vec<u8> {
    use surveil_world::messages::{Command, Report};
    let mut out = vec![0];
    for t in 0..TICKS {
        out.push(UAVS as u8);
        for uav in 0..UAVS as u32 {
            let a = Answer {
                command: Command {
                    t,
                    uav,
                    target: Point::new(0.55, 0.55),
                    plan_hash: 0,
                    land: false,
                },
                report: Report::default(),
            };
            let bytes = encode(&a);
            out.push(bytes.len() as u8);
            out.extend(bytes);
        }
    }
    out
}
