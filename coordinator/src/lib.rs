//! `surveil-coordinator`: the runtime around the sans-IO world and agents.
//! Scenario files, run modes, experiments, outputs and plots live here;
//! the `surveil` binary is a thin CLI over this library.

pub mod catalog;
pub mod experiment;
pub mod output;
pub mod plot;
pub mod run;
pub mod scenario;
pub mod transport;
pub mod tune;
pub mod weights;
