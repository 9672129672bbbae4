//! `surveil world`: a whole scenario hosted for agents that join over the
//! network (zenoh), one trial after another, with the results `surveil
//! run` would give. It sits beside [`crate::lab::experiment`], above the run
//! floor: the run modes run trials, this runs a scenario through them.

use crate::lab::experiment::summary::RunResults;
use crate::lab::experiment::{RunOptions, run_scenario_with};
use crate::lab::scenario::Scenario;
use crate::runtime::zenoh::{Host, HostOptions, scenario_hash};
use crate::runtime::{RunMode, TrialSetup};

/// What `surveil world` needs beyond the scenario.
#[derive(Clone, Debug)]
pub struct WorldOptions {
    pub host: HostOptions,
    pub run: RunOptions,
}

/// Hosts every trial of a scenario for agents that join over the network,
/// one trial at a time, and returns the results `surveil run` would give.
pub fn serve_scenario(
    sc: &Scenario,
    name: &str,
    opts: &WorldOptions,
) -> anyhow::Result<RunResults> {
    let seed = opts.run.seed.unwrap_or(sc.seed);
    let trials = opts.run.trials.unwrap_or(sc.trials) as u64;
    let variants = sc.variants();
    let setups: Vec<TrialSetup> = variants
        .iter()
        .flat_map(|v| (0..trials).map(move |t| (v, t)))
        .map(|(v, t)| sc.trial(v, seed, t))
        .collect();
    let hash = scenario_hash(&setups);
    let uavs = sc.uav.count as usize;
    let host = Host::open(opts.host.clone(), hash, uavs, setups.len() as u64)?;
    if opts.host.verbose {
        eprintln!(
            "surveil world: {name}: {uavs} UAVs, {} trials, scenario hash {}; listening on {}; \
             waiting up to {} s per trial for `surveil agent --connect ENDPOINT --uav K` (K = 0..{})",
            setups.len(),
            host.hash(),
            opts.host.listen.join(", "),
            opts.host.wait_agents.as_secs(),
            uavs.saturating_sub(1),
        );
    }
    let run = RunOptions {
        mode: RunMode::Zenoh,
        ..opts.run.clone()
    };
    run_scenario_with(sc, name, &run, &|s| Ok(host.run_trial(s)?))
}
