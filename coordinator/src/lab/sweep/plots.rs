//! The sweep's picture: each figure against the swept parameter, a line
//! per variant.

use super::labels::cell;
use super::results::{PointVariant, SweepResults};
use crate::lab::plot;
use serde_json::Value;
use std::path::Path;

/// Appends `item` to the series labelled `label`, starting it if new.
fn add<T>(list: &mut Vec<plot::Series<T>>, label: String, item: T) {
    match list.iter_mut().find(|(l, _)| *l == label) {
        Some((_, v)) => v.push(item),
        None => list.push((label, vec![item])),
    }
}

/// `worst_age.png/.svg`: each variant's mean worst age ± its standard
/// deviation over trials against the first parameter, one curve per
/// (variant, values of the other parameters), and the lower bound (one
/// dashed curve per value of the others where it differs between them),
/// beside it the bound of the UAVs alive where planned failures leave
/// fewer, and the recharging bound where UAVs have tanks. The x axis reads as the swept value ([`super::labels::axis`]):
/// numbers where each value is or holds one, else categories in `--set`
/// order.
pub fn write_plot(r: &SweepResults, dir: &Path) -> Result<(), plot::PlotError> {
    use super::labels::Axis;
    let first = &r.parameters[0];
    let axis = super::labels::axis(&first.path, &first.values);
    let x_of = |v: &Value| {
        let i = first.values.iter().position(|f| f == v).unwrap_or(0);
        match &axis {
            Axis::Numbers { xs, .. } => xs.get(i).copied().unwrap_or(f64::NAN),
            Axis::Categories(_) => i as f64,
        }
    };
    let mut series: Vec<plot::Series<plot::Bar>> = vec![];
    let mut bounds: Vec<plot::Series<(f64, f64)>> = vec![];
    for p in &r.points {
        let x = x_of(&p.values.0[0].1);
        let rest: Vec<String> = p.values.0[1..]
            .iter()
            .map(|(k, v)| format!("{k} = {}", cell(v)))
            .collect();
        let rest = rest.join(", ");
        let with = |name: &str| match rest.is_empty() {
            true => name.to_owned(),
            false => format!("{name}, {rest}"),
        };
        for v in &p.variants {
            add(
                &mut series,
                with(&v.name),
                (x, v.worst_age_mean, v.worst_age_std),
            );
        }
        if let Some(v) = p.variants.first() {
            add(&mut bounds, with("lower bound"), (x, v.lower_bound));
        }
    }
    if bounds.windows(2).all(|w| w[0].1 == w[1].1) {
        bounds.truncate(1);
        if let Some(b) = bounds.first_mut() {
            b.0 = "lower bound".into();
        }
    }
    // A bound some points have (the first variant's), as one more curve.
    type Bound = fn(&PointVariant) -> Option<f64>;
    let optional: [(&str, Bound); 2] = [
        ("lower bound of the UAVs alive", |v| v.alive_lower_bound),
        ("recharging bound", |v| v.recharge_bound),
    ];
    for (name, bound) in optional {
        let curve: Vec<(f64, f64)> = r
            .points
            .iter()
            .filter_map(|p| Some((x_of(&p.values.0[0].1), bound(p.variants.first()?)?)))
            .collect();
        if !curve.is_empty() {
            bounds.push((name.into(), curve));
        }
    }
    let (x_title, categories) = match &axis {
        Axis::Numbers { title, .. } => (title.clone(), None),
        Axis::Categories(labels) => (first.path.clone(), Some(labels.clone())),
    };
    let trials = r
        .points
        .iter()
        .flat_map(|p| &p.variants)
        .map(|v| v.trials)
        .max()
        .unwrap_or(0);
    let title = format!(
        "{}: worst age against {}, mean ± std of {trials} trial(s)",
        r.scenario,
        match &axis {
            Axis::Numbers { title, .. } => title,
            Axis::Categories(_) => &first.path,
        }
    );
    plot::errorbars(
        dir.join("worst_age"),
        &title,
        &x_title,
        categories.as_deref(),
        "worst age (ticks)",
        &series,
        &bounds,
    )
}
