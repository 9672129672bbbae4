//! What a scenario run yields: the statistics of each variant over its
//! trials ([`VariantSummary`]), the run's [`Summary`] (what
//! `summary.json` holds) and the [`RunResults`] the outputs are drawn
//! from. Kept apart from the runner so the writers of outputs and traces
//! depend on the results, not on how they were run.

use crate::lab::scenario::ResolvedVariant;
use crate::runtime::TrialOutcome;
use serde::Serialize;

/// Statistics of one variant over its trials.
#[derive(Clone, Debug, Serialize)]
pub struct VariantSummary {
    pub name: String,
    pub policy: surveil_agents::PolicySpec,
    pub motion: surveil_world::motion::MotionSpec,
    /// Mean over trials of the worst (max) age in the measurement window.
    pub worst_age_mean: f64,
    pub worst_age_std: f64,
    pub worst_age_min: i64,
    pub worst_age_max: i64,
    /// `worst_age_mean` over the bound of the UAVs alive over the measured
    /// window (the summary's `alive_lower_bound`, else its `lower_bound`):
    /// the paper's MRP*, SD*.
    pub ratio: f64,
    /// With planned failures: `worst_age_mean / lower_bound`, against the
    /// full fleet's bound.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub full_fleet_ratio: Option<f64>,
    /// `worst_age_mean / cyclic_bound`, when the scenario has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cyclic_ratio: Option<f64>,
    /// Mean over trials of the window's mean max age.
    pub mean_max_age: f64,
    /// Mean over trials of the window's mean age.
    pub mean_age: f64,
    /// The worst age of every trial, in trial order.
    pub worst_ages: Vec<i64>,
    /// With `[priorities]`: the worst weighted age's statistics, beside
    /// the plain ones above (the objective of a run with priorities).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_weighted_age: Option<WeightedAges>,
    /// Ticks, summed over trials, at which the live agents' commands
    /// carried different plan hashes. For a replicated planner (`sd`) 0
    /// means every agent flew the same plan at every tick, without a
    /// leader; planless policies always give 0.
    pub plan_disagreeing_ticks: u64,
    /// Peer-update copies sent, delivered, lost, addressed to failed UAVs
    /// and in flight at the end (these four add up to `sent`), summed over
    /// trials.
    pub messages: surveil_world::reports::MessageCounts,
    /// Encoded size of a peer update, bytes: mean and largest over every
    /// update of every trial.
    pub update_bytes: UpdateBytes,
    /// Failures (with the tick each agent declared them), deadline
    /// misses, plan agreement and its recovery after each event, false
    /// suspicions and rejoins, and messages of every trial, in trial
    /// order; left out when no trial had any event.
    #[serde(skip_serializing_if = "all_quiet")]
    pub events: Vec<surveil_world::failure::RunEvents>,
    /// Recovery after each planned failure and partition heal
    /// ([`crate::lab::recovery`]); left out when the scenario plans none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub recovery: Vec<crate::lab::recovery::EventRecovery>,
    /// With an energy model, per trial: ticks airborne and landings per
    /// UAV, and the energy-outs.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub endurance: Vec<surveil_world::energy::EnduranceRecord>,
}

/// The size of peer updates on the wire.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct UpdateBytes {
    pub mean: f64,
    pub max: u64,
}

impl UpdateBytes {
    pub fn of(m: &surveil_world::reports::MessageCounts) -> Self {
        Self {
            mean: m.bytes as f64 / m.updates.max(1) as f64,
            max: m.max_bytes,
        }
    }
}

/// The worst weighted age over the measurement window, over trials.
#[derive(Clone, Debug, Serialize)]
pub struct WeightedAges {
    /// `max(c · Σ_j w_j / ΣV_i, max_j w_j)` under the dwell rule (each
    /// rule's in `surveil_world::bound::weighted_lower_bound`): no swarm
    /// keeps the weighted age below it in a long run.
    pub lower_bound: f64,
    /// `worst_mean / lower_bound`.
    pub ratio: f64,
    pub worst_mean: f64,
    pub worst_std: f64,
    pub worst_min: f64,
    pub worst_max: f64,
    /// Every trial's, in trial order.
    pub worst: Vec<f64>,
}

impl WeightedAges {
    /// The statistics of `worst` (one per trial) beside the bound; `None`
    /// when empty or without a bound.
    pub fn of(worst: Vec<f64>, lower_bound: Option<f64>) -> Option<Self> {
        let lower_bound = lower_bound?;
        if worst.is_empty() {
            return None;
        }
        let (mean, std) = mean_std(&worst);
        Some(Self {
            lower_bound,
            ratio: mean / lower_bound,
            worst_mean: mean,
            worst_std: std,
            worst_min: worst.iter().copied().fold(f64::INFINITY, f64::min),
            worst_max: worst.iter().copied().fold(0.0, f64::max),
            worst,
        })
    }
}

/// Mean and sample standard deviation (0 for one value).
fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|&w| (w - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

fn all_quiet(events: &[surveil_world::failure::RunEvents]) -> bool {
    events
        .iter()
        .all(surveil_world::failure::RunEvents::is_quiet)
}

/// The summary of a scenario run: what `summary.json` holds.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub scenario: String,
    pub seed: u64,
    pub trials: u32,
    pub ticks: i64,
    pub warmup: i64,
    pub cells: usize,
    pub uavs: u32,
    /// The sensing rule the run used; `lower_bound` is the bound proven
    /// for it (`surveil_world::bound`).
    pub sensing: surveil_world::sensor::SensingRule,
    /// The full fleet's lower bound on the worst age.
    pub lower_bound: f64,
    /// With planned failures: the bound of the UAVs alive over the
    /// measured window (`Scenario::alive_lower_bound`), which `ratio`
    /// is taken against.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alive_lower_bound: Option<f64>,
    /// How many UAVs that bound is of.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alive_uavs: Option<u32>,
    /// What evenly spaced UAVs on one closed tour through every cell
    /// reach (`Scenario::cyclic_bound`); left out when the vehicle has a
    /// turn radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cyclic_bound: Option<f64>,
    /// With an energy model: the long-run bound with recharging
    /// (`Scenario::recharge_bound`), beside the usual one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recharge_bound: Option<f64>,
    /// The run is shorter than the bound its ratios are of
    /// (`Scenario::shorter_than_bound`): they are not results.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub ratio_not_a_result: bool,
    pub variants: Vec<VariantSummary>,
}

/// A finished run: the summary plus what the outputs need.
pub struct RunResults {
    pub summary: Summary,
    /// Per variant, per tick (index `i` = tick `i + 1`): max age and mean
    /// age averaged over trials.
    pub curves: Vec<(Vec<f64>, Vec<f64>)>,
    /// Per variant, per tick: the max weighted age averaged over trials
    /// (each empty without priorities).
    pub weighted: Vec<Vec<f64>>,
    /// Per variant, the paths of its first trial, when recorded.
    pub paths: Vec<Option<Vec<surveil_world::paths::PathTail>>>,
    /// The grid the run used.
    pub grid: surveil_world::Grid,
    /// Wall-clock figures per variant and trial: kept out of the summary,
    /// which must not depend on the machine.
    pub timing: Vec<Vec<crate::runtime::Timing>>,
    /// The scenario's planned events (failures, partitions), for the
    /// markers on the max-age plot.
    pub events: Vec<crate::lab::recovery::Event>,
}

/// The bounds a variant's worst ages are compared with.
pub(super) struct Bounds {
    pub(super) lower: f64,
    pub(super) alive: Option<f64>,
    pub(super) cyclic: Option<f64>,
    pub(super) weighted: Option<f64>,
}

pub(super) fn summarise(
    variant: &ResolvedVariant,
    runs: &[TrialOutcome],
    bounds: Bounds,
    events: &[crate::lab::recovery::Event],
) -> VariantSummary {
    let worst: Vec<i64> = runs.iter().map(|r| r.metrics.worst_age).collect();
    let n = worst.len() as f64;
    let mean = worst.iter().map(|&w| w as f64).sum::<f64>() / n;
    let var = worst
        .iter()
        .map(|&w| (w as f64 - mean).powi(2))
        .sum::<f64>()
        / (n - 1.0).max(1.0);
    let messages = runs.iter().fold(
        surveil_world::reports::MessageCounts::default(),
        |mut m, r| {
            m.add(&r.events.messages);
            m
        },
    );
    VariantSummary {
        name: variant.name.clone(),
        policy: variant.policy.clone(),
        motion: variant.motion.clone(),
        worst_age_mean: mean,
        worst_age_std: var.sqrt(),
        worst_age_min: worst.iter().copied().min().unwrap_or(0),
        worst_age_max: worst.iter().copied().max().unwrap_or(0),
        ratio: mean / bounds.alive.unwrap_or(bounds.lower),
        full_fleet_ratio: bounds.alive.map(|_| mean / bounds.lower),
        cyclic_ratio: bounds.cyclic.map(|b| mean / b),
        mean_max_age: runs.iter().map(|r| r.metrics.mean_max_age).sum::<f64>() / n,
        mean_age: runs.iter().map(|r| r.metrics.mean_age).sum::<f64>() / n,
        worst_ages: worst,
        max_weighted_age: WeightedAges::of(
            runs.iter()
                .filter_map(|r| r.metrics.worst_weighted_age)
                .collect(),
            bounds.weighted,
        ),
        plan_disagreeing_ticks: runs
            .iter()
            .map(|r| r.events.plan_agreement.disagreeing_ticks)
            .sum(),
        messages,
        update_bytes: UpdateBytes::of(&messages),
        events: runs.iter().map(|r| r.events.clone()).collect(),
        recovery: crate::lab::recovery::summarise(
            events,
            &runs
                .iter()
                .map(|r| &r.series.max_age[..])
                .collect::<Vec<_>>(),
        ),
        endurance: runs.iter().filter_map(|r| r.endurance.clone()).collect(),
    }
}

pub(super) fn mean_weighted(runs: &[TrialOutcome]) -> Vec<f64> {
    let n = runs.len() as f64;
    let mut out = vec![0.0; runs[0].series.max_weighted_age.len()];
    for r in runs {
        for (o, w) in out.iter_mut().zip(&r.series.max_weighted_age) {
            *o += w / n;
        }
    }
    out
}

pub(super) fn mean_curves(runs: &[TrialOutcome]) -> (Vec<f64>, Vec<f64>) {
    let len = runs[0].series.max_age.len();
    let n = runs.len() as f64;
    let mut max = vec![0.0; len];
    let mut mean = vec![0.0; len];
    for r in runs {
        for i in 0..len {
            max[i] += r.series.max_age[i] as f64 / n;
            mean[i] += r.series.mean_age[i] / n;
        }
    }
    (max, mean)
}
