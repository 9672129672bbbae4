//! The numpy baseline beside the Rust run: `experiments/baselines/numpy_mrp.py`
//! simulates the same model (grid, dwell sensing, kinematic motion, MRP
//! agents with their own maps and one-tick-old peer news) in straightforward
//! numpy. The bench gives it the same start poses and weights, times both,
//! and says whether their per-tick max-age series agree.
//!
//! The Rust side never needs Python: this runs only for `--numpy`.

use super::{BenchOptions, Work, time_run};
use anyhow::Context;
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use surveil_agents::search::SearchMode;

/// Runs of each side per work; the fastest counts.
const REPEATS: usize = 3;

/// The script's default place, relative to the repository root.
pub const DEFAULT_SCRIPT: &str = "experiments/baselines/numpy_mrp.py";

/// What the script reports.
#[derive(Debug, serde::Deserialize)]
pub struct NumpyRun {
    /// Wall time of its tick loop.
    pub seconds: f64,
    /// CPU time of its process over the same loop.
    pub cpu_seconds: f64,
    /// Max age per tick, index `i` = tick `i + 1`, as `surveil` records it.
    pub max_age: Vec<i64>,
}

/// Runs the script on `work` with the starts and weights the Rust run uses.
pub fn run_script(script: &PathBuf, work: &Work) -> anyhow::Result<NumpyRun> {
    let sc = work.scenario();
    let starts: Vec<[f64; 3]> = sc
        .starts(sc.seed, 0)
        .iter()
        .map(|p| [p.pos.x, p.pos.y, p.heading])
        .collect();
    let v = &sc.variants()[0];
    let w = v
        .policy
        .get::<surveil_agents::policy::MrpSpec>()
        .expect("the numpy works run MRP")
        .weights_of(0, sc.uav.speed);
    let input = serde_json::json!({
        "side": work.side,
        "cell": sc.cell_side(),
        "speed": sc.uav.speed,
        "ticks": work.ticks,
        "w0": w.w0,
        "w1": w.w1,
        "starts": starts,
    });
    let mut child = Command::new("python3")
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .context("starting python3 for the numpy baseline")?;
    child
        .stdin
        .take()
        .expect("piped stdin")
        .write_all(input.to_string().as_bytes())?;
    let out = child.wait_with_output()?;
    anyhow::ensure!(
        out.status.success(),
        "{} failed ({}); it needs numpy (`pip install numpy`)",
        script.display(),
        out.status
    );
    serde_json::from_slice(&out.stdout).context("reading the numpy baseline's output")
}

/// The numpy comparison lines of `surveil bench --numpy`.
pub fn compare(opts: &BenchOptions, out: &mut dyn Write) -> anyhow::Result<()> {
    let script = opts
        .numpy_script
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_SCRIPT));
    let ticks = if opts.quick { 500 } else { 4000 };
    for uavs in [1, 10] {
        let work = Work {
            side: 25,
            uavs,
            policy: "mrp",
            ticks,
            plain: false,
        };
        // Each side REPEATS times, interleaved, the fastest of each kept:
        // a shared machine only ever slows a run down.
        let (mut np_s, mut rust_s) = ([f64::INFINITY; 2], [f64::INFINITY; 2]);
        let (mut np, mut rust) = (None, None);
        for _ in 0..REPEATS {
            let n = run_script(&script, &work)?;
            np_s = [np_s[0].min(n.seconds), np_s[1].min(n.cpu_seconds)];
            let r = time_run(&work.scenario(), SearchMode::Pruned);
            rust_s = [rust_s[0].min(r.seconds), rust_s[1].min(r.cpu_seconds)];
            np.get_or_insert(n);
            rust.get_or_insert(r);
        }
        let (np, rust) = (np.expect("REPEATS ≥ 1"), rust.expect("REPEATS ≥ 1"));
        let same = np.max_age == rust.outcome.series.max_age;
        let rate = |s: f64| ticks as f64 / s.max(1e-12);
        let (np_rate, rust_rate) = (rate(np_s[0]), rate(rust_s[0]));
        writeln!(
            out,
            "numpy {}: {np_rate:.0} ticks/s; surveil {rust_rate:.0} ticks/s: {:.1}x wall, {:.1}x CPU time (fastest of {REPEATS} each); max-age series {}",
            work.label(),
            rust_rate / np_rate,
            np_s[1] / rust_s[1],
            if same {
                "identical".to_owned()
            } else {
                let t = np
                    .max_age
                    .iter()
                    .zip(&rust.outcome.series.max_age)
                    .position(|(a, b)| a != b)
                    .unwrap_or(np.max_age.len().min(rust.outcome.series.max_age.len()));
                format!("differ from tick {}", t + 1)
            }
        )?;
    }
    Ok(())
}
