//! The scenario file as written: serde types only. Every table rejects
//! unknown fields; what the values may be is [`super::validate`]'s business,
//! what they turn into is [`super::build`]'s.

use crate::runtime::RuntimeSpec;
use serde::{Deserialize, Serialize};
use surveil_agents::PolicySpec;
use surveil_world::comms::CommsSpec;
use surveil_world::energy::{BaseSpec, EnergySpec};
use surveil_world::failure::FailureSpec;
use surveil_world::health::HealthSpec;
use surveil_world::motion::MotionSpec;
use surveil_world::priority::PrioritySpec;
use surveil_world::sensor::SensingSpec;

/// Starting positions of the UAVs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StartKind {
    /// Each UAV at the centre of a uniformly random cell, with a uniformly
    /// random heading: the paper's "random location", on a cell centre so
    /// that with `V` = one cell per tick a UAV flies "from one cell center
    /// to the next one" (paper footnote 14).
    #[default]
    Random,
    /// Uniformly random points of the area (not snapped to centres).
    RandomPoint,
    /// All UAVs at the centre of the lower-left cell, heading +x (Fig. 7).
    Corner,
    /// The positions listed in `uav.positions`, heading +x.
    Explicit,
}

/// Initial ages of the cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AgesKind {
    /// Every cell age 0 at tick 0 (the paper's setting).
    #[default]
    Zero,
    /// Every cell a uniformly random whole age in `0..=max`.
    Random,
}

/// `[area]`: the target area and its cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Area {
    /// Width of the target area (length units; the paper normalises to 1).
    #[serde(default = "one")]
    pub width: f64,
    #[serde(default = "one")]
    pub height: f64,
    /// Sensor footprint radius; the cell side is `2·r_sensor` (the paper's
    /// "approximate cellular decomposition": one footprint per cell).
    pub r_sensor: f64,
    /// Cell side, if given instead of deriving it from `r_sensor`; it must
    /// then equal `2·r_sensor`, since a footprint is one cell.
    #[serde(default)]
    pub cell: Option<f64>,
}

/// `[uav]`: the swarm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uav {
    pub count: u32,
    /// Speed, length units per tick.
    pub speed: f64,
    #[serde(default)]
    pub start: StartKind,
    /// With `start = "explicit"`: one `[x, y]` per UAV. A list of lists
    /// rather than pairs, so that a third coordinate is reported instead
    /// of dropped.
    #[serde(default)]
    pub positions: Vec<Vec<f64>>,
    /// `[[uav.fleet]]`: a heterogeneous fleet as groups of like UAVs,
    /// ids given in group order; their counts must add up to `count`.
    /// Empty: every UAV flies `speed` with the scenario's motion model.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fleet: Vec<FleetGroup>,
    /// `[uav.energy]`: every UAV's tank (a fleet group's own `energy`
    /// replaces it for its UAVs); none: UAVs fly for ever.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy: Option<EnergySpec>,
    /// UAVs that start on the ground at the bases (the last ids), with an
    /// energy model.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub spares: u32,
    /// `[uav.health]`: how every UAV wears (a fleet group's own `health`
    /// replaces it for its UAVs); none: UAVs never wear. Needs an energy
    /// model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub health: Option<HealthSpec>,
}

/// `[[uav.fleet]]`: `count` UAVs sharing one airframe. Each field left
/// out takes the scenario's value (`[uav] speed`, `[area] r_sensor`, the
/// variant's or `[motion]` model).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FleetGroup {
    pub count: u32,
    /// Length units per tick.
    #[serde(default)]
    pub speed: Option<f64>,
    /// Sensor footprint radius. The grid has one cell size, a footprint
    /// each, so it must equal `[area] r_sensor`: the field is accepted to
    /// say so, not to vary (see `check_fleet`).
    #[serde(default)]
    pub r_sensor: Option<f64>,
    /// This group's vehicle model, in place of the variant's or the
    /// scenario's for these UAVs (in every variant).
    #[serde(default)]
    pub motion: Option<MotionSpec>,
    /// This group's tank, in place of `[uav.energy]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy: Option<EnergySpec>,
    /// How this group wears, in place of `[uav.health]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub health: Option<HealthSpec>,
}

/// `[ages]`: the cells' ages at tick 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Ages {
    #[serde(default)]
    pub initial: AgesKind,
    /// Largest initial age; only with `initial = "random"`.
    #[serde(default)]
    pub max: Option<i64>,
}

/// `[[variants]]`: one policy (and optionally motion model) compared on
/// the same starts as the others.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    /// Name in the results and in file names under `--out`; default: the
    /// policy's name. Letters, digits, `-`, `_` and `.` only.
    #[serde(default)]
    pub name: Option<String>,
    pub policy: PolicySpec,
    #[serde(default)]
    pub motion: Option<MotionSpec>,
    /// A weights file written by `surveil tune` (path relative to the
    /// scenario file) whose weights replace the policy's own.
    #[serde(default)]
    pub weights: Option<String>,
}

/// A scenario file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub description: Option<String>,
    /// Master seed: every random draw of a run derives from it.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// Independent trials (different starts), run in parallel.
    #[serde(default = "one_u32")]
    pub trials: u32,
    /// Ticks per trial.
    pub ticks: i64,
    /// Ticks at the start excluded from the worst-age window, so the
    /// transient from the initial ages does not count as steady state.
    #[serde(default)]
    pub warmup: i64,
    pub area: Area,
    pub uav: Uav,
    #[serde(default)]
    pub ages: Ages,
    #[serde(default)]
    pub motion: MotionSpec,
    /// `[sensing]`: which passes count as seeing a cell (`rule = "tick" |
    /// "swept" | "dwell"`, default dwell; see `surveil_world::sensor`).
    #[serde(default)]
    pub sensing: SensingSpec,
    /// The policy when there are no `[[variants]]`.
    #[serde(default)]
    pub policy: Option<PolicySpec>,
    #[serde(default)]
    pub variants: Vec<Variant>,
    /// `[runtime]`: deadlines of the concurrent run modes.
    #[serde(default)]
    pub runtime: RuntimeSpec,
    /// `[[failures]]`: planned UAV failures.
    #[serde(default)]
    pub failures: Vec<FailureSpec>,
    /// `[comms]`: failure detection by the agents, lost and late messages,
    /// partitions.
    #[serde(default)]
    pub comms: CommsSpec,
    /// `[priorities]`: weighted areas; the objective becomes the maximum
    /// weighted age, reported beside the plain one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub priorities: Option<PrioritySpec>,
    /// `[trace]`: `surveil run --out` writes a trace of every trial, as
    /// with `--trace` ([`crate::lab::trace`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trace: Option<crate::lab::scenario::trace_spec::TraceSpec>,
    /// `[[bases]]`: where UAVs with an energy model land and recharge.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bases: Vec<BaseSpec>,
}

fn one() -> f64 {
    1.0
}
fn one_u64() -> u64 {
    1
}
fn one_u32() -> u32 {
    1
}
fn is_zero(n: &u32) -> bool {
    *n == 0
}
