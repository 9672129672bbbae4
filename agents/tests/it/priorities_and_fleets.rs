//! Policies weigh a priority map's weighted ages, and measure a fleet's
//! distances in time: each test fails when its policy ignores them.

use surveil_agents::PolicySpec;
use surveil_agents::decide::{BuildArgs, CellWeights, Context, Fleet};
use surveil_agents::policy::sd::SdSpec;
use surveil_agents::policy::sd::estimate::SdObjective;
use surveil_world::messages::UavId;
use surveil_world::rng::{Purpose, stream};
use surveil_world::{AgeMap, Grid, Point, Pose};

const NOW: i64 = 1000;

fn args(priorities: Option<CellWeights>, fleet: Option<Fleet>, speed: f64) -> BuildArgs {
    BuildArgs {
        uav: 0,
        speed,
        rng: stream(0, 0, 0, Purpose::Policy),
        seed: 0,
        trial: 0,
        fleet,
        priorities,
        scale: surveil_agents::scale::SwarmScale {
            bound: 1.0,
            spacing: 1.0,
        },
    }
}

/// One row of 10 unit cells, the UAV on cell 0 heading +x at speed 1:
/// cell 2 is 40 ticks old and weighs 4 (value 4·40 − 2 = 158), cell 8 is
/// 100 ticks old and weighs 1 (value 100 − 8 = 92; unweighted, cell 2
/// is worth 38). Returns the chosen cell's index.
fn choice(spec: &PolicySpec, weighted: bool) -> u32 {
    let grid = Grid::new(10, 1, 1.0);
    let mut seen = vec![NOW; 10];
    seen[2] = NOW - 40;
    seen[8] = NOW - 100;
    let map = AgeMap::on_grid(&grid, seen);
    let mut w = vec![1.0; 10];
    w[2] = 4.0;
    let weights: Option<CellWeights> = weighted.then(|| w.into());
    let mut policy = spec.build(args(weights, None, 1.0));
    let pose = Pose {
        pos: grid.centre(0),
        heading: 0.0,
    };
    let ctx = Context {
        grid: &grid,
        map: &map,
        now: NOW,
        me: 0,
        pose,
        peers: &[],
        speed: 1.0,
        r_sensor: 0.5,
        sensing: Default::default(),
        membership_changed: false,
        pose_as_heard: Some(pose),
        heard: None,
    };
    grid.cell_at(policy.decide(&ctx))
}

fn specs() -> Vec<PolicySpec> {
    let target = surveil_agents::PolicySpec::new(surveil_agents::policy::TargetSpec {
        w0: None,
        distance: Default::default(),
        search: Default::default(),
    });
    let mrp = surveil_agents::PolicySpec::new(surveil_agents::policy::MrpSpec {
        w0: None,
        w1: None,
        per_uav: vec![],
        units: Default::default(),
        spread: None,
        distance: Default::default(),
        search: Default::default(),
    });
    vec![
        target,
        mrp,
        surveil_agents::PolicySpec::new(SdSpec::default()),
    ]
}

#[test]
fn target_mrp_and_sd_fly_to_the_heaviest_weighted_age() {
    for spec in specs() {
        assert_eq!(choice(&spec, false), 8, "{}: plain ages", spec.name());
        assert_eq!(choice(&spec, true), 2, "{}: weighted ages", spec.name());
    }
}

/// MRP's peer term in time. One row of 10 unit cells, this UAV (at
/// speed 1) on cell 0, a peer on cell 9, `w0 = −1`, `w1 = +1`; cell 5 is 60
/// ticks old (4 from the peer), cell 2 is 40 (7 from the peer). With the
/// peer's distances counted times `s = V_own/V_peer`: cell 5 is worth
/// `55 + 4s`, cell 2 `38 + 7s`. A peer ten times faster (`s = 0.1`):
/// 55.4 against 38.7, cell 5. Ten times slower (`s = 10`): 95 against
/// 108, cell 2 (cells of age 0 are worth at most `9s` = 90). In length
/// (`s = 1` whatever the speeds) it would be cell 5 both times.
#[test]
fn mrp_measures_the_nearest_peer_in_time() {
    let grid = Grid::new(10, 1, 1.0);
    let mut seen = vec![NOW; 10];
    seen[5] = NOW - 60;
    seen[2] = NOW - 40;
    let map = AgeMap::on_grid(&grid, seen);
    let spec = surveil_agents::PolicySpec::new(surveil_agents::policy::MrpSpec {
        w0: Some(-1.0),
        w1: Some(1.0),
        per_uav: vec![],
        units: Default::default(),
        spread: None,
        distance: Default::default(),
        search: Default::default(),
    });
    let decide = |peer_speed: f64| {
        let fleet = Fleet {
            speeds: vec![1.0, peer_speed],
            nominal: 1.0,
        };
        let mut policy = spec.build(args(None, Some(fleet), 1.0));
        let pose = Pose {
            pos: grid.centre(0),
            heading: 0.0,
        };
        let peer = Pose {
            pos: grid.centre(9),
            heading: 0.0,
        };
        let peers: [(UavId, Pose); 1] = [(1, peer)];
        let ctx = Context {
            grid: &grid,
            map: &map,
            now: NOW,
            me: 0,
            pose,
            peers: &peers,
            speed: 1.0,
            r_sensor: 0.5,
            sensing: Default::default(),
            membership_changed: false,
            pose_as_heard: Some(pose),
            heard: None,
        };
        grid.cell_at(policy.decide(&ctx))
    };
    assert_eq!(decide(1.0), 5);
    assert_eq!(decide(10.0), 5);
    assert_eq!(decide(0.1), 2);
}

/// SD: with one UAV three times as fast as the other, the fast one gets
/// the larger rectangle (by cells), and with equal speeds it does not.
#[test]
fn a_faster_uav_gets_a_larger_sd_rectangle() {
    use surveil_agents::optimize::pcga::GaConfig;
    use surveil_agents::policy::sd::plan_fleet;
    let grid = Grid::new(20, 10, 1.0);
    let settings = SdSpec {
        objective: SdObjective::Analytic,
        ga: GaConfig {
            population: 16,
            generations: 12,
            ..GaConfig::default()
        },
        ..SdSpec::default()
    };
    let uavs: Vec<(UavId, Pose)> = [(0, 2.5), (1, 17.5)]
        .map(|(u, x)| {
            (
                u,
                Pose {
                    pos: Point::new(x, 5.0),
                    heading: 0.0,
                },
            )
        })
        .to_vec();
    let cells_of = |speeds: [f64; 2]| {
        let ests: Vec<_> = speeds
            .iter()
            .map(|&v| settings.estimator(grid, v, 0.5))
            .collect();
        let mut rng = stream(3, 0, 0, Purpose::Plan);
        let p = plan_fleet(&ests, &settings.ga, &uavs, &mut rng);
        [0, 1].map(|u| p.rect_of(u).unwrap().len())
    };
    let [fast, slow] = cells_of([3.0, 1.0]);
    assert!(fast > slow + 40, "fast {fast} cells, slow {slow}");
    let [a, b] = cells_of([1.0, 1.0]);
    assert!(a.abs_diff(b) <= 20, "equal speeds: {a} and {b}");
}

/// Cyclic: slots of a fleet advance at the slowest member's pace, so that
/// their spacing in steps is a spacing in time.
#[test]
fn cyclic_slots_advance_at_the_slowest_pace() {
    use surveil_agents::policy::cyclic::plan::plan_fleet;
    use surveil_world::tour::Tour;
    let grid = Grid::new(4, 4, 1.0);
    let tour = Tour::boustrophedon(&grid);
    let poses: Vec<Pose> = [0, 5, 10]
        .map(|c| Pose {
            pos: grid.centre(c),
            heading: 0.0,
        })
        .to_vec();
    let p = plan_fleet(&tour, &[0, 1, 2], &poses, 1, &[1.0, 0.5, 2.0]);
    assert_eq!(p.rate, 0.5);
    let p = plan_fleet(&tour, &[0, 1, 2], &poses, 1, &[2.0, 1.5, 3.0]);
    assert_eq!(p.rate, 1.0, "the tour is flown one cell a tick at most");
}
