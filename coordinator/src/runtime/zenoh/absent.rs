//! Zenoh's entry points in a binary built without the `zenoh` feature:
//! each says so ([`RunError::NotBuilt`]), so the commands and the mode
//! exist in every build and tell the user how to get them.

use super::{AgentOptions, HostOptions, WorldChildArgs, ZenohOptions};
use crate::runtime::{RunError, TrialOutcome, TrialSetup};
use std::convert::Infallible;

const NOT_BUILT: RunError = RunError::NotBuilt("zenoh");

/// A world host; none can exist without the feature.
pub struct Host(Infallible);

impl Host {
    pub fn open(
        _opts: HostOptions,
        _hash: String,
        _uavs: usize,
        _total: u64,
    ) -> Result<Host, RunError> {
        Err(NOT_BUILT)
    }

    pub fn hash(&self) -> &str {
        match self.0 {}
    }

    pub fn run_trial(&self, _setup: &TrialSetup) -> Result<TrialOutcome, RunError> {
        match self.0 {}
    }
}

pub fn run_trial(_setup: &TrialSetup, _opts: &ZenohOptions) -> Result<TrialOutcome, RunError> {
    Err(NOT_BUILT)
}

pub fn world_child_main(_args: &WorldChildArgs) -> anyhow::Result<()> {
    Err(NOT_BUILT.into())
}

pub fn run_agent(_opts: &AgentOptions) -> anyhow::Result<u64> {
    Err(NOT_BUILT.into())
}

pub fn host_on_loopback(
    _opts: HostOptions,
    _hash: &str,
    _uavs: usize,
    _total: u64,
) -> Result<(Host, String), RunError> {
    Err(NOT_BUILT)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without the feature, every entry point says which feature is missing.
    #[test]
    fn every_entry_point_names_the_missing_feature() {
        let said = |e: &dyn std::fmt::Display| e.to_string().contains("`zenoh` cargo feature");
        let opts = HostOptions {
            listen: vec![],
            wait_agents: std::time::Duration::ZERO,
            local_agents: false,
            pace: None,
            verbose: false,
            ready_file: None,
        };
        assert!(Host::open(opts.clone(), String::new(), 1, 1).is_err_and(|e| said(&e)));
        assert!(host_on_loopback(opts, "", 1, 1).is_err_and(|e| said(&e)));
        let args = WorldChildArgs {
            run_dir: "x".into(),
            parent: 1,
        };
        assert!(world_child_main(&args).is_err_and(|e| said(&e)));
        let agent = AgentOptions {
            connect: vec![],
            uav: 0,
            expect: None,
            wait: std::time::Duration::ZERO,
        };
        assert!(run_agent(&agent).is_err_and(|e| said(&e)));
    }
}
