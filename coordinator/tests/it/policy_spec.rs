//! Scenario files name policies by their kebab-case `policy` tag; each new
//! single-UAV policy must parse with its defaults and report the name
//! results use.

use surveil_agents::PolicySpec;
use surveil_agents::policy::potential_field::DEFAULT_GAINS;

fn parse(s: &str) -> PolicySpec {
    toml::from_str(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

#[test]
fn every_policy_parses_and_names_itself() {
    let cases = [
        ("policy = \"sum-of-value\"", "sum-of-value"),
        ("policy = \"potential-field\"", "potential-field"),
        ("policy = \"planning\"\nhorizon = 1", "planning-h1"),
        ("policy = \"planning\"\nhorizon = 3", "planning-h3"),
        ("policy = \"random\"", "random"),
    ];
    for (src, name) in cases {
        assert_eq!(parse(src).label(), name);
    }
    assert_eq!(
        parse("policy = \"potential-field\""),
        surveil_agents::PolicySpec::new(surveil_agents::policy::PotentialFieldSpec {
            weights: DEFAULT_GAINS
        })
    );
    assert_eq!(
        parse("policy = \"sum-of-value\"\nw0 = -20.0"),
        surveil_agents::PolicySpec::new(surveil_agents::policy::SumOfValueSpec {
            w0: Some(-20.0),
            distance: Default::default()
        })
    );
}

#[test]
fn weights_round_trip_and_bad_fields_are_rejected() {
    let spec = surveil_agents::PolicySpec::new(surveil_agents::policy::PotentialFieldSpec {
        weights: [[1.0, 0.5, -0.25, 0.0], [0.0, 1.0, 2.0, -3.0]],
    });
    let text = toml::to_string(&spec).unwrap();
    assert_eq!(parse(&text), spec);
    assert!(toml::from_str::<PolicySpec>("policy = \"planning\"").is_err());
    assert!(toml::from_str::<PolicySpec>("policy = \"random\"\nspeed = 1.0").is_err());
}
