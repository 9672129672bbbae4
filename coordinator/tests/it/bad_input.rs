//! Every bad input a user might type, through the real binary: exit code
//! 2, one line on stderr naming the file, the field and the value, nothing
//! written under `--out`, and no panic. One table, one row per mistake.

use crate::cli_common::*;
use std::process::Command;

pub(crate) const GOOD: &str = "seed = 1\nticks = 100\nwarmup = 10\n[area]\nr_sensor = 0.1\n[uav]\ncount = 2\nspeed = 0.2\n[policy]\npolicy = \"target\"\n";

/// `GOOD` with its `[policy]` table replaced by `policy`.
fn policy(policy: &str) -> String {
    GOOD.replace("[policy]\npolicy = \"target\"\n", policy)
}

fn sd(ga: &str) -> String {
    policy(&format!("[policy]\npolicy = \"sd\"\n[policy.ga]\n{ga}\n"))
}

fn side_force(f_ymax: &str) -> String {
    format!("{GOOD}[motion]\nmodel = \"side-force\"\nmass = 1.0\nf_ymax = {f_ymax}\n")
}

fn point_mass(extra: &str) -> String {
    // The paper's 2 m UAV (Fig. 15) on a 25 × 25 grid of 5.37 m cells.
    format!(
        "ticks = 100\n[area]\nwidth = 134.25\nheight = 134.25\nr_sensor = 2.685\n[uav]\ncount = 1\nspeed = 5.37\n[policy]\npolicy = \"target\"\n[motion]\nmodel = \"point-mass\"\nmass = 0.475\ns_ref = 0.33\ncl_max = 1.2\nct_max = 0.1\naltitude = 200.0\n{extra}\n"
    )
}

/// `(case, scenario text, what the one line must contain besides the file)`.
fn cases() -> Vec<(&'static str, String, Vec<&'static str>)> {
    vec![
        ("dubins radius negative", policy("[policy]\npolicy = \"target\"\ndistance = { dubins = { turn_radius = -1.0 } }\n"), vec!["policy.distance.dubins.turn_radius", "-1"]),
        ("dubins radius nan", policy("[policy]\npolicy = \"target\"\ndistance = { dubins = { turn_radius = nan } }\n"), vec!["turn_radius", "NaN"]),
        ("dubins radius inf", policy("[policy]\npolicy = \"mrp\"\ndistance = { dubins = { turn_radius = inf } }\n"), vec!["turn_radius", "inf"]),
        ("horizon huge", policy("[policy]\npolicy = \"planning\"\nhorizon = 4000000000\n"), vec!["policy.horizon", "4000000000"]),
        ("horizon zero", policy("[policy]\npolicy = \"planning\"\nhorizon = 0\n"), vec!["policy.horizon", "= 0"]),
        ("ticks overflow", GOOD.replace("ticks = 100", "ticks = 9223372036854775807"), vec!["`ticks`", "9223372036854775807"]),
        ("ticks zero", GOOD.replace("ticks = 100", "ticks = 0"), vec!["`ticks`", "= 0"]),
        ("count beyond memory", "ticks = 10\n[area]\nr_sensor = 0.0014970059880239522\n[uav]\ncount = 100000\nspeed = 0.003\n[policy]\npolicy = \"target\"\n".into(), vec!["uav.count", "100000", "--force"]),
        ("count beyond cells", GOOD.replace("count = 2", "count = 26"), vec!["uav.count", "26"]),
        ("w0 nan", policy("[policy]\npolicy = \"target\"\nw0 = nan\n"), vec!["policy.w0", "NaN"]),
        ("w0 inf", policy("[policy]\npolicy = \"sum-of-value\"\nw0 = -inf\n"), vec!["policy.w0", "-inf"]),
        ("w1 nan", policy("[policy]\npolicy = \"mrp\"\nw1 = nan\n"), vec!["policy.w1", "NaN"]),
        ("per-uav w1 inf", policy("[policy]\npolicy = \"mrp\"\nper_uav = [{ w0 = -1.0, w1 = inf }]\n"), vec!["policy.per_uav[0].w1", "inf"]),
        ("potential field nan", policy("[policy]\npolicy = \"potential-field\"\nweights = [[1.0, 0.0, 0.0, nan], [0.0, 0.0, 0.0, 0.0]]\n"), vec!["policy.weights[0][3]", "NaN"]),
        ("sd w0 nan", policy("[policy]\npolicy = \"sd\"\nw0 = nan\n"), vec!["policy.w0", "NaN"]),
        ("point-mass cd0 nan", point_mass("cd0 = nan"), vec!["motion.cd0", "NaN"]),
        ("point-mass k negative", point_mass("k = -5.0"), vec!["motion.k", "-5"]),
        ("point-mass too slow to turn", point_mass("").replace("speed = 5.37", "speed = 2.0"), vec!["motion.cl_max", "1.2"]),
        ("side force tiny", side_force("1e-300"), vec!["motion.f_ymax", "1e-300"]),
        ("side force nan", side_force("nan"), vec!["motion.f_ymax", "NaN"]),
        ("cyclic with a turn radius", side_force("5.0").replace("policy = \"target\"", "policy = \"cyclic\""), vec!["motion.model", "turn radius", "kinematic"]),
        ("cyclic variant with a turn radius", policy("[[variants]]\npolicy = { policy = \"cyclic\" }\nmotion = { model = \"side-force\", mass = 1.0, f_ymax = 5.0 }\n"), vec!["variants[0].motion.model", "turn radius"]),
        ("sd with a turn radius", side_force("5.0").replace("policy = \"target\"", "policy = \"sd\""), vec!["motion.model", "turn radius", "first_sweep = false"]),
        ("sd tour variant with a turn radius", policy("[[variants]]\npolicy = { policy = \"sd\", inside = \"tour\", first_sweep = false }\nmotion = { model = \"side-force\", mass = 1.0, f_ymax = 5.0 }\n"), vec!["variants[0].motion.model", "inside = \"tour\""]),
        ("speed tiny", GOOD.replace("speed = 0.2", "speed = 1e-300"), vec!["uav.speed", "1e-300"]),
        ("speed negative", GOOD.replace("speed = 0.2", "speed = -3"), vec!["uav.speed", "-3"]),
        ("ga population 0", sd("population = 0"), vec!["policy.ga.population", "= 0"]),
        ("ga elite above population", sd("population = 4\nelite = 9"), vec!["policy.ga.elite", "9"]),
        ("ga tournament 0", sd("tournament = 0"), vec!["policy.ga.tournament", "= 0"]),
        ("ga crossover nan", sd("crossover_rate = nan"), vec!["policy.ga.crossover_rate", "NaN"]),
        ("ga mutation above 1", sd("mutation_rate = 2.0"), vec!["policy.ga.mutation_rate", "2"]),
        ("deadline zero", format!("{GOOD}[runtime]\ndeadline_ms = 0\n"), vec!["runtime.deadline_ms", "= 0"]),
        ("variant escaping --out", policy("[[variants]]\nname = \"/../../x\"\npolicy = { policy = \"target\" }\n"), vec!["variants[0].name", "/../../x"]),
        ("variant with a comma", policy("[[variants]]\nname = \"a,b\"\npolicy = { policy = \"target\" }\n"), vec!["variants[0].name", "a,b"]),
        ("duplicate variants", policy("[[variants]]\npolicy = { policy = \"target\" }\n[[variants]]\npolicy = { policy = \"target\" }\n"), vec!["variants[1].name", "target"]),
        ("third coordinate", GOOD.replace("speed = 0.2", "speed = 0.2\nstart = \"explicit\"\npositions = [[0.1, 0.1, 0.5], [0.2, 0.2]]"), vec!["uav.positions[0]", "0.5"]),
        ("position outside", GOOD.replace("speed = 0.2", "speed = 0.2\nstart = \"explicit\"\npositions = [[0.1, 0.1], [2.0, 0.2]]"), vec!["uav.positions[1]", "2"]),
        ("ages.max without random", format!("{GOOD}[ages]\nmax = 50\n"), vec!["ages.max", "50"]),
        ("random ages without max", format!("{GOOD}[ages]\ninitial = \"random\"\n"), vec!["ages.max", "missing"]),
        ("area not whole cells", GOOD.replace("r_sensor = 0.1", "r_sensor = 0.3"), vec!["area.width", "1"]),
        ("cell and r_sensor disagree", GOOD.replace("r_sensor = 0.1", "r_sensor = 0.1\ncell = 0.25"), vec!["area.cell", "0.25"]),
        ("missing field", GOOD.replace("ticks = 100\n", ""), vec!["`ticks`", "missing"]),
        ("missing field in a table", GOOD.replace("count = 2\n", ""), vec!["`uav.count`", "missing"]),
        ("comments only", "# nothing\n# at all\n".into(), vec!["`ticks`", "missing"]),
        ("unknown field", GOOD.replace("count = 2", "count = 2\nsped = 1"), vec!["uav.sped", "unknown field"]),
        ("wrong type", GOOD.replace("speed = 0.2", "speed = \"fast\""), vec!["uav.speed", "fast"]),
        ("unknown policy", GOOD.replace("\"target\"", "\"tagret\""), vec!["policy", "tagret"]),
        ("warmup too long", GOOD.replace("warmup = 10", "warmup = 100"), vec!["warmup", "100"]),
        ("fleet counts off the total", format!("{GOOD}[[uav.fleet]]\ncount = 1\n[[uav.fleet]]\ncount = 2\nspeed = 0.1\n"), vec!["uav.fleet", "1 + 2 = 3", "uav.count = 2"]),
        ("unknown sensing rule", format!("{GOOD}[sensing]\nrule = \"disc\"\n"), vec!["sensing.rule", "disc"]),
        ("unknown sensing field", format!("{GOOD}[sensing]\nrule = \"tick\"\nradius = 2\n"), vec!["sensing.radius", "unknown field"]),
        ("fleet group speed negative", format!("{GOOD}[[uav.fleet]]\ncount = 2\nspeed = -1\n"), vec!["uav.fleet[0].speed", "-1"]),
        ("fleet group sensor size nan", format!("{GOOD}[[uav.fleet]]\ncount = 2\nr_sensor = nan\n"), vec!["uav.fleet[0].r_sensor", "NaN"]),
        ("fleet group sensor size", format!("{GOOD}[[uav.fleet]]\ncount = 2\nr_sensor = 0.05\n"), vec!["uav.fleet[0].r_sensor", "0.05", "one cell size"]),
        ("priority weight negative", format!("{GOOD}[[priorities.areas]]\nrect = [0, 0, 1, 0.2]\nweight = -2\n"), vec!["priorities.areas[0].weight", "-2"]),
        ("priority rectangle outside", format!("{GOOD}[[priorities.areas]]\nrect = [0, 0, 1.5, 0.2]\nweight = 4\n"), vec!["priorities.areas[0].rect", "1.5", "inside"]),
        ("failure after the end", format!("{GOOD}[[failures]]\nuav = 0\ntick = 500\nkind = \"crash\"\n"), vec!["failures[0].tick", "500"]),
        ("failure of no such uav", format!("{GOOD}[[failures]]\nuav = 7\ntick = 50\nkind = \"crash\"\n"), vec!["failures[0].uav", "7"]),
        ("not toml", "ticks = = 3\n".into(), vec!["bad.toml:1"]),
        ("loss rate above 1", format!("{GOOD}[comms]\nloss = {{ model = \"iid\", rate = 1.5 }}\n"), vec!["comms.loss.rate", "1.5"]),
        ("delay beyond suspicion", format!("{GOOD}[comms]\nsuspect_after = 3\ndelay = 3\n"), vec!["comms.delay", "3"]),
        ("suspect_max below suspect_after", format!("{GOOD}[comms]\nsuspect_max = 4\n"), vec!["comms.suspect_max", "4"]),
        ("relay window too wide", format!("{GOOD}[comms]\nwindow = 65\n"), vec!["comms.window", "65"]),
        ("negative adapt", format!("{GOOD}[comms]\nadapt = -1.0\n"), vec!["comms.adapt", "-1"]),
        ("unknown detector", format!("{GOOD}[comms]\ndetector = \"phi\"\n"), vec!["comms.detector", "phi"]),
        ("partition of no such uav", format!("{GOOD}[[comms.partitions]]\nfrom = 10\nto = 20\ngroups = [[0], [5]]\n"), vec!["comms.partitions[0].groups[1][0]", "5"]),
    ]
    .into_iter()
    .chain(crate::endurance_input::cases(GOOD))
    .collect()
}

#[test]
fn every_bad_input_exits_2_with_one_line_naming_file_field_and_value() {
    let dir = scratch("bad-input");
    let mut failures = vec![];
    for (case, text, want) in cases() {
        let file = dir.join("bad.toml");
        std::fs::write(&file, &text).unwrap();
        let out = dir.join("out");
        for mode in ["inline", "threads", "processes"] {
            let o = Command::new(surveil_bin())
                .arg("run")
                .arg(&file)
                .args(["--quiet", "--mode", mode, "--out"])
                .arg(&out)
                .output()
                .expect("surveil runs");
            let err = String::from_utf8_lossy(&o.stderr).trim_end().to_owned();
            let mut why = vec![];
            if o.status.code() != Some(2) {
                why.push(format!("exit {:?}", o.status.code()));
            }
            if err.lines().count() != 1 {
                why.push("not one line".into());
            }
            if err.contains("panicked") {
                why.push("panicked".into());
            }
            if !err.contains(file.to_str().unwrap()) {
                why.push("file not named".into());
            }
            for w in &want {
                if !err.contains(w) {
                    why.push(format!("no {w:?}"));
                }
            }
            if out.exists() {
                why.push("wrote output".into());
                std::fs::remove_dir_all(&out).ok();
            }
            if !why.is_empty() {
                failures.push(format!("{case} ({mode}): {} — {err}", why.join(", ")));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

/// A weights file with a non-finite weight is named, with its own field.
#[test]
fn a_bad_weights_file_is_named_with_its_field() {
    let dir = scratch("bad-weights");
    std::fs::write(dir.join("w.toml"), "policy = \"target\"\nw0 = nan\n").unwrap();
    let file = dir.join("s.toml");
    std::fs::write(
        &file,
        policy(
            "[[variants]]\nname = \"t\"\npolicy = { policy = \"target\" }\nweights = \"w.toml\"\n",
        ),
    )
    .unwrap();
    let o = Command::new(surveil_bin())
        .arg("run")
        .arg(&file)
        .arg("--quiet")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let weights = dir.join("w.toml");
    assert!(
        err.contains(&format!("{}:2", weights.display())) && err.contains("`w0` = NaN"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A run the memory estimate refuses starts with `--force`.
#[test]
fn force_overrides_the_memory_estimate() {
    let dir = scratch("force");
    let file = dir.join("s.toml");
    std::fs::write(&file, GOOD).unwrap();
    let run = |force: bool| {
        let mut c = Command::new(surveil_bin());
        c.arg("run").arg(&file).arg("--quiet");
        if force {
            c.arg("--force");
        }
        // 1 kB: less than any run needs.
        c.env("SURVEIL_MEMORY_LIMIT", "1000").output().unwrap()
    };
    let refused = run(false);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(err.contains("--force") && err.contains("memory"), "{err}");
    let forced = run(true);
    assert!(
        forced.status.success(),
        "{}",
        String::from_utf8_lossy(&forced.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}
