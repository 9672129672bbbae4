//! How big a trace will be, estimated before the run, and the refusal
//! of one past the limit (as [`crate::lab::limits`] refuses a run that would
//! not fit in memory).
//!
//! The estimate counts the columns' raw bytes, rows times row width:
//! compression only makes the files smaller (a Table 1 trial's are about
//! a fifth of it), so it is an upper bound of what is written, and also
//! what one trial's trace holds in memory until it is written.
//! Rows: a UAV a tick in `uavs` (and in `beliefs`, inline); in
//! `sightings` about `V/c` a UAV a tick (one credit per cell crossed),
//! plus the start cells; in `learned` about two a sighting per followed
//! agent (a cell is raised when it is first reported and again when its
//! credit lands); `initial` a cell each with random initial ages.

use crate::lab::scenario::trace_spec::BeliefMaps;
use crate::lab::scenario::{AgesKind, Scenario};
use crate::runtime::RunMode;

/// Raw bytes of one row of each table (its columns' widths plus the
/// variant and trial columns' share after dictionary encoding, 4 bytes).
pub const UAV_ROW: u64 = 66;
pub const SIGHTING_ROW: u64 = 32;
pub const TICK_ROW: u64 = 36;
pub const BELIEF_ROW: u64 = 24;
pub const LEARNED_ROW: u64 = 28;
pub const INITIAL_ROW: u64 = 16;

/// The estimated bytes of the whole trace and of its largest trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TraceEstimate {
    pub total: u64,
    pub per_trial: u64,
}

/// The estimate for `trials` trials of every variant of `sc` in `mode`,
/// following the belief maps of `beliefs`.
pub fn estimate_bytes(
    sc: &Scenario,
    trials: u32,
    mode: RunMode,
    beliefs: &BeliefMaps,
) -> TraceEstimate {
    let grid = sc.grid();
    let ticks = sc.ticks.max(0) as u64;
    let uavs = sc.uav.count as u64;
    let cells_per_tick: f64 = sc.speeds().iter().map(|v| v / grid.cell).sum();
    let sightings = (ticks as f64 * cells_per_tick).ceil() as u64 + uavs;
    let mut per_trial = ticks * TICK_ROW + ticks * uavs * UAV_ROW + sightings * SIGHTING_ROW;
    if sc.ages.initial == AgesKind::Random {
        per_trial += grid.len() as u64 * INITIAL_ROW;
    }
    if mode == RunMode::Inline {
        let mapped = beliefs.uavs(sc.uav.count).len() as u64;
        per_trial += ticks * uavs * BELIEF_ROW + mapped * 2 * sightings * LEARNED_ROW;
    }
    let jobs = trials as u64 * sc.variants().len() as u64;
    TraceEstimate {
        total: per_trial.saturating_mul(jobs),
        per_trial,
    }
}

/// A trace refused before the run.
#[derive(Debug, thiserror::Error)]
#[error(
    "{scenario}: field `trace` = on: the trace needs about {} ({jobs} trial(s) × {ticks} ticks × {uavs} UAVs{maps}), more than the {} {limit_is}; use --force to write it anyway, or --trace-beliefs none",
    gb(*needed), gb(*limit)
)]
pub struct TraceLimitError {
    pub scenario: String,
    pub needed: u64,
    pub limit: u64,
    /// What the limit is ("free in DIR", or the environment variable).
    pub limit_is: String,
    pub jobs: u64,
    pub ticks: i64,
    pub uavs: u32,
    /// ", belief maps of N agents" when any.
    pub maps: String,
}

fn gb(b: u64) -> String {
    format!("{:.1} GB", b as f64 / 1e9)
}

/// Bytes free for an unprivileged user on the file system holding `dir`
/// (or its nearest existing parent); `None` when unknown.
pub fn free_bytes(dir: &std::path::Path) -> Option<u64> {
    let free = |d: &std::path::Path| {
        let s = nix::sys::statvfs::statvfs(d).ok()?;
        Some(s.blocks_available().saturating_mul(s.fragment_size()))
    };
    let mut at = Some(dir);
    while let Some(d) = at {
        if d.exists() {
            return free(d);
        }
        at = d.parent().filter(|p| !p.as_os_str().is_empty());
    }
    free(std::path::Path::new("."))
}

/// Refuses a trace whose estimate exceeds the limit: [`crate::env::TRACE_LIMIT`]
/// if set, else the free space where `out` is.
pub fn check_size(
    sc: &Scenario,
    name: &str,
    trials: u32,
    mode: RunMode,
    beliefs: &BeliefMaps,
    out: &std::path::Path,
) -> Result<TraceEstimate, TraceLimitError> {
    let e = estimate_bytes(sc, trials, mode, beliefs);
    // Checked at start-up (`env::check`), so a bad value never gets here.
    let env = crate::env::trace_limit().ok().flatten();
    let (limit, limit_is) = match env {
        Some(l) => (Some(l), format!("limit {} sets", crate::env::TRACE_LIMIT)),
        None => (free_bytes(out), format!("free at {}", out.display())),
    };
    match limit {
        Some(limit) if e.total > limit => {
            let mapped = match mode {
                RunMode::Inline => beliefs.uavs(sc.uav.count).len(),
                _ => 0,
            };
            Err(TraceLimitError {
                scenario: name.to_owned(),
                needed: e.total,
                limit,
                limit_is,
                jobs: trials as u64 * sc.variants().len() as u64,
                ticks: sc.ticks,
                uavs: sc.uav.count,
                maps: match mapped {
                    0 => String::new(),
                    n => format!(", belief maps of {n} agent(s)"),
                },
            })
        }
        _ => Ok(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn sc(uavs: u32, ticks: i64) -> Scenario {
        let text = format!(
            "ticks = {ticks}\n[area]\nr_sensor = 0.02\n[uav]\ncount = {uavs}\nspeed = 0.04\n[policy]\npolicy = \"target\"\n"
        );
        Scenario::parse(&text, Path::new("t.toml")).unwrap()
    }

    /// More UAVs, ticks, trials or belief maps: a larger estimate; off
    /// the inline mode no belief is counted.
    #[test]
    fn the_estimate_grows_with_what_is_recorded() {
        let all = BeliefMaps::parse("all").unwrap();
        let none = BeliefMaps::parse("none").unwrap();
        let e = |u, t, n, m, b: &BeliefMaps| estimate_bytes(&sc(u, t), n, m, b).total;
        let base = e(5, 1000, 2, RunMode::Inline, &all);
        assert!(e(10, 1000, 2, RunMode::Inline, &all) > base);
        assert!(e(5, 2000, 2, RunMode::Inline, &all) > base);
        assert_eq!(e(5, 1000, 4, RunMode::Inline, &all), 2 * base);
        assert!(e(5, 1000, 2, RunMode::Inline, &none) < base);
        assert_eq!(
            e(5, 1000, 2, RunMode::Threads, &all),
            e(5, 1000, 2, RunMode::Threads, &none)
        );
        // One UAV a cell a tick: a tick row, a UAV row, one sighting.
        let one = estimate_bytes(&sc(1, 1000), 1, RunMode::Threads, &none);
        assert_eq!(
            one.per_trial,
            1000 * (TICK_ROW + UAV_ROW + SIGHTING_ROW) + SIGHTING_ROW
        );
    }
}
