//! `surveil-coordinator`: the runtime around the sans-IO world and agents.
//! Scenario files, run modes, experiments, outputs and plots live here;
//! the `surveil` binary is a thin CLI over this library.

pub mod bench;
pub mod catalog;
pub mod experiment;
pub mod limits;
pub mod output;
pub mod plot;
pub mod progress;
pub mod recovery;
pub mod replay;
pub mod report;
pub mod reproduce;
pub mod run;
pub mod scenario;
pub mod sweep;
pub mod trace;
pub mod transport;
pub mod tune;
pub mod weights;

/// Whether an error is the user's input (a bad scenario, a value the
/// machine cannot hold, an unknown name): the CLI exits with 2 for these,
/// 1 for everything else.
pub fn is_input_error(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<scenario::ScenarioLoadError>()
            || c.is::<limits::ResourceError>()
            || c.is::<reproduce::UnknownExperiment>()
            || c.is::<tune::TuneError>()
            || c.is::<sweep::SweepError>()
            || c.is::<sweep::set::SetError>()
            || c.is::<trace::TraceLimitError>()
            || c.is::<trace::TraceRefused>()
            || c.is::<trace::TraceError>()
            || refused(c)
    })
}

/// A world refused an agent (scenario hash, protocol version, UAV id).
#[cfg(feature = "zenoh")]
fn refused(c: &(dyn std::error::Error + 'static)) -> bool {
    c.is::<run::zenoh::JoinRefused>()
}

#[cfg(not(feature = "zenoh"))]
fn refused(_: &(dyn std::error::Error + 'static)) -> bool {
    false
}
