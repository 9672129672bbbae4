//! `surveil bench`: ticks per second of whole lockstep trials (world and
//! every agent, inline mode, on the calling thread) for the standard
//! works, each run twice: with the pruned search of
//! `surveil_agents::search` and with the plain scan of every cell, the
//! built-in baseline. Both runs must make identical decisions, which the
//! bench checks on the spot: the per-tick max and mean ages and every
//! UAV's end-of-tick position must agree bit for bit. It also reports the
//! peak memory per map copy per cell, and (with `--numpy`) runs the
//! numpy implementation of the same model beside the Rust one
//! ([`numpy`]), and times the concurrent run modes for 3 and 10 agents
//! ([`modes`]).
//!
//! A run is timed from building its world and agents to its last tick.

pub mod modes;
pub mod numpy;

use crate::lab::scenario::Scenario;
use crate::runtime::TrialOutcome;
use crate::runtime::inline;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;
use surveil_agents::search::SearchMode;

/// One standard work: a square of `side × side` cells on the unit square,
/// `uavs` UAVs at one cell per tick from random starts, one policy.
#[derive(Clone, Debug)]
pub struct Work {
    pub side: u32,
    pub uavs: u32,
    /// `target` or `mrp` (analytic weights, straight-line distance).
    pub policy: &'static str,
    pub ticks: i64,
    /// Whether the plain scan is run too (it is out of reach for a
    /// thousand UAVs on a million cells: ~10¹² distance terms a tick).
    pub plain: bool,
}

impl Work {
    pub fn label(&self) -> String {
        let s = self.side;
        let u = if self.uavs == 1 { "UAV" } else { "UAVs" };
        format!("{s}x{s}, {} {u}, {}", self.uavs, self.policy)
    }

    /// The scenario of this work.
    pub fn scenario(&self) -> Scenario {
        let cell = 1.0 / self.side as f64;
        let text = format!(
            "seed = 2008\ntrials = 1\nticks = {}\nwarmup = 0\n[area]\nr_sensor = {}\n[uav]\ncount = {}\nspeed = {cell}\nstart = \"random\"\n[policy]\npolicy = \"{}\"\n",
            self.ticks,
            cell / 2.0,
            self.uavs,
            self.policy
        );
        Scenario::parse(&text, Path::new("bench.toml")).expect("bench scenarios are valid")
    }
}

/// The works `surveil bench` runs, smallest first (so the peak memory read
/// at the end is the largest work's).
pub fn works(quick: bool) -> Vec<Work> {
    let q = |full: i64, short: i64| if quick { short } else { full };
    let w = |side, uavs, policy, ticks, plain| Work {
        side,
        uavs,
        policy,
        ticks,
        plain,
    };
    vec![
        w(25, 1, "target", q(4000, 1000), true),
        w(25, 1, "mrp", q(4000, 1000), true),
        w(25, 10, "target", q(4000, 1000), true),
        w(25, 10, "mrp", q(4000, 1000), true),
        w(1000, 1, "target", q(3000, 300), true),
        w(1000, 10, "mrp", q(30, 10), true),
        w(1000, 1000, "target", q(100, 5), false),
        w(1000, 1000, "mrp", q(100, 5), false),
    ]
}

/// What `surveil bench` was asked.
#[derive(Clone, Debug, Default)]
pub struct BenchOptions {
    /// Fewer ticks per work (a smoke test, not a measurement).
    pub quick: bool,
    /// Also run the numpy baseline (needs `python3` with numpy).
    pub numpy: bool,
    /// The numpy script (default `experiments/baselines/numpy_mrp.py`).
    pub numpy_script: Option<PathBuf>,
    /// Skip the works with more than this many UAVs.
    pub max_uavs: Option<u32>,
    /// Skip the run-mode table ([`modes`]).
    pub no_modes: bool,
}

/// One timed run.
#[derive(Clone, Debug)]
pub struct Timed {
    /// Wall time.
    pub seconds: f64,
    /// CPU time of the running thread (the run is single-threaded): what
    /// a loaded machine does not inflate as much as the wall time.
    pub cpu_seconds: f64,
    pub outcome: TrialOutcome,
}

/// CPU time of the calling thread, in seconds.
pub fn thread_cpu_seconds() -> f64 {
    use nix::time::{ClockId, clock_gettime};
    clock_gettime(ClockId::CLOCK_THREAD_CPUTIME_ID)
        .map(|t| t.tv_sec() as f64 + t.tv_nsec() as f64 * 1e-9)
        .unwrap_or(f64::NAN)
}

impl Timed {
    pub fn ticks_per_s(&self, ticks: i64) -> f64 {
        ticks as f64 / self.seconds.max(1e-12)
    }
}

/// Runs one trial of `sc`'s only variant with `search`, timing the loop.
pub fn time_run(sc: &Scenario, search: SearchMode) -> Timed {
    let v = &sc.variants()[0];
    let v = sc.variant_with(&v.name, &v.policy.clone().with_search(search));
    let mut setup = sc.trial(&v, sc.seed, 0);
    setup.record_paths = Some(usize::MAX);
    let (start, cpu) = (Instant::now(), thread_cpu_seconds());
    let outcome = inline::try_run_trial(&setup).expect("no failures planned");
    Timed {
        seconds: start.elapsed().as_secs_f64(),
        cpu_seconds: thread_cpu_seconds() - cpu,
        outcome,
    }
}

/// The first tick at which two runs differ (in max age, mean age or any
/// UAV's position), or `None` when they are identical.
pub fn first_difference(a: &TrialOutcome, b: &TrialOutcome) -> Option<usize> {
    let (sa, sb) = (&a.series, &b.series);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let ticks = sa.max_age.len().max(sb.max_age.len());
    let (ma, mb) = (bits(&sa.mean_age), bits(&sb.mean_age));
    let pos = |o: &TrialOutcome, t: usize| -> Vec<(u64, u64)> {
        o.paths
            .iter()
            .flatten()
            .map(|p| p.at(t).map_or((0, 0), |q| (q.x.to_bits(), q.y.to_bits())))
            .collect()
    };
    (0..ticks).find(|&t| {
        sa.max_age.get(t) != sb.max_age.get(t)
            || ma.get(t) != mb.get(t)
            || pos(a, t + 1) != pos(b, t + 1)
    })
}

/// A finished work.
#[derive(Clone, Debug)]
pub struct Row {
    pub work: Work,
    pub pruned: Timed,
    pub plain: Option<Timed>,
}

impl Row {
    pub fn identical(&self) -> Option<bool> {
        self.plain
            .as_ref()
            .map(|p| first_difference(&self.pruned.outcome, &p.outcome).is_none())
    }
}

/// Peak resident memory of this process so far (`VmHWM`), in bytes.
pub fn peak_rss() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Bytes one map copy of a `side × side` grid takes, by accounting: the
/// cells and the pyramid's nodes.
pub fn map_bytes(side: u32) -> u64 {
    surveil_world::AgeMap::bytes_for(side, side)
}

/// What `surveil bench` measured.
#[derive(Clone, Debug)]
pub struct Report {
    pub rows: Vec<Row>,
    pub modes: Vec<modes::ModeRow>,
}

/// Runs the works, printing a line per work as it finishes, then the
/// run-mode table.
pub fn run(opts: &BenchOptions, out: &mut dyn Write) -> anyhow::Result<Report> {
    let rows = run_works(opts, out)?;
    let modes = match opts.no_modes {
        true => vec![],
        false => modes::run(opts.quick, opts.max_uavs, out)?,
    };
    Ok(Report { rows, modes })
}

fn run_works(opts: &BenchOptions, out: &mut dyn Write) -> anyhow::Result<Vec<Row>> {
    writeln!(
        out,
        "{:<26} {:>6} {:>14} {:>14} {:>9}  decisions",
        "work", "ticks", "pruned tick/s", "plain tick/s", "speed-up"
    )?;
    let mut rows = vec![];
    for work in works(opts.quick) {
        if opts.max_uavs.is_some_and(|m| work.uavs > m) {
            continue;
        }
        let sc = work.scenario();
        let pruned = time_run(&sc, SearchMode::Pruned);
        let plain = work.plain.then(|| time_run(&sc, SearchMode::Plain));
        let row = Row {
            work,
            pruned,
            plain,
        };
        writeln!(out, "{}", line(&row))?;
        rows.push(row);
    }
    if let Some(big) = rows
        .iter()
        .max_by_key(|r| r.work.uavs as u64 * r.work.side as u64)
    {
        let cells = big.work.side as u64 * big.work.side as u64;
        let copies = big.work.uavs as u64 + 1;
        let per = map_bytes(big.work.side) as f64 / cells as f64;
        write!(
            out,
            "memory: one map copy {per:.3} bytes a cell by accounting ({} x {} cells)",
            big.work.side, big.work.side
        )?;
        match peak_rss() {
            Some(hwm) => writeln!(
                out,
                "; peak RSS {:.0} MB over {copies} copies = {:.2} bytes a cell a copy, everything included",
                hwm as f64 / 1e6,
                hwm as f64 / (cells * copies) as f64
            )?,
            None => writeln!(out)?,
        }
    }
    if opts.numpy {
        numpy::compare(opts, out)?;
    }
    Ok(rows)
}

fn line(r: &Row) -> String {
    let t = r.work.ticks;
    let fast = r.pruned.ticks_per_s(t);
    let (slow, ratio) = match &r.plain {
        Some(p) => (
            format!("{:.0}", p.ticks_per_s(t)),
            format!("{:.1}x", p.seconds / r.pruned.seconds.max(1e-12)),
        ),
        None => ("-".into(), "-".into()),
    };
    let same = match (&r.plain, r.identical()) {
        (Some(p), Some(false)) => format!(
            "DIFFERENT from tick {}",
            first_difference(&r.pruned.outcome, &p.outcome).unwrap_or(0) + 1
        ),
        (_, Some(true)) => "identical".into(),
        _ => "(no plain run)".into(),
    };
    format!(
        "{:<26} {t:>6} {fast:>14.0} {slow:>14} {ratio:>9}  {same}",
        r.work.label()
    )
}
