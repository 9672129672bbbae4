use super::*;

fn plan(costs: &[u64], n: usize) -> Plan {
    let units = costs
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let u = Unit {
                point: i,
                variant: 0,
                trial: 0,
            };
            (u, c)
        })
        .collect();
    Plan::new(units, n)
}

#[test]
fn slices_are_contiguous_cover_every_unit_and_balance_equal_costs() {
    for (len, n) in [(10, 4), (300, 4), (7, 7), (5, 1), (100, 3)] {
        let p = plan(&vec![3; len], n);
        let mut next = 0;
        for k in 0..n {
            let r = p.range(k);
            assert_eq!(r.start, next, "{len} in {n}");
            next = r.end;
            let even = len as f64 / n as f64;
            assert!((r.len() as f64 - even).abs() <= 1.0, "{len} in {n}: {r:?}");
        }
        assert_eq!(next, len);
    }
}

/// Unequal costs: each shard is within one unit's cost of an even
/// share, not an even count.
#[test]
fn slices_balance_cost_not_count() {
    let costs: Vec<u64> = (0..40).map(|i| if i < 10 { 10 } else { 1 }).collect();
    let p = plan(&costs, 4);
    let even = p.total() as f64 / 4.0;
    for k in 0..4 {
        let e = p.estimate(k) as f64;
        assert!((e - even).abs() <= 10.0, "shard {k}: {e} of {even}");
    }
    assert!(p.range(0).len() < p.range(3).len());
}

#[test]
fn shard_specs_parse() {
    assert_eq!(
        ShardSpec::parse("2/4"),
        Ok(ShardSpec { index: 2, count: 4 })
    );
    for bad in ["4/4", "1", "a/2", "0/0", "-1/3"] {
        assert!(ShardSpec::parse(bad).is_err(), "{bad}");
    }
}
