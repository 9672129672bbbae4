//! The scenario's choice of policy: [`PolicySpec`], the one place that
//! dispatches to the policy files of [`crate::policy`] (building,
//! checking, naming, tunable weights).

use crate::decide::{BuildArgs, Policy, default_w0};
use crate::distance::DistanceSpec;
use crate::policy::{cyclic, mrp, planning, potential_field, random, sd, sum_of_value, target};
use crate::search::SearchMode;
use crate::tuned::Weights;
use serde::{Deserialize, Serialize};
use surveil_world::check::{Checked, FieldError, each, finite, int_in};
use surveil_world::messages::UavId;

/// Largest magnitude of a weight, in ticks per unit distance: far beyond
/// any useful value (tuned weights are a few hundred at the paper's
/// speeds), small enough that no sum of them overflows.
pub const MAX_WEIGHT: f64 = 1e9;

/// Longest planning horizon: the search settles up to `20^h` labels per
/// tick, 160 000 at 4 (the paper stops at 3); 5 would be 3.2 million.
pub const MAX_HORIZON: u32 = 4;

/// A policy by name, without its parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PolicyKind {
    Target,
    SumOfValue,
    PotentialField,
    Planning,
    Random,
    Mrp,
    Sd,
    Cyclic,
}

impl PolicyKind {
    /// The kebab-case name scenario files use.
    pub fn as_str(self) -> &'static str {
        match self {
            PolicyKind::Target => "target",
            PolicyKind::SumOfValue => "sum-of-value",
            PolicyKind::PotentialField => "potential-field",
            PolicyKind::Planning => "planning",
            PolicyKind::Random => "random",
            PolicyKind::Mrp => "mrp",
            PolicyKind::Sd => "sd",
            PolicyKind::Cyclic => "cyclic",
        }
    }
}

impl std::fmt::Display for PolicyKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A policy and its parameters, as a scenario names it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "policy", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PolicySpec {
    /// Target-based: `V_j = max(T_j + w0·d_ij, 0)`, fly to the maximum.
    Target {
        /// Ticks per unit distance; `None` means [`default_w0`].
        #[serde(default)]
        w0: Option<f64>,
        #[serde(default)]
        distance: DistanceSpec,
        /// How the best cell is found; the decisions do not depend on it.
        #[serde(default, skip_serializing_if = "SearchMode::is_pruned")]
        search: SearchMode,
    },
    /// Sum of value: fly one step along `Σ_j (V_j / d_j)·unit(c_j - p)`
    /// with the target policy's `V_j`.
    SumOfValue {
        /// Ticks per unit distance; `None` means [`default_w0`], the value
        /// the target policy uses, so the two differ only in how they
        /// combine the cells.
        #[serde(default)]
        w0: Option<f64>,
        #[serde(default)]
        distance: DistanceSpec,
    },
    /// Four body-frame quadrant sensors (`Σ age/d²`) mapped linearly to a
    /// direction of flight.
    PotentialField {
        /// Rows (forward, left), columns (front-left, back-left,
        /// back-right, front-right); default: each quadrant pulls along
        /// its bisector ([`potential_field::DEFAULT_WEIGHTS`]).
        #[serde(default = "potential_field::default_weights")]
        weights: potential_field::Weights,
    },
    /// Longest path of `horizon` moves through the 20-neighbour cell
    /// graph; results name it `planning-h<horizon>`.
    Planning {
        /// Moves looked ahead, 1 to [`MAX_HORIZON`]; the paper uses 1–3.
        horizon: u32,
    },
    /// A uniformly random heading every tick. Written with braces: serde
    /// does not apply `deny_unknown_fields` to the unit variants of an
    /// internally tagged enum, and a misspelt field must not pass silently.
    Random {},
    /// Multi-agent reactive policy:
    /// `V_j = max(T_j + w0·d_ij + w1·min_{k≠i} d_kj, 0)`.
    Mrp {
        /// Ticks per unit distance to the cell; `None` means [`default_w0`].
        #[serde(default)]
        w0: Option<f64>,
        /// Ticks per unit distance from the nearest peer to the cell;
        /// `None` means `+1/V` (the sign of the paper's Fig. 10 inequality).
        #[serde(default)]
        w1: Option<f64>,
        /// Per-UAV weights indexed by UAV id; a UAV beyond the list uses
        /// `w0`/`w1`. Tuned weights may differ between UAVs (paper §3).
        #[serde(default)]
        per_uav: Vec<mrp::MrpWeights>,
        #[serde(default)]
        distance: DistanceSpec,
        /// How the best cell is found; the decisions do not depend on it.
        #[serde(default, skip_serializing_if = "SearchMode::is_pruned")]
        search: SearchMode,
    },
    /// Space decomposition: a replicated GA partition plus bottleneck
    /// assignment, then the target policy inside the own rectangle.
    Sd(#[serde(default)] sd::SdSettings),
    /// The cyclic strategy: every UAV on one closed tour through every
    /// cell, evenly spaced by a replicated slot assignment.
    Cyclic(#[serde(default)] cyclic::CyclicSettings),
}

impl PolicySpec {
    pub fn kind(&self) -> PolicyKind {
        match self {
            PolicySpec::Target { .. } => PolicyKind::Target,
            PolicySpec::SumOfValue { .. } => PolicyKind::SumOfValue,
            PolicySpec::PotentialField { .. } => PolicyKind::PotentialField,
            PolicySpec::Planning { .. } => PolicyKind::Planning,
            PolicySpec::Random {} => PolicyKind::Random,
            PolicySpec::Mrp { .. } => PolicyKind::Mrp,
            PolicySpec::Sd(_) => PolicyKind::Sd,
            PolicySpec::Cyclic(_) => PolicyKind::Cyclic,
        }
    }

    /// The short name results use for this policy (`target`,
    /// `planning-h2`, ...).
    pub fn name(&self) -> String {
        match self {
            PolicySpec::Planning { horizon } => format!("planning-h{horizon}"),
            other => other.kind().to_string(),
        }
    }

    /// Checks every parameter; field paths are relative to the policy's
    /// table (`w0`, `ga.population`, `per_uav[1].w1`).
    pub fn check(&self) -> Checked {
        let weight = |field: &str, w: Option<f64>| match w {
            Some(x) => finite(field, x, MAX_WEIGHT),
            None => Ok(()),
        };
        match self {
            PolicySpec::Target { w0, distance, .. } | PolicySpec::SumOfValue { w0, distance } => {
                weight("w0", *w0)?;
                distance.check().map_err(|e| e.within("distance"))
            }
            PolicySpec::PotentialField { weights } => {
                for (r, row) in weights.iter().enumerate() {
                    for (c, &w) in row.iter().enumerate() {
                        finite(&format!("weights[{r}][{c}]"), w, MAX_WEIGHT)?;
                    }
                }
                Ok(())
            }
            PolicySpec::Planning { horizon } => int_in("horizon", *horizon, 1, MAX_HORIZON),
            PolicySpec::Random {} => Ok(()),
            PolicySpec::Mrp {
                w0,
                w1,
                per_uav,
                distance,
                ..
            } => {
                weight("w0", *w0)?;
                weight("w1", *w1)?;
                each("per_uav", per_uav, mrp::MrpWeights::check)?;
                distance.check().map_err(|e| e.within("distance"))
            }
            PolicySpec::Sd(settings) => settings.check(),
            PolicySpec::Cyclic(settings) => settings.check(),
        }
    }

    /// Checks the parts that depend on the vehicle: `cyclic` turns through
    /// right angles and reverses at cell centres, which only a vehicle
    /// that turns on the spot (`turn_radius` `None`) can fly. The error
    /// names the motion model's field.
    pub fn check_motion(&self, turn_radius: Option<f64>) -> Checked {
        match (self, turn_radius) {
            (PolicySpec::Cyclic(_), Some(r)) => Err(FieldError::new(
                "model",
                format!("a turn radius of {}", surveil_world::check::num(r)),
                "policy \"cyclic\" needs model = \"kinematic\": its tour turns through right angles and reverses at cell centres (lanes flyable with a turn radius are not built yet)",
            )),
            _ => Ok(()),
        }
    }

    /// Checks the parts that depend on the swarm: per-UAV weights must not
    /// name more UAVs than the scenario has.
    pub fn check_for(&self, uavs: usize) -> Checked {
        if let PolicySpec::Mrp { per_uav, .. } = self
            && per_uav.len() > uavs
        {
            return Err(FieldError::new(
                "per_uav",
                format!("{} pairs", per_uav.len()),
                format!("holds more pairs than the scenario's {uavs} UAVs"),
            ));
        }
        Ok(())
    }

    /// Resolves a distance model that needs the vehicle's minimum turn
    /// radius (`MotionSpec::turn_radius`; `None` for a vehicle that turns
    /// on the spot). Called once when the scenario is resolved.
    pub fn with_turn_radius(mut self, vehicle: Option<f64>) -> Self {
        match &mut self {
            PolicySpec::Target { distance, .. }
            | PolicySpec::SumOfValue { distance, .. }
            | PolicySpec::Mrp { distance, .. } => {
                *distance = distance.clone().with_turn_radius(vehicle);
            }
            _ => {}
        }
        self
    }

    /// This spec finding its cells by `search` (for the policies that
    /// search by area: target, MRP, SD; the others are returned as they
    /// are). The decisions are the same either way: `surveil bench` runs
    /// both to time the plain scan against the pruned search.
    pub fn with_search(mut self, mode: SearchMode) -> Self {
        match &mut self {
            PolicySpec::Target { search, .. } | PolicySpec::Mrp { search, .. } => *search = mode,
            PolicySpec::Sd(settings) => settings.search = mode,
            _ => {}
        }
        self
    }

    /// The policy for one UAV. In a heterogeneous fleet, written weights
    /// are scaled to the UAV's own speed and peers are measured in time
    /// ([`crate::decide::Fleet`]); priority weights reach the policies
    /// that rank cells by age (target, MRP, SD).
    pub fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        let scale = args.fleet.as_ref().map_or(1.0, |f| f.own_scale(args.uav));
        let w0 = |w: &Option<f64>| w.map_or_else(|| default_w0(args.speed), |x| x * scale);
        let weights = args.weights.clone();
        match self {
            PolicySpec::Target {
                w0: w,
                distance,
                search,
            } => Box::new(
                target::TargetPolicy::new(w0(w), distance.model(), *search).with_weights(weights),
            ),
            PolicySpec::SumOfValue { w0: w, distance } => {
                Box::new(sum_of_value::SumOfValuePolicy::new(w0(w), distance.build()))
            }
            PolicySpec::PotentialField { weights } => {
                Box::new(potential_field::PotentialFieldPolicy::new(*weights))
            }
            PolicySpec::Planning { horizon } => {
                Box::new(planning::PlanningPolicy::new(*horizon as usize))
            }
            PolicySpec::Random {} => Box::new(random::RandomPolicy::new(args.rng)),
            PolicySpec::Mrp {
                distance,
                search,
                w0: given0,
                w1: given1,
                per_uav,
            } => {
                let mut w = self.mrp_weights(args.uav, args.speed);
                // Written weights (not the analytic defaults, which use
                // the own speed already) are scaled to the own speed.
                let written = per_uav.get(args.uav as usize).is_some();
                if written || given0.is_some() {
                    w.w0 *= scale;
                }
                if written || given1.is_some() {
                    w.w1 *= scale;
                }
                Box::new(
                    mrp::MrpPolicy::new(w, distance.build())
                        .with_search(*search)
                        .with_fleet(args.fleet.clone(), args.speed)
                        .with_weights(weights),
                )
            }
            PolicySpec::Sd(settings) => Box::new(
                sd::SdPolicy::new(args.uav, args.seed, args.trial, settings.clone())
                    .with_fleet(args.fleet.clone())
                    .with_weights(weights),
            ),
            PolicySpec::Cyclic(settings) => Box::new(
                cyclic::CyclicPolicy::new(args.uav, settings.clone())
                    .with_fleet(args.fleet.clone()),
            ),
        }
    }

    /// The MRP weights UAV `uav` flies with at speed `speed` (the analytic
    /// ones for any other policy).
    pub fn mrp_weights(&self, uav: UavId, speed: f64) -> mrp::MrpWeights {
        let analytic = mrp::MrpWeights::analytic(speed);
        match self {
            PolicySpec::Mrp {
                w0, w1, per_uav, ..
            } => per_uav
                .get(uav as usize)
                .copied()
                .unwrap_or(mrp::MrpWeights {
                    w0: w0.unwrap_or(analytic.w0),
                    w1: w1.unwrap_or(analytic.w1),
                }),
            _ => analytic,
        }
    }

    /// The tunable weights this spec flies with, for `uavs` UAVs at
    /// `speed` (defaults filled in); `None` for a policy without any.
    pub fn weights(&self, speed: f64, uavs: usize) -> Option<Weights> {
        match self {
            PolicySpec::Target { w0, .. } => Some(Weights::Target {
                w0: w0.unwrap_or_else(|| default_w0(speed)),
            }),
            PolicySpec::Mrp { .. } => Some(Weights::Mrp {
                per_uav: (0..uavs as UavId)
                    .map(|u| self.mrp_weights(u, speed))
                    .collect(),
            }),
            _ => None,
        }
    }

    /// This spec with `w` in place of its own weights (the rest, e.g. the
    /// distance model, kept), or why they do not fit it.
    pub fn with_weights(&self, w: &Weights) -> Result<PolicySpec, String> {
        match (self, w) {
            (
                PolicySpec::Target {
                    distance, search, ..
                },
                Weights::Target { w0 },
            ) => Ok(PolicySpec::Target {
                w0: Some(*w0),
                distance: distance.clone(),
                search: *search,
            }),
            (
                PolicySpec::Mrp {
                    w0,
                    w1,
                    distance,
                    search,
                    ..
                },
                Weights::Mrp { per_uav },
            ) => Ok(PolicySpec::Mrp {
                w0: *w0,
                w1: *w1,
                per_uav: per_uav.clone(),
                distance: distance.clone(),
                search: *search,
            }),
            _ => Err(format!(
                "weights for policy {:?} do not fit policy {:?}",
                w.kind().as_str(),
                self.name()
            )),
        }
    }
}
