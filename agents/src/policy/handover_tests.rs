//! The hand-over of `agree` in both replicated planners: a change that
//! takes one member out and brings one in keeps the plan, the joiner in
//! the leaver's place, when the agent says it is a hand-over; otherwise
//! it is a re-plan from the members' poses.

use crate::decide::{Context, Heard, Policy};
use crate::policy::cyclic::{CyclicPolicy, CyclicSpec};
use crate::policy::sd::{SdPolicy, SdSpec};
use crate::pose_log::PoseLog;
use surveil_world::messages::UavId;
use surveil_world::{AgeMap, Grid, Point, Pose, Tick};

const V: f64 = 0.04;

fn start(u: UavId) -> Pose {
    let at = [(0.1, 0.1), (0.9, 0.55), (0.2, 0.6), (0.12, 0.1)][u as usize];
    Pose {
        pos: Point::new(at.0, at.1),
        heading: 0.0,
    }
}

/// Runs UAV 0's `policy` inside an agent up to tick `last`: members 0,
/// 1, 2 from tick 1; at tick 40 UAV 1 is declared and UAV 3 (heard from
/// tick 39, next to UAV 0) joins at once.
fn run(policy: &mut dyn Policy, hand_over: bool, last: Tick) {
    let g = Grid::new(25, 25, V);
    let map = AgeMap::for_grid(&g);
    let mut log = PoseLog::new(4, 16);
    for u in 0..3 {
        log.insert(u, 0, start(u));
    }
    for now in 1..=last {
        let alive: &[UavId] = if now < 40 { &[0, 1, 2] } else { &[0, 2, 3] };
        // Every UAV drifts off its start pose, the poses a re-plan uses.
        for &u in alive {
            let mut p = start(u);
            p.pos.y = (p.pos.y + 0.01 * now as f64).min(0.99);
            log.insert(u, now - 1, p);
        }
        let heard = Heard {
            poses: &log,
            alive,
            joined: now == 40,
            latest: now - 1,
            settled: (now - 1).saturating_sub(4),
            first: 1,
            patience: 11,
            hand_over,
            pairs: &[],
        };
        let peers: Vec<(UavId, Pose)> = alive[1..].iter().map(|&u| (u, start(u))).collect();
        let ctx = Context {
            grid: &g,
            map: &map,
            now,
            me: 0,
            pose: start(0),
            peers: &peers,
            speed: V,
            r_sensor: V / 2.0,
            sensing: Default::default(),
            membership_changed: now == 40,
            pose_as_heard: Some(start(0)),
            heard: Some(&heard),
        };
        policy.decide(&ctx);
    }
}

/// SD: UAV 3 flies exactly the rectangle UAV 1 flew, the others keep
/// theirs; without the hand-over the GA re-plans for 0, 2, 3.
#[test]
fn sd_hands_the_leavers_rectangle_to_its_relief() {
    let spec = SdSpec {
        ga: crate::optimize::pcga::GaConfig {
            population: 12,
            generations: 8,
            ..Default::default()
        },
        ..SdSpec::default()
    };
    let before = {
        let mut sd = SdPolicy::new(0, 7, 0, spec.clone());
        run(&mut sd, true, 39);
        sd.plan().unwrap().clone()
    };
    for hand_over in [true, false] {
        let mut sd = SdPolicy::new(0, 7, 0, spec.clone());
        run(&mut sd, hand_over, 40);
        let after = sd.plan().unwrap();
        let same = |a: UavId, b: UavId| after.rect_of(a) == before.rect_of(b);
        let exact = same(3, 1) && same(0, 0) && same(2, 2) && after.rects == before.rects;
        assert_eq!(exact, hand_over, "hand-over {hand_over}: {after:?}");
        let mut members = sd.view().unwrap().members.clone();
        members.sort_unstable();
        assert_eq!(members, vec![0, 2, 3]);
    }
}

/// Cyclic: UAV 3 flies UAV 1's slot, the others keep theirs; without
/// the hand-over the survivors and UAV 3 are spaced anew.
#[test]
fn cyclic_hands_the_leavers_slot_to_its_relief() {
    let before = {
        let mut c = CyclicPolicy::new(0, CyclicSpec::default());
        run(&mut c, true, 39);
        c.plan().unwrap().clone()
    };
    for hand_over in [true, false] {
        let mut c = CyclicPolicy::new(0, CyclicSpec::default());
        run(&mut c, hand_over, 40);
        let after = c.plan().unwrap();
        let same = |a: UavId, b: UavId| after.arc(a, 50) == before.arc(b, 50);
        let exact = same(3, 1) && same(0, 0) && same(2, 2);
        assert_eq!(exact, hand_over, "hand-over {hand_over}: {after:?}");
    }
}
