//! The coordinator's integration tests, one binary (one link of the
//! runtime with iceoryx2, zenoh and arrow) for all of them: each module
//! was a test file of its own. A new test file goes here as one more
//! module. The tests share one process and run at once, so a test's
//! scratch folders and iceoryx2 prefixes carry names no other module uses.
//!
//! Against the library: the scenario loader, the policies' specs, the
//! run modes and their agreement, recovery, determinism. Against the
//! real `surveil` binary, which cargo builds for these tests (with their
//! profile and features) and names in `CARGO_BIN_EXE_surveil`: the
//! command line, bad input, sweeps, the runtime's signals and leftovers,
//! traces and the browser pages, and the zenoh commands.

mod busy_agents;
mod common;
mod detection;
mod determinism;
mod endurance;
mod endurance_input;
mod every_nan;
mod fleet_priorities;
mod fuzz_regressions;
mod health;
mod modes;
mod mrp_default;
mod path_memory;
mod policy_ranking;
mod policy_spec;
mod policy_spec_toml;
mod processes;
mod recovery;
mod scenario_errors;
mod sensing_rules;
#[cfg(feature = "zenoh")]
mod zenoh;

mod bad_arguments;
mod bad_input;
#[cfg(feature = "trace")]
mod browser;
mod cli;
mod cli_common;
mod runtime_cli;
mod short_run;
mod slurm;
mod sweep;
mod sweep_shards;
#[cfg(feature = "trace")]
mod trace_cli;
#[cfg(feature = "zenoh")]
mod zenoh_cli;
#[cfg(feature = "zenoh")]
mod zenoh_netns;
