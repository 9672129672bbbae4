use super::plan::{self, Plan};
use super::*;
use surveil_world::{AgeMap, Grid};

/// Table 1's geometry: 25 × 25 cells of 0.04, one cell per tick.
const V: f64 = 0.04;

fn grid() -> Grid {
    Grid::new(25, 25, V)
}

fn pose(x: f64, y: f64) -> Pose {
    Pose {
        pos: Point::new(x, y),
        heading: 0.0,
    }
}

fn starts() -> Vec<Pose> {
    [(0.1, 0.9), (0.5, 0.5), (0.9, 0.1), (0.3, 0.3), (0.7, 0.8)]
        .map(|(x, y)| pose(x, y))
        .to_vec()
}

/// The gaps, in steps, between consecutive slots around the tour.
fn gaps(p: &Plan) -> Vec<u64> {
    let mut arcs: Vec<u64> = p.slots.iter().map(|&(_, s)| s).collect();
    arcs.sort_unstable();
    let n = arcs.len();
    (0..n)
        .map(|i| (arcs[(i + 1) % n] + p.len - arcs[i] - 1) % p.len + 1)
        .collect()
}

/// Whether every member can be on its slot `p.join` ticks after the plan.
fn all_reach_in_time(tour: &Tour, p: &Plan, poses: &[Pose]) -> bool {
    p.slots.iter().zip(poses).all(|(&(u, _), pose)| {
        let s = p.arc(u, p.from).unwrap();
        plan::intercept(tour, pose.pos, s, p.rate, V, 0).0 <= p.join
    })
}

#[test]
fn slots_are_spaced_evenly_in_whole_steps() {
    let tour = Tour::boustrophedon(&grid());
    for m in [1usize, 3, 4, 5, 10] {
        let members: Vec<UavId> = (0..m as UavId).collect();
        let poses: Vec<Pose> = (0..m).map(|i| starts()[i % 5]).collect();
        let p = plan::plan(&tour, &members, &poses, 0, V);
        let g = gaps(&p);
        assert_eq!(g.iter().sum::<u64>(), 626, "{m}: {g:?}");
        assert!(
            g.iter()
                .all(|&x| x == 626 / m as u64 || x == 626u64.div_ceil(m as u64))
        );
        assert!(all_reach_in_time(&tour, &p, &poses), "{m}");
    }
}

/// The re-spacing rule: a pure function of its inputs (same answer in
/// every agent), spacing the survivors evenly, each assigned by the
/// bottleneck rule: no other phase and assignment of the same slots gets
/// the last UAV there sooner.
#[test]
fn respacing_over_survivors_is_even_replicated_and_minimax() {
    let tour = Tour::boustrophedon(&grid());
    let all: Vec<UavId> = (0..5).collect();
    let before = plan::plan(&tour, &all, &starts(), 0, V);
    // UAV 2 is lost at tick 400; the others are on their slots.
    let t = 400;
    let survivors: Vec<UavId> = vec![0, 1, 3, 4];
    let poses: Vec<Pose> = survivors
        .iter()
        .map(|&u| Pose {
            pos: tour.point(before.arc(u, t).unwrap()),
            heading: 0.0,
        })
        .collect();
    let after = plan::plan(&tour, &survivors, &poses, t, V);
    assert_eq!(after, plan::plan(&tour, &survivors, &poses, t, V));
    assert_eq!(after.members(), survivors);
    assert_eq!(after.from, t);
    let g = gaps(&after);
    assert!(g.iter().all(|&x| x == 156 || x == 157), "{g:?}");
    assert_ne!(after.hash(), before.hash());
    // Minimax: brute force over every phase and every permutation.
    let reach: Vec<Vec<Tick>> = poses.iter().map(|p| plan::reach(&tour, p, V)).collect();
    let mut best = Tick::MAX;
    for phase in 0..626u64 {
        let arcs: Vec<u64> = (0..4u64).map(|j| (phase + j * 626 / 4) % 626).collect();
        crate::assign::brute::for_each_permutation(4, |perm| {
            let worst = (0..4)
                .map(|i| reach[i][arcs[perm[i]] as usize])
                .max()
                .unwrap();
            best = best.min(worst);
        });
    }
    assert_eq!(after.join, best);
    assert!(all_reach_in_time(&tour, &after, &poses));
}

fn ctx<'a>(
    g: &'a Grid,
    map: &'a AgeMap,
    now: Tick,
    me: Pose,
    peers: &'a [(UavId, Pose)],
) -> Context<'a> {
    Context {
        grid: g,
        map,
        now,
        me: 0,
        pose: me,
        peers,
        speed: V,
        r_sensor: V / 2.0,
        sensing: Default::default(),
        membership_changed: false,
        pose_as_heard: None,
        heard: None,
    }
}

/// A peer the agent stops believing alive (it leaves the context's
/// peers, as `crate::membership` declares it) is no longer spaced for: the
/// survivors re-space at that tick.
#[test]
fn a_peer_declared_failed_triggers_respacing() {
    let g = grid();
    let map = AgeMap::for_grid(&g);
    let mut c = CyclicPolicy::new(0, CyclicSpec::default());
    let me = starts()[0];
    let all: Vec<(UavId, Pose)> = (1..3).map(|i| (i, starts()[i as usize])).collect();
    c.decide(&ctx(&g, &map, 0, me, &[]));
    assert!(c.plan().is_none(), "tick 0 holds");
    c.decide(&ctx(&g, &map, 1, me, &all));
    assert_eq!(c.plan().unwrap().members(), vec![0, 1, 2]);
    let h3 = c.plan_hash();
    for t in 2..=7 {
        let peers = if t < 7 { &all[..] } else { &all[..1] };
        c.decide(&ctx(&g, &map, t, me, peers));
        let want = if t < 7 { vec![0, 1, 2] } else { vec![0, 1] };
        assert_eq!(c.plan().unwrap().members(), want, "tick {t}");
    }
    assert_ne!(c.plan_hash(), h3);
    assert_eq!(c.plan().unwrap().from, 7);
}

/// On its slot, a UAV's command is the slot's next position, one step
/// along the tour; off it, the point where it meets the slot.
#[test]
fn on_the_slot_the_uav_follows_the_tour_step_by_step() {
    let g = grid();
    let tour = Tour::boustrophedon(&g);
    let map = AgeMap::for_grid(&g);
    let mut c = CyclicPolicy::new(0, CyclicSpec::default());
    let start = starts()[1];
    c.decide(&ctx(&g, &map, 0, start, &[]));
    let mut pose = start;
    let mut on = None;
    for t in 1..200 {
        let target = c.decide(&ctx(&g, &map, t, pose, &[]));
        let s = c.plan().unwrap().arc(0, t).unwrap();
        if on.is_none() && pose.pos.dist(tour.point(s)) < 1e-9 {
            on = Some(t);
        }
        if on.is_some() {
            assert!(target.dist(tour.point(s + 1.0)) < 1e-9, "tick {t}");
        }
        // Kinematic flight: straight, at most V.
        let d = pose.pos.dist(target);
        let k = (V / d).min(1.0);
        pose.pos = Point::new(
            pose.pos.x + k * (target.x - pose.pos.x),
            pose.pos.y + k * (target.y - pose.pos.y),
        );
    }
    assert!(on.unwrap() <= 1 + c.plan().unwrap().join, "{on:?}");
}

/// Each tick's plan hashes, by agent, of five cyclic agents under bursts
/// (a link bad a fifth of the time, five ticks on average).
fn hashes_under_bursts(detector: surveil_world::comms::Detector) -> Vec<Vec<u64>> {
    use surveil_world::comms::{CommsSpec, LossModel};
    let comms = CommsSpec {
        detector,
        loss: LossModel::Burst {
            p_enter: 0.05,
            p_exit: 0.2,
            rate_bad: 1.0,
            rate_good: 0.0,
        },
        ..CommsSpec::default()
    };
    let spec = crate::PolicySpec::new(CyclicSpec::default());
    let mut swarm = crate::swarm::Swarm::new(grid(), &starts(), &spec, &comms, 400);
    swarm
        .run()
        .iter()
        .map(|a| a.iter().map(|a| a.command.plan_hash).collect())
        .collect()
}

/// Under bursts every agent flies one spacing at every tick once all
/// have planned, and keeps it: the slots never split. One agent's silence
/// (`detector = "timeout"`) re-spaces agents apart and they split.
#[test]
fn cyclic_slots_never_split_under_loss() {
    use surveil_world::comms::Detector;
    for (detector, one) in [(Detector::Gossip, true), (Detector::Timeout, false)] {
        let hashes = hashes_under_bursts(detector);
        let start = hashes
            .iter()
            .position(|h| h.iter().all(|&x| x != 0))
            .unwrap();
        assert!(start <= 5, "{detector:?}: planned at {start}");
        let first = hashes[start][0];
        let kept = hashes[start..]
            .iter()
            .all(|h| h.iter().all(|&x| x == first));
        assert_eq!(kept, one, "{detector:?}");
    }
}
