//! The MRP and SD policy entries parse from scenario TOML as documented,
//! with defaults for what is left out and errors for unknown fields.

use surveil_agents::PolicySpec;
use surveil_agents::policy::MrpSpec;
use surveil_agents::policy::mrp::MrpWeights;
use surveil_agents::policy::sd::SdSpec;
use surveil_agents::policy::sd::estimate::SdObjective;

#[test]
fn sd_with_no_fields_takes_the_defaults() {
    let s: PolicySpec = toml::from_str(r#"policy = "sd""#).unwrap();
    assert_eq!(s, surveil_agents::PolicySpec::new(SdSpec::default()));
    assert_eq!(s.label(), "sd");
}

#[test]
fn sd_fields_override_the_defaults() {
    let s: PolicySpec = toml::from_str(
        "policy = \"sd\"\nobjective = \"simulated\"\nsim_cycles = 3\n[ga]\npopulation = 10\n",
    )
    .unwrap();
    let set = s.get::<SdSpec>().expect("sd");
    assert_eq!(set.objective, SdObjective::Simulated);
    assert_eq!(set.sim_cycles, 3);
    assert_eq!(set.ga.population, 10);
    assert_eq!(set.ga.generations, SdSpec::default().ga.generations);
}

#[test]
fn mrp_weights_per_uav_and_shared() {
    let s: PolicySpec = toml::from_str(
        "policy = \"mrp\"\nper_uav = [{ w0 = -1.0, w1 = 2.0 }, { w0 = -3.0, w1 = 4.0 }]\n",
    )
    .unwrap();
    assert_eq!(s.label(), "mrp");
    let m = s.get::<MrpSpec>().unwrap();
    assert_eq!(m.weights_of(0, 7.0), MrpWeights { w0: -1.0, w1: 2.0 });
    // UAV 3 of any swarm flies pair 3 mod 2.
    assert_eq!(m.weights_of(3, 7.0), MrpWeights { w0: -3.0, w1: 4.0 });
    let shared: PolicySpec =
        toml::from_str("policy = \"mrp\"\nunits = \"scaled\"\nw1 = 5.0\n").unwrap();
    let m = shared.get::<MrpSpec>().unwrap();
    assert_eq!(
        m.weights_of(3, 2.0),
        MrpWeights {
            w0: surveil_agents::policy::mrp::spec::DEFAULT.w0 * 2.0,
            w1: 10.0
        }
    );
}

#[test]
fn unknown_fields_are_rejected() {
    assert!(toml::from_str::<PolicySpec>("policy = \"sd\"\nbogus = 1\n").is_err());
    assert!(toml::from_str::<PolicySpec>("policy = \"mrp\"\nw2 = 1.0\n").is_err());
}
