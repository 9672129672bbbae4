//! `surveil run --trace`, `surveil replay` and `surveil report` through
//! the real binary (built with the `trace` feature): the README's
//! example run, the summary unchanged by tracing, pandas recomputing
//! every trial's worst age from the trace, and bad trace options refused
//! in one line with nothing written.

use crate::cli_common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn surveil(args: &[&str]) -> Output {
    Command::new(surveil_bin())
        .args(args)
        .current_dir(repo())
        .output()
        .expect("running surveil")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "{:?}\nstdout: {}\nstderr: {}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The Python with pandas and pyarrow that `.ci/run` makes
/// (`SURVEIL_PYTHON`), if there is one.
fn pandas_python() -> Option<PathBuf> {
    let p = PathBuf::from(std::env::var_os("SURVEIL_PYTHON")?);
    let has = Command::new(&p)
        .args(["-c", "import pandas, pyarrow"])
        .output()
        .is_ok_and(|o| o.status.success());
    has.then_some(p)
}

const CRASH: &str = "experiments/failures/table1-5-crash.toml";

#[test]
fn traced_run_replay_and_report_of_the_crash_experiment() {
    let dir = scratch("trace-crash");
    let (o, plain) = (dir.join("o"), dir.join("plain"));
    let (o_s, plain_s) = (o.to_str().unwrap(), plain.to_str().unwrap());
    ok(&surveil(&[
        "run", CRASH, "--trials", "2", "--trace", "--out", o_s, "-q",
    ]));
    ok(&surveil(&[
        "run", CRASH, "--trials", "2", "--out", plain_s, "-q",
    ]));
    let read = |d: &Path| std::fs::read(d.join("summary.json")).unwrap();
    assert_eq!(read(&o), read(&plain), "tracing changed summary.json");
    ok(&surveil(&["replay", o_s]));
    ok(&surveil(&["report", o_s]));
    let replay = std::fs::read_to_string(o.join("replay.html")).unwrap();
    assert!(replay.contains("table1-5-crash / mrp: trial 0"));
    // Self-contained: nothing is fetched from anywhere.
    for fetch in ["src=\"http", "href=\"http", "<link ", "import("] {
        assert!(!replay.contains(fetch), "the replay fetches: {fetch}");
    }
    let report = std::fs::read_to_string(o.join("report.html")).unwrap();
    assert!(report.contains("href=\"replay.html\""));
    assert!(report.contains("UAV 2 crash") && report.contains("kind = &quot;crash&quot;"));
    match pandas_python() {
        Some(py) => {
            let check = repo().join("tests/python/check_trace.py");
            let out = Command::new(py).arg(check).arg(&o).output().unwrap();
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(
                out.status.success(),
                "{text}{}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert_eq!(text.matches(": ok").count(), 4, "{text}");
        }
        None => eprintln!(
            "skipped the pandas check: SURVEIL_PYTHON names no Python with pandas and pyarrow (.ci/run makes one)"
        ),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `(case, extra arguments, scenario text or None for the crash file,
/// environment, what the one line must contain)`.
type Case = (
    &'static str,
    Vec<&'static str>,
    Option<String>,
    Vec<(&'static str, &'static str)>,
    Vec<&'static str>,
);

#[test]
fn bad_trace_options_are_refused_in_one_line_with_nothing_written() {
    let good = "seed = 1\nticks = 100\n[area]\nr_sensor = 0.1\n[uav]\ncount = 2\nspeed = 0.2\n[policy]\npolicy = \"target\"\n";
    let cases: Vec<Case> = vec![
        (
            "belief of no UAV",
            vec!["--trace", "--trace-beliefs", "7"],
            None,
            vec![],
            vec!["--trace-beliefs 7", "no such UAV"],
        ),
        (
            "belief not a list",
            vec!["--trace", "--trace-beliefs", "some"],
            None,
            vec![],
            vec!["--trace-beliefs", "some"],
        ),
        (
            "belief maps off inline",
            vec!["--trace", "--trace-beliefs", "0", "--mode", "threads"],
            None,
            vec![],
            vec!["--trace-beliefs 0", "--mode inline"],
        ),
        (
            "scenario belief of no UAV",
            vec![],
            Some(format!("{good}[trace]\nbeliefs = [0, 9]\n")),
            vec![],
            vec!["trace.beliefs", "9"],
        ),
        (
            "scenario belief twice",
            vec![],
            Some(format!("{good}[trace]\nbeliefs = [1, 1]\n")),
            vec![],
            vec!["trace.beliefs", "twice"],
        ),
        (
            "scenario unknown field",
            vec![],
            Some(format!("{good}[trace]\nbelief = \"all\"\n")),
            vec![],
            vec!["belief"],
        ),
        (
            "past the limit",
            vec!["--trace"],
            None,
            vec![("SURVEIL_TRACE_LIMIT", "1000")],
            vec!["field `trace`", "SURVEIL_TRACE_LIMIT", "--force"],
        ),
    ];
    let dir = scratch("trace-bad");
    for (case, args, text, env, want) in cases {
        let out = dir.join(format!("out-{}", case.replace(' ', "-")));
        let file = match &text {
            Some(t) => {
                let f = dir.join(format!("{}.toml", case.replace(' ', "-")));
                std::fs::write(&f, t).unwrap();
                f
            }
            None => repo().join(CRASH),
        };
        let mut cmd = Command::new(surveil_bin());
        cmd.arg("run")
            .arg(&file)
            .args(["--trials", "2", "--out"])
            .arg(&out)
            .args(&args);
        for (k, v) in &env {
            cmd.env(k, v);
        }
        let o = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{case}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{case}: {err}");
        for w in want {
            assert!(err.contains(w), "{case}: wants {w:?} in {err}");
        }
        assert!(!out.exists(), "{case}: {} was written", out.display());
    }
    // Replaying a folder without a trace names the file it looked for.
    let o = surveil(&["replay", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("manifest.json"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
