//! Measurements of paper §4 (aircraft dynamics), one UAV, target policy:
//! Fig. 15 (3-DOF point mass at C_Lmax 1.2 / 1.0 / 0.9 against kinematic
//! motion) and Table 2's one-UAV row (side-force model, F_ymax 5 / 8 /
//! 15 N, EDP against ADP). Ignored by default: they are measurements, not
//! checks. Run with
//! `cargo test -p surveil-coordinator --test dynamics_measure -- --ignored --nocapture`.

use surveil_agents::distance::DistanceSpec;
use surveil_agents::{AgentConfig, PolicySpec};
use surveil_coordinator::run::{TrialSetup, inline::run_trial};
use surveil_world::motion::{Controller, MotionSpec};
use surveil_world::rng::{Purpose, stream, uniform};
use surveil_world::{AgeMap, Grid, Point, Pose, WorldConfig};

/// Long enough for the worst age to settle: a dozen sweeps of the Fig. 15
/// area (625 cells) after the warm-up.
const TICKS: i64 = 8000;
const WARMUP: i64 = 2000;
const SEED: u64 = 2008;

/// Worst max age over the window, per trial: mean, min and max.
struct Stats {
    mean: f64,
    min: i64,
    max: i64,
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{:.1} [{}..{}]", self.mean, self.min, self.max)
    }
}

/// Runs `trials` one-UAV trials from seeded random start poses.
fn measure(
    grid: Grid,
    speed: f64,
    motion: &MotionSpec,
    distance: DistanceSpec,
    trials: u64,
) -> Stats {
    let policy =
        PolicySpec::Target { w0: None, distance }.with_turn_radius(motion.turn_radius(speed));
    let worst: Vec<i64> = (0..trials)
        .map(|trial| {
            let mut r = stream(SEED, trial, 0, Purpose::Starts);
            let pos = Point::new(
                uniform(&mut r, 0.0, grid.width()),
                uniform(&mut r, 0.0, grid.height()),
            );
            let heading = uniform(&mut r, -std::f64::consts::PI, std::f64::consts::PI);
            let setup = TrialSetup {
                trial,
                world: WorldConfig {
                    grid,
                    r_sensor: grid.cell / 2.0,
                    speed,
                    motion: motion.clone(),
                    ticks: TICKS,
                },
                starts: vec![Pose { pos, heading }],
                initial: AgeMap::for_grid(&grid),
                agents: vec![AgentConfig {
                    uav: 0,
                    grid,
                    r_sensor: grid.cell / 2.0,
                    speed,
                    policy: policy.clone(),
                    initial: AgeMap::for_grid(&grid),
                    seed: SEED,
                    trial,
                }],
                warmup: WARMUP,
                record_paths: false,
                failures: vec![],
                deadline_ms: surveil_coordinator::run::DEFAULT_DEADLINE_MS,
            };
            run_trial(&setup).metrics.worst_age
        })
        .collect();
    Stats {
        mean: worst.iter().sum::<i64>() as f64 / worst.len() as f64,
        min: *worst.iter().min().unwrap(),
        max: *worst.iter().max().unwrap(),
    }
}

/// Fig. 15: 134.25 m square, r_sensor 2.69 m (25 × 25 cells of 5.37 m),
/// 5.37 m/s, the 2 m span UAV at 200 m.
#[test]
#[ignore]
fn fig15_cl_max_against_kinematic() {
    let grid = Grid::new(25, 25, 5.37);
    let v = 5.37;
    let trials = 20;
    let kinematic = measure(
        grid,
        v,
        &MotionSpec::Kinematic,
        DistanceSpec::Euclidean,
        trials,
    );
    println!("fig15 kinematic: worst age {kinematic}, {trials} trials");
    // Capture radius 0: turn away from any target deep in the turn
    // circle; the sensor radius: only when the orbit would not sweep it.
    for capture_radius in [0.0, grid.cell / 2.0] {
        for cl_max in [1.2, 1.0, 0.9] {
            let motion = MotionSpec::PointMass {
                mass: 0.475,
                s_ref: 0.33,
                cl_max,
                ct_max: 0.1,
                altitude: 200.0,
                cd0: 0.03,
                k: 0.033,
                capture_radius,
                tick_seconds: 1.0,
                substeps: 20,
            };
            let r = motion.turn_radius(v).unwrap();
            let got = measure(grid, v, &motion, DistanceSpec::Euclidean, trials);
            println!(
                "fig15 point-mass C_Lmax {cl_max} (R {r:.2} m), capture {capture_radius:.3} m: worst age {got}"
            );
        }
    }
}

/// Table 2, one UAV: 50 × 50 m, 5 m cells, 5 m/s, 1 kg. Both policies fly
/// the minimum-distance controller (the paper: "we follow the shortest
/// path to the cell"); EDP values cells by Euclidean distance, ADP by
/// Dubins length. EDP under heading pursuit is shown as well: it can lock
/// into an orbit around a cell inside its turn circle.
#[test]
#[ignore]
fn table2_one_uav_edp_against_adp() {
    let grid = Grid::new(10, 10, 5.0);
    let v = 5.0;
    let trials = 50;
    let paper = [
        (5.0, 261.7, 255.8),
        (8.0, 198.5, 196.1),
        (15.0, 108.4, 107.1),
    ];
    for (f_ymax, edp_paper, adp_paper) in paper {
        let motion = |controller| MotionSpec::SideForce {
            mass: 1.0,
            f_ymax,
            controller,
            tick_seconds: 1.0,
            substeps: 20,
        };
        let min_dist = motion(Controller::MinDistance);
        let edp = measure(grid, v, &min_dist, DistanceSpec::Euclidean, trials);
        let adp_spec = DistanceSpec::Dubins { turn_radius: None };
        let adp = measure(grid, v, &min_dist, adp_spec, trials);
        let pursuit = measure(
            grid,
            v,
            &motion(Controller::Pursuit),
            DistanceSpec::Euclidean,
            trials,
        );
        println!(
            "table2 F_ymax {f_ymax} N: EDP {edp}  ADP {adp}  (paper EDP {edp_paper}, ADP {adp_paper})  EDP under pursuit {pursuit}"
        );
    }
}

/// Context for Table 2: the same one-UAV setting without turn limits.
#[test]
#[ignore]
fn table2_kinematic_baseline() {
    let grid = Grid::new(10, 10, 5.0);
    let got = measure(
        grid,
        5.0,
        &MotionSpec::Kinematic,
        DistanceSpec::Euclidean,
        50,
    );
    println!("table2 kinematic: worst age {got}");
}
