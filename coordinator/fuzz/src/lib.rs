//! The check the coordinator's fuzz target runs, apart from libFuzzer so
//! that the coordinator's tests replay the corpus and every crash found
//! with the very same code (they include this file by path).
//!
//! [`load_scenario`]: any text as a scenario file, through the loader a
//! user's file goes through (`Scenario::parse`), and what is accepted
//! through what a run does first with it.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use surveil_agents::Agent;
use surveil_coordinator::lab::scenario::Scenario;

/// Cells, UAVs and variants up to which an accepted scenario is also
/// flown for [`FLOWN_TICKS`] ticks: enough to reach every policy's first
/// decisions (SD's first plan, a planner's search) within the fuzzer's
/// time limit per input. Larger accepted scenarios have their bounds,
/// warnings and setups made only.
const FLOWN_CELLS: usize = 2_500;
const FLOWN_UAVS: usize = 12;
const FLOWN_VARIANTS: usize = 3;
const FLOWN_TICKS: i64 = 3;
/// Cells up to which trial setups (one map copy per agent) are made.
const BUILT_CELLS: usize = 200_000;

/// Where the text is said to be: in `experiments/`, so that the shipped
/// weights files a scenario names (`weights = "weights/…"`) are found.
/// (The nearest `experiments/` above the crate including this file: the
/// fuzz crate or the coordinator's tests.)
pub fn scenario_path() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = here
        .ancestors()
        .find(|d| d.join("experiments").is_dir())
        .expect("the repository's experiments/ folder");
    root.join("experiments/fuzz-input.toml")
}

/// Parses `data` (if UTF-8) as a scenario file. Refused text is fine (the
/// CLI prints the error); a panic is not. An accepted scenario must give
/// finite, positive bounds, its warnings, a setup for every variant that
/// passes its own check, and (when small) fly its first ticks in lockstep
/// with every agent without panicking.
pub fn load_scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sc) = Scenario::parse(text, &scenario_path()) else {
        return;
    };
    let _ = sc.warnings();
    let bound = sc.lower_bound();
    assert!(bound.is_finite() && bound > 0.0, "lower bound {bound}");
    for b in [
        sc.alive_lower_bound(),
        sc.weighted_lower_bound(),
        sc.cyclic_bound(),
    ] {
        assert!(b.is_none_or(|b| b.is_finite() && b > 0.0), "bound {b:?}");
    }
    let cells = sc.grid().len();
    if cells > BUILT_CELLS {
        return;
    }
    let variants = sc.variants();
    let fly = cells <= FLOWN_CELLS
        && (sc.uav.count as usize) <= FLOWN_UAVS
        && variants.len() <= FLOWN_VARIANTS;
    for v in &variants {
        let setup = sc.trial(v, sc.seed, 0);
        assert_eq!(setup.uavs(), sc.uav.count as usize, "one start a UAV");
        if !fly {
            continue;
        }
        // The inline lockstep (written out: the setup's type is not named,
        // so that the runtime's modules can move without breaking this).
        let n = setup.uavs();
        let (plan, mut referee) = setup.referee().expect("a checked failure plan");
        let mut world = setup.new_world();
        let mut agents: Vec<Agent> = (0..n as u32).map(|u| Agent::new(setup.agent(u))).collect();
        let mut inbox: Vec<Arc<surveil_world::messages::PeerUpdate>> = vec![];
        while !world.finished() && world.now() < FLOWN_TICKS {
            referee.begin_tick(&mut world);
            let mut outbox = vec![];
            let mut answers = vec![];
            for tick in world.tick_messages() {
                if plan.silent(tick.uav, tick.t) {
                    continue;
                }
                let agent = &mut agents[tick.uav as usize];
                for u in &inbox {
                    agent.receive(Arc::clone(u));
                }
                let (update, answer) = agent.on_tick(&tick);
                let p = answer.command.target;
                assert!(
                    p.x.is_finite() && p.y.is_finite(),
                    "UAV {} targets {p:?}",
                    tick.uav
                );
                outbox.extend(update.map(Arc::new));
                answers.push(answer);
            }
            referee.end_tick(&mut world, &answers);
            inbox = outbox;
        }
    }
}
