//! The registry reads every shipped policy by its tag, writes each back
//! with the tag first and its fields in their declared order (as the
//! enum it replaced did, so results files keep their bytes), names where
//! a bad table is wrong, and takes a policy of another crate alongside.

use super::*;
use crate::decide::{BuildArgs, Context, Policy};
use crate::policy::{MrpSpec, PlanningSpec, SdSpec};
use crate::swarm::Swarm;
use surveil_world::comms::CommsSpec;
use surveil_world::{Grid, Point, Pose};

fn parse(text: &str) -> Result<PolicySpec, String> {
    toml::from_str::<PolicySpec>(text).map_err(|e| e.message().to_owned())
}

#[test]
fn every_shipped_policy_round_trips_through_toml_and_json() {
    let names = Registry::shipped().names();
    assert_eq!(names.len(), 8, "{names:?}");
    for name in names {
        let text = if name == "planning" {
            "policy = \"planning\"\nhorizon = 2\n".to_owned()
        } else {
            format!("policy = \"{name}\"\n")
        };
        let spec = parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(spec.name(), name);
        let json = serde_json::to_string(&spec).unwrap();
        assert!(
            json.starts_with(&format!("{{\"policy\":\"{name}\"")),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<PolicySpec>(&json).unwrap(), spec);
        let toml_text = toml::to_string(&spec).unwrap();
        assert_eq!(parse(&toml_text).unwrap(), spec, "{toml_text}");
    }
}

/// The bytes the results files have always had: the tag, then the
/// fields in declaration order, `null` for a default left out.
#[test]
fn a_spec_is_written_tag_first_in_field_order() {
    let mrp = parse("policy = \"mrp\"\nw1 = 2.5\n").unwrap();
    assert_eq!(
        serde_json::to_string(&mrp).unwrap(),
        r#"{"policy":"mrp","w0":null,"w1":2.5,"per_uav":[],"distance":"euclidean"}"#
    );
    let sd = serde_json::to_string(&parse("policy = \"sd\"").unwrap()).unwrap();
    assert!(
        sd.starts_with(r#"{"policy":"sd","w0":null,"objective":"analytic","sim_cycles":2,"ga":{"#),
        "{sd}"
    );
}

#[test]
fn a_bad_table_is_named_where_it_is_wrong() {
    let e = parse("policy = \"tagret\"").unwrap_err();
    assert!(
        e.contains("unknown policy `tagret`") && e.contains("`target`"),
        "{e}"
    );
    let e = parse("policy = \"mrp\"\nw2 = 1.0\n").unwrap_err();
    assert!(e.contains("unknown field `w2`"), "{e}");
    let e = parse("policy = \"sd\"\n[ga]\npopulation = \"many\"\n").unwrap_err();
    assert!(e.starts_with("at `ga.population`: "), "{e}");
    let e = parse("horizon = 2").unwrap_err();
    assert!(e.contains("missing field `policy`"), "{e}");
    let e = parse("policy = \"planning\"").unwrap_err();
    assert!(e.contains("missing field `horizon`"), "{e}");
    let e = parse("policy = \"random\"\nspeed = 1.0").unwrap_err();
    assert!(e.contains("unknown field `speed`"), "{e}");
}

/// A value tree keeps what JSON cannot hold, so the check sees it.
#[test]
fn a_nan_weight_reaches_the_check() {
    let spec = parse("policy = \"target\"\nw0 = nan\n").unwrap();
    let e = spec.check().unwrap_err();
    assert_eq!(e.field, "w0");
}

#[test]
fn specs_compare_by_policy_and_parameters() {
    let a = PolicySpec::new(PlanningSpec { horizon: 2 });
    assert_eq!(a, PolicySpec::new(PlanningSpec { horizon: 2 }));
    assert_ne!(a, PolicySpec::new(PlanningSpec { horizon: 3 }));
    assert_ne!(a, PolicySpec::new(MrpSpec::default()));
    assert_eq!(a.label(), "planning-h2");
    assert!(a.get::<SdSpec>().is_none());
    assert_eq!(a.get::<PlanningSpec>().unwrap().horizon, 2);
}

/// A policy no shipped file knows: each UAV flies to the lowest-id cell
/// of the column it is in, then the next column, a sweep of its own.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Columns {
    #[serde(default)]
    skip: u32,
}

struct ColumnsPolicy(u32);

impl Policy for ColumnsPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        let g = ctx.grid;
        let x = ((ctx.now as u32 / g.ny) * (1 + self.0)) % g.nx;
        g.centre(g.id(x, ctx.now as u32 % g.ny))
    }
}

impl PolicyDef for Columns {
    const NAME: &'static str = "columns-test";
    fn build(&self, _args: BuildArgs) -> Box<dyn Policy> {
        Box::new(ColumnsPolicy(self.skip))
    }
}

#[test]
fn a_policy_of_another_crate_is_read_and_flown_once_installed() {
    assert!(parse("policy = \"columns-test\"").is_err());
    Registry::empty().with::<Columns>().install().unwrap();
    let spec = parse("policy = \"columns-test\"\nskip = 1\n").unwrap();
    assert_eq!(spec.get::<Columns>(), Some(&Columns { skip: 1 }));
    assert!(installed().names().contains(&"target"), "shipped ones stay");
    let grid = Grid::new(4, 4, 1.0);
    let starts = [Pose {
        pos: Point::new(0.5, 0.5),
        heading: 0.0,
    }];
    let mut swarm = Swarm::new(grid, &starts, &spec, &CommsSpec::default(), 8);
    let answers = swarm.run();
    assert!(
        answers.iter().all(|a| a.len() == 1),
        "the one agent answered every tick"
    );
}

#[test]
#[should_panic(expected = "is taken by")]
fn a_name_cannot_mean_two_types() {
    #[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Impostor {}
    impl PolicyDef for Impostor {
        const NAME: &'static str = "target";
        fn build(&self, _args: BuildArgs) -> Box<dyn Policy> {
            unreachable!()
        }
    }
    let _ = Registry::shipped().with::<Impostor>();
}

#[test]
#[should_panic(expected = "lowercase letters")]
fn a_name_is_lowercase_letters_digits_and_dashes() {
    #[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Shouting {}
    impl PolicyDef for Shouting {
        const NAME: &'static str = "Shout";
        fn build(&self, _args: BuildArgs) -> Box<dyn Policy> {
            unreachable!()
        }
    }
    let _ = Registry::empty().with::<Shouting>();
}
