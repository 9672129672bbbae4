//! `surveil sweep` through the real binary: the files it writes, the same
//! bytes whatever the thread count, an interrupted sweep resumed to the
//! same bytes, refusals (exit code 2, one line, nothing written), and a
//! study file.

use crate::cli_common::*;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn surveil(args: &[&str]) -> Output {
    Command::new(surveil_bin())
        .args(args)
        .output()
        .expect("surveil runs")
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "{:?}: {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn sweep_writes_its_files_and_repeats_them_across_thread_counts() {
    let dir = scratch("sweep-threads");
    let file = scenario(&dir, 200, "");
    let mut outs = vec![];
    for threads in ["1", "2"] {
        let out = dir.join(format!("out{threads}"));
        let o = surveil(&[
            "sweep",
            file.to_str().unwrap(),
            "--set",
            "uav.count=2,3",
            "--set",
            "failures=[],[{uav=1,tick=100,kind=\"crash\"}]",
            "--trials",
            "2",
            "--threads",
            threads,
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        ok(&o);
        let table = String::from_utf8_lossy(&o.stdout);
        assert!(
            table.contains("uav.count") && table.contains("target"),
            "{table}"
        );
        for f in [
            "sweep.json",
            "sweep.csv",
            "worst_age.png",
            "worst_age.svg",
            "manifest.json",
        ] {
            assert!(out.join(f).exists(), "{f} missing");
        }
        outs.push(out);
    }
    for f in ["sweep.json", "sweep.csv"] {
        assert_eq!(
            read(&outs[0].join(f)),
            read(&outs[1].join(f)),
            "{f} differs"
        );
    }
    let v: serde_json::Value = serde_json::from_slice(&read(&outs[0].join("sweep.json"))).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    assert_eq!(points[2]["values"]["uav.count"], 3);
    let var = &points[1]["variants"][0];
    assert_eq!(var["name"], "target");
    assert_eq!(var["trials"], 2);
    for k in [
        "worst_age_mean",
        "worst_age_std",
        "worst_age_min",
        "worst_age_max",
        "lower_bound",
        "ratio",
    ] {
        assert!(var[k].is_number(), "{k}: {var}");
    }
    // Points with a planned crash carry its recovery, the others none.
    assert_eq!(var["recovery"][0]["event"], "UAV 1 crash");
    assert!(points[0]["variants"][0].get("recovery").is_none());
    let csv = String::from_utf8(read(&outs[0].join("sweep.csv"))).unwrap();
    let head = csv.lines().next().unwrap();
    assert!(
        head.starts_with("uav.count,failures,variant,trials,worst_age_mean,"),
        "{head}"
    );
    assert!(head.contains("recovery[0].recovered"), "{head}");
    assert_eq!(csv.lines().count(), 5, "{csv}");
    // An inline table in a cell is quoted, so the row keeps its columns.
    assert!(csv.contains("\"[{\"\"kind\"\""), "{csv}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The arguments of a four-point sweep, one point at a time.
fn four_points<'a>(file: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        file,
        "--set",
        "ticks=100,150,200,250",
        "--threads",
        "1",
        "--quiet",
        "--out",
        out,
    ]
}

/// The sweep is interrupted where the test chooses, not after a sleep:
/// the hook `SURVEIL_TEST_SWEEP_HOLD=2` makes it hold after its second
/// saved point and say so, and the test sends SIGTERM then. So exactly
/// two points are saved on any machine, and resuming runs the other two.
#[test]
fn an_interrupted_sweep_resumes_to_the_same_bytes() {
    let dir = scratch("sweep-resume");
    let file = scenario(&dir, 200, "");
    let (full, cut) = (dir.join("full"), dir.join("cut"));
    let (file, full_s, cut_s) = (
        file.to_str().unwrap(),
        full.to_str().unwrap(),
        cut.to_str().unwrap(),
    );
    ok(&surveil(&four_points(file, full_s)));

    let mut child = Command::new(surveil_bin())
        .args(four_points(file, cut_s))
        .env("SURVEIL_TEST_SWEEP_HOLD", "2")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        use std::io::BufRead;
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            let _ = tx.send(line);
        }
    });
    let until = std::time::Instant::now() + std::time::Duration::from_secs(120);
    loop {
        let left = until.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(line) if line.contains("holding after 2 saved point(s)") => break,
            Ok(_) => {}
            Err(e) => {
                let _ = child.kill();
                panic!("the sweep never held after 2 points: {e}");
            }
        }
    }
    // SIGTERM rather than SIGINT: a shell that starts the tests in the
    // background (a CI script, `cmd &`) sets SIGINT to ignored, and the
    // child inherits that; SIGTERM ends the sweep there as well.
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    assert!(kill.unwrap().success());
    let until = std::time::Instant::now() + std::time::Duration::from_secs(60);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if std::time::Instant::now() > until {
            let _ = child.kill();
            panic!("the sweep did not end within 60 s of SIGTERM");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    assert!(!status.success(), "SIGTERM ends a sweep");
    assert!(!cut.join("sweep.json").exists());
    let saved = std::fs::read_dir(cut.join("points")).unwrap().flatten();
    let saved = saved
        .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
        .count();
    assert_eq!(saved, 2, "points saved before the interruption");

    let mut args = four_points(file, cut_s);
    args.push("--resume");
    let o = surveil(&args);
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("(2 resumed)"), "{err}");
    for f in ["sweep.json", "sweep.csv"] {
        assert_eq!(read(&full.join(f)), read(&cut.join(f)), "{f} differs");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn resume_takes_saved_points_as_they_are_and_refuses_another_sweep() {
    let dir = scratch("sweep-refuse");
    let file = scenario(&dir, 200, "");
    let out = dir.join("out");
    let (file, out_s) = (file.to_str().unwrap(), out.to_str().unwrap());
    let sweep = |ticks: &str, resume: bool| {
        let mut a = vec!["sweep", file, "--set", ticks, "--quiet", "--out", out_s];
        if resume {
            a.push("--resume");
        }
        surveil(&a)
    };
    ok(&sweep("ticks=150,200,250", false));
    let whole = read(&out.join("sweep.json"));
    // A missing point before saved ones is run again and takes its place.
    let p0 = out.join("points/000.json");
    std::fs::remove_file(&p0).unwrap();
    let o = sweep("ticks=150,200,250", true);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("(2 resumed)"));
    assert_eq!(read(&out.join("sweep.json")), whole, "resumed out of order");
    // A saved point is reused, not run again: an edit of it shows.
    let text = String::from_utf8(read(&p0)).unwrap();
    let edited = text.replacen("\"worst_age_mean\": ", "\"worst_age_mean\": 1234", 1);
    std::fs::write(&p0, edited).unwrap();
    let o = sweep("ticks=150,200,250", true);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("(3 resumed)"));
    let json = String::from_utf8(read(&out.join("sweep.json"))).unwrap();
    assert!(json.contains("\"worst_age_mean\": 1234"), "{json}");

    let before = read(&out.join("sweep.json"));
    let o = sweep("ticks=150,300,250", true);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    let named = err.contains("--resume") && err.contains("ticks=150,200,250");
    assert!(named, "{err}");
    assert_eq!(
        read(&out.join("sweep.json")),
        before,
        "a refused resume wrote"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_sets_exit_2_with_one_line_and_write_nothing() {
    let dir = scratch("sweep-bad");
    let file = scenario(
        &dir,
        200,
        "[[failures]]\nuav = 2\ntick = 100\nkind = \"crash\"\n",
    );
    let out = dir.join("out");
    let f = file.to_str().unwrap();
    for (set, want) in [
        (
            "uav.count=3,0",
            vec![
                "--set uav.count=3,0, value 0",
                "scenario.toml:13",
                "`uav.count` = 0",
            ],
        ),
        (
            "uav.cout=3",
            vec!["--set uav.cout=3", "unknown field `cout`"],
        ),
        (
            "failures.4.tick=5",
            vec!["--set failures.4.tick=5", "no entry 4"],
        ),
        ("ticks", vec!["--set ticks", "PATH=V1"]),
        ("ticks=300,90", vec!["at ticks = 90", "failures[0].tick"]),
        (
            "comms.loss={model=\"iid\",rate=2}",
            vec!["comms.loss.rate", "2"],
        ),
    ] {
        let o = surveil(&["sweep", f, "--set", set, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{set}: {err}");
        for w in want {
            assert!(err.contains(w), "{set}: {err} lacks {w:?}");
        }
        assert!(!out.exists(), "{set}: output written");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_study_file_sweeps_its_scenario() {
    let dir = scratch("sweep-study");
    scenario(&dir, 200, "");
    let study = dir.join("tiny.sweep.toml");
    std::fs::write(
        &study,
        "description = \"A tiny study.\"\nscenario = \"scenario.toml\"\ntrials = 2\nset = [\"uav.start=random,corner\"]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let s = study.to_str().unwrap();
    let o = surveil(&["sweep", s, "--quiet", "--out", out.to_str().unwrap()]);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&read(&out.join("sweep.json"))).unwrap();
    assert_eq!(v["scenario"], "tiny");
    assert_eq!(v["points"][1]["values"]["uav.start"], "corner");
    assert_eq!(v["points"][1]["variants"][0]["trials"], 2);
    assert!(out.join("worst_age.svg").exists());
    let o = surveil(&[
        "sweep",
        s,
        "--set",
        "ticks=5",
        "--out",
        dir.join("o2").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}
