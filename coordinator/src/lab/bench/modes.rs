//! Ticks per second of the concurrent run modes (threads, processes and,
//! with the `zenoh` feature, zenoh) for 3 and 10 agents on a small work,
//! where the messaging dominates the tick: the lockstep loop only (the
//! world's own `run_ms`), not process start-up. Each run is checked
//! against inline mode on the spot, as the pruned search is against the
//! plain scan.

use super::Work;
use crate::runtime::{RunMode, TrialOutcome, inline, run_trial};
use std::io::Write;

/// The modes timed, in table order (zenoh only in a binary built with it).
pub const MODES: &[RunMode] = &[RunMode::Threads, RunMode::Processes, RunMode::Zenoh];

/// The swarm sizes timed.
pub const SIZES: [u32; 2] = [3, 10];

/// One timed mode run.
#[derive(Clone, Debug)]
pub struct ModeRow {
    pub mode: RunMode,
    pub uavs: u32,
    pub ticks: i64,
    pub ticks_per_s: f64,
    /// Same series, metrics, paths and events as inline mode.
    pub identical: bool,
}

fn same(a: &TrialOutcome, b: &TrialOutcome) -> bool {
    let key = |o: &TrialOutcome| {
        serde_json::to_string(&(&o.series, &o.metrics, &o.paths, &o.events)).unwrap_or_default()
    };
    key(a) == key(b)
}

/// Times every mode of [`MODES`] for every size of [`SIZES`] up to
/// `max_uavs`, printing a line each.
pub fn run(
    quick: bool,
    max_uavs: Option<u32>,
    out: &mut dyn Write,
) -> anyhow::Result<Vec<ModeRow>> {
    let ticks = if quick { 100 } else { 1000 };
    writeln!(
        out,
        "\n{:<26} {:>6} {:>10} {:>14}  outcome",
        "mode (25x25, target)", "uavs", "ticks", "lockstep tick/s"
    )?;
    let mut rows = vec![];
    for &uavs in SIZES.iter().filter(|&&n| max_uavs.is_none_or(|m| n <= m)) {
        let work = Work {
            side: 25,
            uavs,
            policy: "target",
            ticks,
            plain: false,
        };
        let sc = work.scenario();
        let mut setup = sc.trial(&sc.variants()[0], sc.seed, 0);
        setup.record_paths = Some(usize::MAX);
        let reference = inline::try_run_trial(&setup)?;
        // Zenoh when built in (a binary without it says so elsewhere).
        for &mode in MODES
            .iter()
            .filter(|&&m| m != RunMode::Zenoh || crate::runtime::zenoh::BUILT)
        {
            let outcome = run_trial(mode, &setup)?;
            let row = ModeRow {
                mode,
                uavs,
                ticks,
                ticks_per_s: ticks as f64 / (outcome.timing.run_ms / 1e3).max(1e-12),
                identical: same(&outcome, &reference),
            };
            let name = format!("{mode:?}").to_lowercase();
            let verdict = if row.identical {
                "identical to inline"
            } else {
                "DIFFERENT from inline"
            };
            writeln!(
                out,
                "{name:<26} {uavs:>6} {ticks:>10} {:>14.0}  {verdict}",
                row.ticks_per_s
            )?;
            rows.push(row);
        }
    }
    Ok(rows)
}
