//! Every bad input made outside the scenario's text (the file itself,
//! the command line, the environment), through the real binary: exit
//! code 2, one line on stderr, nothing written under `--out`, no panic.

use crate::bad_input::GOOD;
use crate::cli_common::*;
use std::process::Command;

/// One mistake made outside the scenario's text: the file itself, the
/// command line or the environment.
struct Case {
    name: &'static str,
    /// Arguments after `surveil`; `{dir}` is the test's folder, `{out}`
    /// the output folder (which must not appear).
    args: Vec<String>,
    env: Vec<(&'static str, String)>,
    want: Vec<String>,
}

/// Runs each case in inline and processes mode (where the command has a
/// mode): exit 2, one line naming what is wrong, nothing under `{out}`,
/// no panic. Every wait is bounded: a FIFO must not block the reader.
#[test]
fn every_bad_file_argument_and_variable_exits_2_with_one_line() {
    let dir = scratch("bad-args");
    let d = dir.to_str().unwrap().to_owned();
    let good = dir.join("good.toml");
    std::fs::write(&good, GOOD).unwrap();
    let fifo = dir.join("fifo.toml");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let big = dir.join("big.toml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(17 << 20)
        .unwrap();
    let a_file = dir.join("a-file");
    std::fs::write(&a_file, "keep me").unwrap();
    let not_sweep = dir.join("not-a-sweep");
    std::fs::create_dir_all(&not_sweep).unwrap();
    std::fs::write(not_sweep.join("notes.txt"), "mine").unwrap();
    let s = |x: &str| x.replace("{dir}", &d);
    let run = |file: &str| vec![s("run"), s(file), s("--quiet"), s("--out"), s("{dir}/out")];
    let sweep = |set: &str, out: &str, resume: bool| {
        let mut a = vec![
            s("sweep"),
            s("{dir}/good.toml"),
            s("--set"),
            s(set),
            s("--quiet"),
            s("--out"),
            s(out),
        ];
        if resume {
            a.push(s("--resume"));
        }
        a
    };
    let cases = vec![
        Case {
            name: "scenario is a FIFO",
            args: run("{dir}/fifo.toml"),
            env: vec![],
            want: vec![s("{dir}/fifo.toml"), s("not a regular file (a FIFO)")],
        },
        Case {
            name: "scenario is /dev/zero",
            args: run("/dev/zero"),
            env: vec![],
            want: vec![s("/dev/zero"), s("not a regular file (a device)")],
        },
        Case {
            name: "scenario is a folder",
            args: run("{dir}"),
            env: vec![],
            want: vec![s("not a regular file (a directory)")],
        },
        Case {
            name: "scenario too large",
            args: run("{dir}/big.toml"),
            env: vec![],
            want: vec![s("{dir}/big.toml"), s("larger than the 16 MiB")],
        },
        Case {
            name: "sweep of a FIFO",
            args: vec![
                s("sweep"),
                s("{dir}/fifo.toml"),
                s("--set"),
                s("ticks=50"),
                s("--out"),
                s("{dir}/out"),
            ],
            env: vec![],
            want: vec![s("{dir}/fifo.toml"), s("a FIFO")],
        },
        Case {
            name: "--out is a file",
            args: vec![
                s("run"),
                s("{dir}/good.toml"),
                s("--quiet"),
                s("--out"),
                s("{dir}/a-file"),
            ],
            env: vec![],
            want: vec![s("--out {dir}/a-file"), s("is a file, not a folder")],
        },
        Case {
            name: "--out under a file",
            args: vec![
                s("run"),
                s("{dir}/good.toml"),
                s("--quiet"),
                s("--out"),
                s("{dir}/a-file/out"),
            ],
            env: vec![],
            want: vec![s("{dir}/a-file is a file")],
        },
        Case {
            name: "--out under /proc",
            args: vec![
                s("run"),
                s("{dir}/good.toml"),
                s("--quiet"),
                s("--out"),
                s("/proc/surveil-out"),
            ],
            env: vec![],
            want: vec![
                s("--out /proc/surveil-out"),
                s("cannot create folders in /proc"),
            ],
        },
        Case {
            name: "tune --out under /proc",
            args: vec![
                s("tune"),
                s("{dir}/good.toml"),
                s("--quiet"),
                s("--out"),
                s("/proc/w.toml"),
            ],
            env: vec![],
            want: vec![s("--out /proc/w.toml"), s("cannot create folders in /proc")],
        },
        Case {
            name: "sweep --out is a file",
            args: sweep("ticks=50,60", "{dir}/a-file", false),
            env: vec![],
            want: vec![s("is a file, not a folder")],
        },
        Case {
            name: "memory limit malformed",
            args: run("{dir}/good.toml"),
            env: vec![("SURVEIL_MEMORY_LIMIT", "8GB".into())],
            want: vec![s("SURVEIL_MEMORY_LIMIT"), s("\"8GB\""), s("whole number")],
        },
        Case {
            name: "memory limit zero",
            args: run("{dir}/good.toml"),
            env: vec![("SURVEIL_MEMORY_LIMIT", "0".into())],
            want: vec![s("SURVEIL_MEMORY_LIMIT"), s("\"0\"")],
        },
        Case {
            name: "iceoryx prefix with a slash",
            args: run("{dir}/good.toml"),
            env: vec![("SURVEIL_IOX_PREFIX", "a/b".into())],
            want: vec![s("SURVEIL_IOX_PREFIX"), s("\"a/b\"")],
        },
        Case {
            name: "trace limit malformed",
            args: run("{dir}/good.toml"),
            env: vec![("SURVEIL_TRACE_LIMIT", "1e9".into())],
            want: vec![s("SURVEIL_TRACE_LIMIT"), s("\"1e9\"")],
        },
        Case {
            name: "zenoh lease malformed",
            args: run("{dir}/good.toml"),
            env: vec![("SURVEIL_ZENOH_LEASE_MS", "soon".into())],
            want: vec![s("SURVEIL_ZENOH_LEASE_MS"), s("\"soon\"")],
        },
        Case {
            name: "--set into a list the scenario lacks",
            args: sweep("comms.partitions.0.to=5,6", "{dir}/out", false),
            env: vec![],
            want: vec![
                s("comms.partitions"),
                s("not in the scenario"),
                s("no entry 0"),
                s("[[comms.partitions]]"),
            ],
        },
        Case {
            name: "--resume into a folder no sweep wrote",
            args: sweep("ticks=50,60", "{dir}/not-a-sweep", true),
            env: vec![],
            want: vec![
                s("--resume"),
                s("{dir}/not-a-sweep"),
                s("no sweep was started here"),
            ],
        },
        Case {
            name: "--resume into no folder",
            args: sweep("ticks=50,60", "{dir}/out", true),
            env: vec![],
            want: vec![s("--resume"), s("no such folder")],
        },
    ];
    let mut failures = vec![];
    for c in &cases {
        // `tune` has no run modes (it runs inline).
        let modes: &[&str] = match c.args[0].as_str() {
            "run" => &["inline", "processes"],
            "tune" => &[""],
            _ => &["inline"],
        };
        for mode in modes {
            let mut cmd = Command::new(surveil_bin());
            cmd.args(&c.args);
            if !mode.is_empty() {
                cmd.args(["--mode", mode]);
            }
            for (k, v) in &c.env {
                cmd.env(k, v);
            }
            let o = run_bounded(cmd, std::time::Duration::from_secs(60));
            let err = String::from_utf8_lossy(&o.stderr).trim_end().to_owned();
            let mut why = vec![];
            if o.status.code() != Some(2) {
                why.push(format!("exit {:?}", o.status.code()));
            }
            if err.lines().count() != 1 || err.contains("panicked") {
                why.push("not one line".into());
            }
            for w in &c.want {
                if !err.contains(w.as_str()) {
                    why.push(format!("no {w:?}"));
                }
            }
            if dir.join("out").exists() {
                why.push("wrote output".into());
                std::fs::remove_dir_all(dir.join("out")).ok();
            }
            if std::fs::read(&a_file).unwrap() != b"keep me" {
                why.push("touched a-file".into());
            }
            let mine: Vec<_> = std::fs::read_dir(&not_sweep)
                .unwrap()
                .flatten()
                .map(|e| e.file_name())
                .collect();
            if mine.len() != 1 {
                why.push(format!("wrote into not-a-sweep: {mine:?}"));
            }
            if !why.is_empty() {
                failures.push(format!("{} ({mode}): {} — {err}", c.name, why.join(", ")));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs `cmd` to its end, or kills it after `bound` (a blocked read of a
/// FIFO would otherwise hang the test for good).
fn run_bounded(mut cmd: Command, bound: std::time::Duration) -> std::process::Output {
    use std::process::Stdio;
    let child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("surveil runs");
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(bound) {
        Ok(o) => o.expect("surveil ran"),
        Err(_) => {
            let _ = Command::new("kill")
                .args(["-KILL", &pid.to_string()])
                .status();
            panic!(
                "surveil {:?} still running after {bound:?}",
                cmd.get_args().collect::<Vec<_>>()
            );
        }
    }
}
