//! Resources a run needs, checked before it starts: a scenario that would
//! need more memory than the machine has available is refused with one
//! line (`--force` runs it anyway), instead of growing until the kernel
//! kills it.
//!
//! The estimate counts what grows with the scenario: every agent's own map
//! copy and the world's true map ([`map_bytes`]: 4 bytes a cell and its
//! pyramid index, see `surveil_world::age_map`), the per-tick
//! series of every trial (kept until the summary is written: 16 bytes a
//! tick), the recorded paths of each variant's first trial (16 bytes per
//! UAV per tick), the latency samples of the concurrent modes (8 bytes a
//! tick) and in processes mode the fixed cost of each process.

use crate::lab::scenario::Scenario;
use crate::runtime::RunMode;

/// Bytes of one map copy of `grid` with its index: 4 bytes a cell (a
/// `u32` last-seen tick) and the pyramid, about 0.08 bytes a cell on a
/// square grid (more on thin ones, whose edges cut blocks).
pub fn map_bytes(grid: &surveil_world::Grid) -> u64 {
    surveil_world::AgeMap::bytes_for(grid.nx, grid.ny)
}
/// Bytes per tick of one trial's series (max age and mean age).
pub const SERIES_BYTES_PER_TICK: u64 = 16;
/// Bytes per tick of the latency samples the concurrent modes keep while
/// a trial runs.
pub const LATENCY_BYTES_PER_TICK: u64 = 8;
/// Resident memory of one child process before its map: the binary, the
/// iceoryx2 segments it maps, its stacks. About 16 MB was measured for an
/// agent of a 25×25 run.
pub const PROCESS_BYTES: u64 = 16 << 20;

/// What a run is estimated to need.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Estimate {
    /// Peak bytes of all trials running at once plus everything kept.
    pub bytes: u64,
    /// Of which the map copies of the trials running at once.
    pub maps: u64,
}

/// Why a run was refused before it started.
#[derive(Debug, thiserror::Error)]
pub enum ResourceError {
    /// The estimate exceeds the memory available.
    #[error(
        "{scenario}: field `uav.count` = {uavs}: the run needs about {} of memory ({} in map copies: {cells} cells × ({uavs} UAVs + the world) × {trials} trial(s) at once), more than the {} available; use --force to run anyway",
        gib(*needed), gib(*maps), gib(*available)
    )]
    Memory {
        scenario: String,
        needed: u64,
        maps: u64,
        available: u64,
        cells: usize,
        uavs: u32,
        trials: u64,
    },
}

fn gib(b: u64) -> String {
    format!("{:.1} GB", b as f64 / 1e9)
}

/// The estimate for `trials` trials of each variant, `parallel` of them
/// at once, in `mode`.
pub fn estimate(sc: &Scenario, trials: u32, parallel: usize, mode: RunMode) -> Estimate {
    let grid = sc.grid();
    let uavs = sc.uav.count as u64;
    let ticks = sc.ticks.max(0) as u64;
    let jobs = trials as u64 * sc.variants().len() as u64;
    let at_once = (parallel as u64).clamp(1, jobs.max(1));
    let maps = at_once
        .saturating_mul(uavs + 1)
        .saturating_mul(map_bytes(&grid));
    let series = jobs
        .saturating_mul(ticks)
        .saturating_mul(SERIES_BYTES_PER_TICK);
    let paths = (sc.variants().len() as u64)
        .saturating_mul(uavs)
        .saturating_mul(ticks)
        .saturating_mul(16);
    let processes = match mode {
        RunMode::Processes | RunMode::Zenoh => at_once
            .saturating_mul(uavs + 1)
            .saturating_mul(PROCESS_BYTES),
        _ => 0,
    };
    let latency = match mode {
        RunMode::Inline => 0,
        _ => at_once
            .saturating_mul(ticks)
            .saturating_mul(LATENCY_BYTES_PER_TICK),
    };
    Estimate {
        bytes: maps
            .saturating_add(series)
            .saturating_add(paths)
            .saturating_add(processes)
            .saturating_add(latency),
        maps,
    }
}

/// The memory a run may use, in bytes: `MemAvailable` from
/// `/proc/meminfo`, capped by [`crate::env::MEMORY_LIMIT`]; `None` where neither
/// is known.
pub fn available_memory() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| {
            let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
            let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kib * 1024)
        });
    // A malformed value is refused by `env::check` at start-up.
    let cap = crate::env::memory_limit().ok().flatten();
    match (meminfo, cap) {
        (Some(m), Some(c)) => Some(m.min(c)),
        (m, c) => m.or(c),
    }
}

/// Refuses a run whose estimate exceeds `available` bytes; `name` (the
/// scenario file, or its name) starts the message.
pub fn check_memory(
    sc: &Scenario,
    name: &str,
    trials: u32,
    parallel: usize,
    mode: RunMode,
    available: Option<u64>,
) -> Result<(), ResourceError> {
    let e = estimate(sc, trials, parallel, mode);
    match available {
        Some(avail) if e.bytes > avail => Err(ResourceError::Memory {
            scenario: name.to_owned(),
            needed: e.bytes,
            maps: e.maps,
            available: avail,
            cells: sc.grid().len(),
            uavs: sc.uav.count,
            trials: (parallel as u64).clamp(1, trials as u64 * sc.variants().len() as u64),
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn sc(cells_across: u32, uavs: u32, ticks: u64) -> Scenario {
        let text = format!(
            "ticks = {ticks}\n[area]\nwidth = {cells_across}\nheight = {cells_across}\nr_sensor = 0.5\n[uav]\ncount = {uavs}\nspeed = 1.0\n[policy]\npolicy = \"target\"\n"
        );
        Scenario::parse(&text, Path::new("m.toml")).unwrap()
    }

    #[test]
    fn maps_dominate_a_large_swarm_and_are_refused_beyond_memory() {
        let s = sc(334, 1000, 100); // 111 556 cells
        let e = estimate(&s, 1, 1, RunMode::Inline);
        let grid = surveil_world::Grid::new(334, 334, 1.0);
        assert_eq!(e.maps, 1001 * map_bytes(&grid));
        assert!(e.maps > 1001 * 111_556 * 4);
        let err = check_memory(&s, "m", 1, 1, RunMode::Inline, Some(1 << 28)).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("--force") && msg.contains("111556 cells"),
            "{msg}"
        );
        assert!(check_memory(&s, "m", 1, 1, RunMode::Inline, Some(1 << 40)).is_ok());
        assert!(check_memory(&s, "m", 1, 1, RunMode::Inline, None).is_ok());
    }

    /// The estimate of a map copy is what a map takes.
    #[test]
    fn map_bytes_cover_the_cells_and_their_index() {
        for (nx, ny) in [(1, 1), (25, 25), (333, 777), (1000, 1000), (4097, 3)] {
            let grid = surveil_world::Grid::new(nx, ny, 1.0);
            let m = surveil_world::AgeMap::for_grid(&grid);
            let real = m.stored().len() as u64 * 4 + m.pyramid().bytes();
            assert_eq!(map_bytes(&grid), real, "{nx}x{ny}");
        }
    }

    #[test]
    fn long_runs_count_their_series() {
        let s = sc(5, 1, 1_000_000);
        let e = estimate(&s, 50, 2, RunMode::Inline);
        assert!(e.bytes >= 50 * 1_000_000 * SERIES_BYTES_PER_TICK);
    }
}
