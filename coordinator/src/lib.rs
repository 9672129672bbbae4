//! `surveil-coordinator`: the runtime around the sans-IO world and agents,
//! in three floors whose imports only point down:
//! - [`cli`]: the `surveil` command line (the binary is a thin caller);
//! - [`lab`]: scenarios, experiments, sweeps, tuning, traces, reports, plots;
//! - [`runtime`]: run modes and transports, which run one trial's setup;
//!
//! and small bottom modules every floor may use: [`env`], [`files`],
//! [`progress`]. The README's *Layout* section maps them file by file.

pub mod cli;
pub mod env;
pub mod files;
pub mod lab;
pub mod progress;
pub mod runtime;
