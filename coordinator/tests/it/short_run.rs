//! A run shorter than the bound its ratio is of: warned about on stderr,
//! marked in the table and in `summary.json` (the 100-UAV trace scenario
//! printed "ratio 0.100" against a bound of 10 000 without a word).

use crate::cli_common::{scenario, scratch, surveil_bin};
use std::process::Command;

/// 3 UAVs on 100 cells of side 0.1 at speed 0.1 (dwell rule): bound
/// 33.3 ticks. 20 ticks cannot reach it; 40 can.
#[test]
fn a_run_shorter_than_its_bound_marks_its_ratio_as_not_a_result() {
    let dir = scratch("short-run");
    let run = |ticks: u32| {
        let sc = scenario(&dir, ticks, "");
        let out = dir.join(format!("out-{ticks}"));
        let o = Command::new(surveil_bin())
            .args(["run", "--quiet"])
            .arg(&sc)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("surveil runs");
        assert!(o.status.success(), "{o:?}");
        let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary");
        (
            String::from_utf8(o.stdout).unwrap(),
            String::from_utf8(o.stderr).unwrap(),
            summary,
        )
    };
    let (stdout, stderr, summary) = run(20);
    assert!(
        stderr.contains("20 ticks are fewer than the lower bound 33.3"),
        "{stderr}"
    );
    assert!(stdout.contains("ratios not a result"), "{stdout}");
    assert!(
        summary.contains("\"ratio_not_a_result\": true"),
        "{summary}"
    );
    let (stdout, stderr, summary) = run(40);
    assert!(!stderr.contains("not a result"), "{stderr}");
    assert!(!stdout.contains("not a result"), "{stdout}");
    assert!(!summary.contains("ratio_not_a_result"), "{summary}");
    let _ = std::fs::remove_dir_all(&dir);
}
