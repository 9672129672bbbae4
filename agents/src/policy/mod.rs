//! Where a UAV flies next. The policies, one file each:
//! - [`target`]: target-based, fly to the cell of highest value
//!   `max(T_j + w0·d_ij, 0)` (paper §2);
//! - [`sum_of_value`]: the vector sum of every cell's value over distance
//!   (paper footnote 8);
//! - [`potential_field`]: four quadrant sensors and a linear map to a
//!   heading (after Tumer et al.);
//! - [`planning`]: the longest path over a horizon of 1–3 moves;
//! - [`random`]: a random heading every tick.
//! - [`mrp`]: multi-agent reactive policy, the target value plus a term
//!   for the nearest peer's distance (paper §3);
//! - [`sd`]: space decomposition, one rectangle per UAV found by a GA and
//!   a bottleneck assignment replicated in every agent (paper §3).
//!
//! Adding a policy is one new file, one variant of [`PolicySpec`] and one
//! arm of [`PolicySpec::build`].

pub mod mrp;
pub mod planning;
pub mod potential_field;
pub mod random;
pub mod sd;
pub mod sum_of_value;
pub mod target;

use crate::distance::DistanceSpec;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use surveil_world::messages::UavId;
use surveil_world::{AgeMap, Grid, Point, Pose, Tick};

/// What a policy knows when it decides: the agent's own map copy, its own
/// pose, and the peers' poses as last heard (one tick old), sorted by id.
pub struct Context<'a> {
    pub grid: &'a Grid,
    pub map: &'a AgeMap,
    pub now: Tick,
    pub me: UavId,
    pub pose: Pose,
    pub peers: &'a [(UavId, Pose)],
    /// Speed, length units per tick.
    pub speed: f64,
    pub r_sensor: f64,
}

/// A decision rule, called once per tick.
pub trait Policy: Send {
    /// The point to fly toward during this tick.
    fn decide(&mut self, ctx: &Context) -> Point;
    /// Hash of the current plan, for replicated planners; 0 otherwise.
    fn plan_hash(&self) -> u64 {
        0
    }
}

/// What a policy needs to be built for one UAV.
pub struct BuildArgs {
    pub uav: UavId,
    pub speed: f64,
    /// The agent's own seeded stream (purpose `Policy`).
    pub rng: ChaCha8Rng,
    /// Scenario seed and trial, for streams every agent must share
    /// (replicated planning draws `stream(seed, trial, 0, Purpose::Plan)`).
    pub seed: u64,
    pub trial: u64,
}

/// A policy and its parameters, as a scenario names it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "policy", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PolicySpec {
    /// Target-based: `V_j = max(T_j + w0·d_ij, 0)`, fly to the maximum.
    Target {
        /// Ticks per unit distance; `None` means the paper's `-1/V`.
        #[serde(default)]
        w0: Option<f64>,
        #[serde(default)]
        distance: DistanceSpec,
    },
    /// Sum of value: fly one step along `Σ_j (V_j / d_j)·unit(c_j - p)`
    /// with the target policy's `V_j`.
    SumOfValue {
        /// Ticks per unit distance; `None` means `-1/V`, the same value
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
        /// Moves looked ahead; the paper uses 1, 2 and 3 (0 plans as 1).
        /// The cost grows as `20^horizon` labels per tick at worst.
        horizon: u32,
    },
    /// A uniformly random heading every tick. Written with braces: serde
    /// does not apply `deny_unknown_fields` to the unit variants of an
    /// internally tagged enum, and a misspelt field must not pass silently.
    Random {},
    /// Multi-agent reactive policy:
    /// `V_j = max(T_j + w0·d_ij + w1·min_{k≠i} d_kj, 0)`.
    Mrp {
        /// Ticks per unit distance to the cell; `None` means `-1/V`.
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
    },
    /// Space decomposition: a replicated GA partition plus bottleneck
    /// assignment, then the target policy inside the own rectangle.
    Sd(#[serde(default)] sd::SdSettings),
}

impl PolicySpec {
    /// The short name results use for this policy (`target`, ...).
    pub fn name(&self) -> String {
        match self {
            PolicySpec::Target { .. } => "target".into(),
            PolicySpec::SumOfValue { .. } => "sum-of-value".into(),
            PolicySpec::PotentialField { .. } => "potential-field".into(),
            PolicySpec::Planning { horizon } => format!("planning-h{horizon}"),
            PolicySpec::Random {} => "random".into(),
            PolicySpec::Mrp { .. } => "mrp".into(),
            PolicySpec::Sd(_) => "sd".into(),
        }
    }

    /// Resolves a distance model that needs the vehicle's minimum turn
    /// radius (`MotionSpec::turn_radius`; `None` for a vehicle that turns
    /// on the spot). Call it once when the scenario is resolved.
    pub fn with_turn_radius(self, vehicle: Option<f64>) -> Self {
        match self {
            PolicySpec::Target { w0, distance } => PolicySpec::Target {
                w0,
                distance: distance.with_turn_radius(vehicle),
            },
            PolicySpec::SumOfValue { w0, distance } => PolicySpec::SumOfValue {
                w0,
                distance: distance.with_turn_radius(vehicle),
            },
            PolicySpec::Mrp {
                w0,
                w1,
                per_uav,
                distance,
            } => PolicySpec::Mrp {
                w0,
                w1,
                per_uav,
                distance: distance.with_turn_radius(vehicle),
            },
            other => other,
        }
    }

    /// The policy for one UAV.
    pub fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        match self {
            PolicySpec::Target { w0, distance } => Box::new(target::TargetPolicy::new(
                w0.unwrap_or(-1.0 / args.speed),
                distance.build(),
            )),
            PolicySpec::SumOfValue { w0, distance } => {
                Box::new(sum_of_value::SumOfValuePolicy::new(
                    w0.unwrap_or(-1.0 / args.speed),
                    distance.build(),
                ))
            }
            PolicySpec::PotentialField { weights } => {
                Box::new(potential_field::PotentialFieldPolicy::new(*weights))
            }
            PolicySpec::Planning { horizon } => {
                Box::new(planning::PlanningPolicy::new(*horizon as usize))
            }
            PolicySpec::Random {} => Box::new(random::RandomPolicy::new(args.rng)),
            PolicySpec::Mrp { distance, .. } => Box::new(mrp::MrpPolicy::new(
                self.mrp_weights(args.uav, args.speed),
                distance.build(),
            )),
            PolicySpec::Sd(settings) => Box::new(sd::SdPolicy::new(
                args.uav,
                args.seed,
                args.trial,
                settings.clone(),
            )),
        }
    }

    /// How many per-UAV MRP weight pairs the spec holds (`None` for other
    /// policies).
    pub fn mrp_per_uav_len(&self) -> Option<usize> {
        match self {
            PolicySpec::Mrp { per_uav, .. } => Some(per_uav.len()),
            _ => None,
        }
    }

    /// The MRP weights UAV `uav` flies with at speed `speed` (defaults for
    /// any other policy).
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
}

/// Least heading change first, then lower cell id: the paper's tie-break
/// among equally valued cells. A cell under the UAV (no bearing) ranks
/// last, so a UAV with nothing better to do keeps flying.
pub fn heading_change(pose: &Pose, to: Point) -> f64 {
    if pose.pos.dist2(to) < 1e-18 {
        return std::f64::consts::PI + 1.0;
    }
    surveil_world::geometry::wrap_angle(pose.pos.bearing_to(to) - pose.heading).abs()
}

/// Values closer than this (relative) are ties.
pub const TIE_EPS: f64 = 1e-9;

/// Keeps the running best `(value, heading change, cell)`.
#[derive(Clone, Copy, Debug)]
pub struct Best {
    pub value: f64,
    pub turn: f64,
    pub cell: u32,
}

impl Best {
    pub const NONE: Best = Best {
        value: f64::NEG_INFINITY,
        turn: f64::INFINITY,
        cell: u32::MAX,
    };

    /// Offers a candidate; `turn` is computed only when the value ties.
    pub fn offer(&mut self, value: f64, cell: u32, turn: impl FnOnce() -> f64) {
        let tol = TIE_EPS * value.abs().max(1.0);
        if value > self.value + tol {
            *self = Best {
                value,
                turn: turn(),
                cell,
            };
        } else if value >= self.value - tol {
            let t = turn();
            if t < self.turn - 1e-12 || (t <= self.turn + 1e-12 && cell < self.cell) {
                *self = Best {
                    value: self.value.max(value),
                    turn: t,
                    cell,
                };
            }
        }
    }
}
