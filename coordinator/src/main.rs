use surveil_agents::{AgentConfig, PolicySpec};
use surveil_coordinator::run::{TrialSetup, inline::run_trial};
use surveil_world::rng::{Purpose, stream, uniform};
use surveil_world::*;
#[derive(clap::Parser)]
struct ChildCli {
    #[command(flatten)]
    args: surveil_coordinator::run::processes::ChildArgs,
}
fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("child") {
        use clap::Parser;
        let c = ChildCli::parse_from(&args[1..]);
        if let Err(e) = surveil_coordinator::run::processes::child_main(&c.args) {
            eprintln!("surveil child: {e:#}");
            std::process::exit(1);
        }
        return;
    }
    let n: u32 = args[1].parse().unwrap();
    let v: f64 = args[2].parse().unwrap();
    let centres = args[3] == "c";
    let w0: f64 = args.get(4).map(|s| s.parse().unwrap()).unwrap_or(-1.0 / v);
    let grid = Grid::new(n, n, 1.0 / n as f64);
    let mut worst = vec![];
    for trial in 0..50 {
        let mut r = stream(1, trial, 0, Purpose::Starts);
        let p = Point::new(uniform(&mut r, 0.0, 1.0), uniform(&mut r, 0.0, 1.0));
        let p = if centres {
            grid.centre(grid.cell_at(p))
        } else {
            p
        };
        let setup = TrialSetup {
            trial,
            world: WorldConfig {
                grid,
                r_sensor: grid.cell / 2.0,
                speed: v,
                motion: Default::default(),
                ticks: 6000,
            },
            starts: vec![Pose {
                pos: p,
                heading: 0.0,
            }],
            initial: AgeMap::for_grid(&grid),
            agents: vec![AgentConfig {
                uav: 0,
                grid,
                r_sensor: grid.cell / 2.0,
                speed: v,
                policy: PolicySpec::Target {
                    w0: Some(w0),
                    distance: Default::default(),
                },
                initial: AgeMap::for_grid(&grid),
                seed: 1,
                trial,
            }],
            warmup: 2000,
            record_paths: false,
            failures: vec![],
            deadline_ms: 1000,
        };
        worst.push(run_trial(&setup).metrics.worst_age as f64);
    }
    let m = worst.iter().sum::<f64>() / 50.0;
    println!(
        "mean worst {m:.1} min {} max {}",
        worst.iter().cloned().fold(f64::MAX, f64::min),
        worst.iter().cloned().fold(0.0, f64::max)
    );
}
