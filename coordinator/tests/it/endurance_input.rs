//! Bad endurance input (`[uav.energy]`, a fleet group's `energy`,
//! `[uav] spares`, `[[bases]]`, `[uav.health]`): the rows `bad_input` runs through the
//! real binary (exit 2, one line naming file, field and value), and the
//! loader's own view of the same mistakes.

use std::path::Path;
use surveil_coordinator::lab::scenario::Scenario;

/// A 5 × 5-cell scenario (`good`, two UAVs on 1 × 1) with `energy` in
/// `[uav]` and then `tail`.
fn with(good: &str, uav: &str, tail: &str) -> String {
    format!(
        "{}{tail}",
        good.replace("speed = 0.2\n", &format!("speed = 0.2\n{uav}"))
    )
}

const TANK: &str = "[uav.energy]\ncapacity = 100.0\nper_tick = 1.0\nreserve = 5.0\n";
const BASE: &str = "[[bases]]\nat = [0.5, 0.5]\nslots = 1\nrecharge = 20\n";

/// `(case, scenario text, what the one line must name)`.
pub fn cases(good: &str) -> Vec<(&'static str, String, Vec<&'static str>)> {
    let tank = |t: &str| with(good, t, BASE);
    let base = |b: &str| with(good, TANK, b);
    let health = |h: &str| with(good, &format!("spares = 1\n{TANK}{h}"), BASE);
    vec![
        (
            "negative capacity",
            tank(&TANK.replace("100.0", "-1.0")),
            vec!["uav.energy.capacity", "-1"],
        ),
        (
            "nan consumption",
            tank(&TANK.replace("per_tick = 1.0", "per_tick = nan")),
            vec!["uav.energy.per_tick", "NaN"],
        ),
        (
            "consumption beyond capacity",
            tank(&TANK.replace("per_tick = 1.0", "per_tick = 101.0")),
            vec!["uav.energy.per_tick", "101"],
        ),
        (
            "reserve of the whole tank",
            tank(&TANK.replace("reserve = 5.0", "reserve = 100.0")),
            vec!["uav.energy.reserve", "100"],
        ),
        (
            "negative reserve",
            tank(&TANK.replace("reserve = 5.0", "reserve = -2.0")),
            vec!["uav.energy.reserve", "-2"],
        ),
        (
            "unknown energy field",
            tank(&format!("{TANK}fuel = 3\n")),
            vec!["uav.energy.fuel", "unknown field"],
        ),
        (
            "base outside the area",
            base(&BASE.replace("[0.5, 0.5]", "[0.5, 1.5]")),
            vec!["bases[0].at", "1.5"],
        ),
        (
            "base with three coordinates",
            base(&BASE.replace("[0.5, 0.5]", "[0.5, 0.5, 0.5]")),
            vec!["bases[0].at", "[0.5, 0.5, 0.5]"],
        ),
        (
            "base without slots",
            base(&BASE.replace("slots = 1", "slots = 0")),
            vec!["bases[0].slots", "= 0"],
        ),
        (
            "base without recharge",
            base(&BASE.replace("recharge = 20", "recharge = 0")),
            vec!["bases[0].recharge", "= 0"],
        ),
        ("no base", with(good, TANK, ""), vec!["`bases`", "none"]),
        (
            "spares beyond slots",
            with(good, &format!("spares = 2\n{TANK}"), BASE).replace("count = 2", "count = 3"),
            vec!["uav.spares", "= 2", "1 slots"],
        ),
        (
            "every uav a spare",
            with(
                good,
                &format!("spares = 2\n{TANK}"),
                &BASE.replace("slots = 1", "slots = 2"),
            ),
            vec!["uav.spares", "= 2", "uav.count = 2"],
        ),
        (
            "spares without energy",
            good.replace("speed = 0.2\n", "speed = 0.2\nspares = 1\n"),
            vec!["uav.spares", "= 1", "energy model"],
        ),
        (
            "bases without energy",
            format!("{good}{BASE}"),
            vec!["bases[0]", "[0.5, 0.5]", "energy model"],
        ),
        (
            "fleet group without a tank",
            with(
                good,
                "[[uav.fleet]]\ncount = 1\nenergy = { capacity = 50.0, per_tick = 1.0 }\n[[uav.fleet]]\ncount = 1\n",
                BASE,
            ),
            vec!["uav.fleet[1].energy", "missing"],
        ),
        (
            "fleet group with a bad tank",
            with(
                good,
                "[[uav.fleet]]\ncount = 2\nenergy = { capacity = 50.0, per_tick = -1.0 }\n",
                BASE,
            ),
            vec!["uav.fleet[0].energy.per_tick", "-1"],
        ),
        (
            "planned energy-out",
            format!(
                "{}[[failures]]\nuav = 0\ntick = 5\nkind = \"energy-out\"\n",
                tank(TANK)
            ),
            vec!["failures", "energy-out"],
        ),
        (
            "planned worn failure",
            format!(
                "{}[[failures]]\nuav = 0\ntick = 5\nkind = \"worn\"\n",
                tank(TANK)
            ),
            vec!["failures", "worn"],
        ),
        (
            "more uavs than slots without spares",
            tank(TANK),
            vec!["uav.count", "= 2", "1 slots without spares"],
        ),
        (
            "health without energy",
            good.replace("speed = 0.2\n", &format!("speed = 0.2\n{HEALTH}")),
            vec!["uav.health.wear", "[5, 9]", "energy model"],
        ),
        (
            "wear not a pair",
            health(&HEALTH.replace("[5, 9]", "[5]")),
            vec!["uav.health.wear", "[5]", "[lo, hi] pair"],
        ),
        (
            "wear from tick 0",
            health(&HEALTH.replace("[5, 9]", "[0, 9]")),
            vec!["uav.health.wear", "= 0"],
        ),
        (
            "wear reversed",
            health(&HEALTH.replace("[5, 9]", "[9, 5]")),
            vec!["uav.health.wear", "[9, 5]", "lo <= hi"],
        ),
        (
            "failure at the wear",
            health(&HEALTH.replace("fails_after = 10", "fails_after = 0")),
            vec!["uav.health.fails_after", "= 0"],
        ),
        (
            "unknown health field",
            health(&format!("{HEALTH}age = 3\n")),
            vec!["uav.health.age", "unknown field"],
        ),
        (
            "fleet group with a bad health",
            with(
                good,
                &format!(
                    "spares = 1\n{TANK}[[uav.fleet]]\ncount = 2\nhealth = {{ wear = [5, 9], fails_after = -1 }}\n"
                ),
                BASE,
            ),
            vec!["uav.fleet[0].health.fails_after", "-1"],
        ),
    ]
}

const HEALTH: &str = "[uav.health]\nwear = [5, 9]\nfails_after = 10\n";

/// The loader rejects each row too, and a well-formed endurance scenario
/// turns into the world's config: tanks by id (a group's own first),
/// bases, spares.
#[test]
fn the_loader_turns_tanks_bases_and_spares_into_the_world_config() {
    let good = "ticks = 100\n[area]\nr_sensor = 0.1\n[uav]\ncount = 3\nspeed = 0.2\n[policy]\npolicy = \"target\"\n";
    for (case, text, want) in cases(&good.replace("count = 3", "count = 2")) {
        let e = Scenario::parse(&text, Path::new("e.toml"))
            .expect_err(case)
            .to_string();
        for w in want {
            assert!(e.contains(w), "{case}: {e} lacks {w}");
        }
    }
    let text = with(
        good,
        &format!(
            "spares = 1\n[[uav.fleet]]\ncount = 1\nenergy = {{ capacity = 50.0, per_tick = 2.0 }}\n[[uav.fleet]]\ncount = 2\n{TANK}"
        ),
        &BASE.replace("slots = 1", "slots = 2"),
    );
    let sc = Scenario::parse(&text, Path::new("e.toml")).unwrap();
    let e = sc.energy().unwrap();
    assert_eq!(e.spares, 1);
    assert_eq!(e.bases.len(), 1);
    let caps: Vec<f64> = e.uavs.iter().map(|t| t.capacity).collect();
    assert_eq!(caps, vec![50.0, 100.0, 100.0]);
    assert!(
        Scenario::parse(good, Path::new("p.toml"))
            .unwrap()
            .energy()
            .is_none()
    );
}
