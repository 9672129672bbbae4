//! The replay and report pages in a real browser: headless Chromium (the
//! Debian `chromium` package, which `.ci/run` installs when missing),
//! driven over the DevTools protocol by `tests/browser/cdp.py` (standard
//! library Python). The tests need both and say so, and pass as skipped
//! with the reason, when either cannot be had.
//!
//! Against the trace itself (read here, not by the page): the pixels at
//! the UAVs' positions of a tick carry each UAV's colour as the plots give
//! it, the heat map changes between two ticks, the page rebuilds the true
//! max age the summary records, nothing is logged as an error, and the
//! report shows every plot of the run.

use crate::cli_common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use surveil_coordinator::lab::trace::{Manifest, read_trial};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Chromium (`SURVEIL_CHROMIUM`, else `chromium` on the path) and a
/// Python 3 for the driver, or why not.
fn browser() -> Result<(String, String), String> {
    let chromium = std::env::var("SURVEIL_CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let runs = |cmd: &str, arg: &str| {
        Command::new(cmd)
            .arg(arg)
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if !runs(&chromium, "--version") {
        return Err(format!(
            "no `{chromium}` (install the Debian chromium package; .ci/run does, or set SURVEIL_CHROMIUM)"
        ));
    }
    if !runs("python3", "--version") {
        return Err("no python3 for tests/browser/cdp.py".into());
    }
    Ok((chromium, "python3".into()))
}

/// Runs the driver's steps; its JSON answer.
fn drive(chromium: &str, python: &str, dir: &Path, steps: &Value) -> Value {
    let file = dir.join("steps.json");
    std::fs::write(&file, steps.to_string()).unwrap();
    let out = Command::new(python)
        .arg(repo().join("tests/browser/cdp.py"))
        .arg(chromium)
        .arg(&file)
        .output()
        .expect("running the driver");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    assert!(v["failed"].is_null(), "the driver failed: {}", v["failed"]);
    assert_eq!(v["errors"], Value::Array(vec![]), "the page logged errors");
    v
}

/// An RGB screenshot.
struct Shot {
    w: usize,
    rgb: Vec<[u8; 3]>,
}

impl Shot {
    fn load(path: &Path) -> Self {
        let dec = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut r = dec.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut buf).unwrap();
        let n = match info.color_type {
            png::ColorType::Rgba => 4,
            png::ColorType::Rgb => 3,
            other => panic!("screenshot colour type {other:?}"),
        };
        let rgb = buf[..info.buffer_size()]
            .chunks(n)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        Shot {
            w: info.width as usize,
            rgb,
        }
    }

    fn at(&self, x: f64, y: f64) -> [u8; 3] {
        self.rgb[y.round() as usize * self.w + x.round() as usize]
    }
}

fn hex(c: &str) -> [u8; 3] {
    let v = |i: usize| u8::from_str_radix(&c[i..i + 2], 16).unwrap();
    [v(1), v(3), v(5)]
}

fn near(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= 12)
}

fn ok(o: std::process::Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn replay_shows_the_uavs_of_the_trace_and_the_report_every_plot() {
    let (chromium, python) = match browser() {
        Ok(b) => b,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let dir = scratch("browser");
    let o = dir.join("o");
    let run = |args: &[&str]| {
        Command::new(surveil_bin())
            .args(args)
            .current_dir(repo())
            .output()
            .unwrap()
    };
    let os = o.to_str().unwrap();
    let crash = "experiments/failures/table1-5-crash.toml";
    ok(run(&[
        "run",
        crash,
        "--trials",
        "1",
        "--trace",
        "--trace-beliefs",
        "all",
        "--out",
        os,
        "-q",
    ]));
    ok(run(&["replay", os]));
    ok(run(&["report", os]));

    let (a, b) = (1500i64, 1510i64);
    let url = |t: i64| format!("file://{}#tick={t}", o.join("replay.html").display());
    let steps = serde_json::json!([
        {"viewport": [1280, 900]},
        {"goto": url(a)},
        {"wait": "window.replay !== undefined", "timeout_ms": 20000},
        {"eval": "window.replay.state()", "name": "a"},
        {"screenshot": dir.join("a.png")},
        {"eval": format!("window.replay.seek({b}), window.replay.state()"), "name": "b"},
        {"screenshot": dir.join("b.png")},
        {"goto": format!("file://{}", o.join("report.html").display())},
        {"eval": "Array.from(document.querySelectorAll('figure.plot img')).map(i => [i.alt, i.complete && i.naturalWidth > 0])", "name": "plots"},
    ]);
    let v = drive(&chromium, &python, &dir, &steps);
    let m = Manifest::read(&o).unwrap();
    let t = read_trial(&o, &m, "mrp", 0).unwrap();
    let shots = [
        Shot::load(&dir.join("a.png")),
        Shot::load(&dir.join("b.png")),
    ];
    for (state, tick) in [(&v["values"]["a"], a), (&v["values"]["b"], b)] {
        assert_eq!(state["tick"], tick);
        // The page's own map gives the summary's max age of the tick.
        assert_eq!(state["truth_max_age"], t.max_age[tick as usize - 1]);
        assert_eq!(state["belief_max_age"], state["recorded_belief_max_age"]);
    }

    // The UAV colour at each live UAV's position, on both panels, where
    // no other marker is close enough to cover it.
    let n = m.uavs as usize;
    let mut checked = 0;
    for (shot, tick, state) in [
        (&shots[0], a, &v["values"]["a"]),
        (&shots[1], b, &v["values"]["b"]),
    ] {
        let rows = &t.trace.uavs;
        let at = |u: usize| tick as usize * n + u;
        for panel in ["truth_rect", "belief_rect"] {
            let r = &state[panel];
            let (l, top, w, h) = (
                r["left"].as_f64().unwrap(),
                r["top"].as_f64().unwrap(),
                r["width"].as_f64().unwrap(),
                r["height"].as_f64().unwrap(),
            );
            let px = |u: usize| {
                (
                    l + rows.x[at(u)] / m.grid.width * w,
                    top + (1.0 - rows.y[at(u)] / m.grid.height) * h,
                )
            };
            for u in (0..n).filter(|&u| rows.alive[at(u)]) {
                let (x, y) = px(u);
                let crowded = (0..n).any(|k| {
                    k != u && {
                        let (kx, ky) = px(k);
                        (kx - x).hypot(ky - y) < 16.0
                    }
                });
                if crowded {
                    continue;
                }
                let want = hex(&surveil_coordinator::lab::plot::uav_colour_hex(u, n));
                let got = shot.at(x, y);
                assert!(
                    near(got, want),
                    "tick {tick} {panel} UAV {u} at ({x:.0}, {y:.0}): {got:?}, not {want:?}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 8, "only {checked} markers could be checked");

    // The heat map moves on between the two ticks.
    let r = &v["values"]["a"]["truth_rect"];
    let (l, top, w, h) = (
        r["left"].as_f64().unwrap(),
        r["top"].as_f64().unwrap(),
        r["width"].as_f64().unwrap(),
        r["height"].as_f64().unwrap(),
    );
    let (mut changed, mut total) = (0, 0);
    for yy in (top as usize + 2)..(top + h) as usize - 2 {
        for xx in (l as usize + 2)..(l + w) as usize - 2 {
            total += 1;
            let (p, q) = (
                shots[0].at(xx as f64, yy as f64),
                shots[1].at(xx as f64, yy as f64),
            );
            changed += usize::from(p.iter().zip(q).any(|(&x, y)| x.abs_diff(y) > 3));
        }
    }
    assert!(
        changed * 10 > total,
        "only {changed} of {total} pixels changed"
    );

    // The report shows every plot the run wrote, each loaded.
    let mut pngs: Vec<String> = std::fs::read_dir(&o)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with(".png"))
        .collect();
    pngs.sort();
    let plots = v["values"]["plots"].as_array().unwrap();
    let shown: Vec<String> = plots
        .iter()
        .filter(|p| p[1] == true)
        .map(|p| p[0].as_str().unwrap().to_owned())
        .collect();
    assert_eq!(shown, pngs, "plots shown by the report");
    assert!(pngs.len() >= 3, "{pngs:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
