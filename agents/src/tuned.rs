//! Tunable weights: what an optimiser may change in a policy, and what a
//! weights file stores. A policy exposes its weights through
//! [`crate::PolicySpec::weights`] and takes new ones through
//! [`crate::PolicySpec::with_weights`], so a tuner never needs to know
//! which policy it tunes.
//!
//! Weights are stored in ticks per unit distance. The parameter vector a
//! tuner searches is the same weights in units of `1/V` (times the
//! speed), so one search box suits every speed: the paper's analytic
//! values are `w0 = −1`, `w1 = +1` there.

use crate::PolicyKind;
use crate::policy::mrp::MrpWeights;
use serde::{Deserialize, Serialize};
use surveil_world::check::{Checked, each, finite};

/// A policy's tunable weights, in ticks per unit distance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "policy", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Weights {
    /// The target policy's `w0`.
    Target { w0: f64 },
    /// MRP: one `(w0, w1)` pair per UAV, in id order.
    Mrp { per_uav: Vec<MrpWeights> },
}

/// One shared set of weights for every UAV, or one set per UAV.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    Shared,
    PerUav,
}

impl Weights {
    pub fn kind(&self) -> PolicyKind {
        match self {
            Weights::Target { .. } => PolicyKind::Target,
            Weights::Mrp { .. } => PolicyKind::Mrp,
        }
    }

    /// Every weight finite and at most [`crate::spec::MAX_WEIGHT`] in size.
    pub fn check(&self) -> Checked {
        match self {
            Weights::Target { w0 } => finite("w0", *w0, crate::spec::MAX_WEIGHT),
            Weights::Mrp { per_uav } => each("per_uav", per_uav, MrpWeights::check),
        }
    }

    /// The parameter vector in units of `1/V`: the first UAV's weights
    /// when shared, every UAV's in id order when per UAV.
    pub fn params(&self, speed: f64, layout: Layout) -> Vec<f64> {
        match self {
            Weights::Target { w0 } => vec![w0 * speed],
            Weights::Mrp { per_uav } => {
                let n = match layout {
                    Layout::Shared => per_uav.len().min(1),
                    Layout::PerUav => per_uav.len(),
                };
                per_uav[..n]
                    .iter()
                    .flat_map(|w| [w.w0 * speed, w.w1 * speed])
                    .collect()
            }
        }
    }

    /// The search box of [`Weights::params`]: `w0` in `[−10, 0]` (never
    /// reward distance), `w1` in `[−10, 20]` (the analytic `+1` well
    /// inside; crowding-averse weights up to 20 cells' worth of peer
    /// distance).
    pub fn bounds(&self, layout: Layout) -> Vec<(f64, f64)> {
        let n = self.params(1.0, layout).len();
        match self {
            Weights::Target { .. } => vec![(-10.0, 0.0); n],
            Weights::Mrp { .. } => (0..n / 2)
                .flat_map(|_| [(-10.0, 0.0), (-10.0, 20.0)])
                .collect(),
        }
    }

    /// Weights of the same shape from a parameter vector (see
    /// [`Weights::params`]); a shared vector is repeated for every UAV.
    pub fn from_params(&self, x: &[f64], speed: f64) -> Weights {
        match self {
            Weights::Target { .. } => Weights::Target { w0: x[0] / speed },
            Weights::Mrp { per_uav } => {
                let pairs: Vec<MrpWeights> = x
                    .chunks(2)
                    .map(|c| MrpWeights {
                        w0: c[0] / speed,
                        w1: c[1] / speed,
                    })
                    .collect();
                Weights::Mrp {
                    per_uav: (0..per_uav.len()).map(|i| pairs[i % pairs.len()]).collect(),
                }
            }
        }
    }

    /// The paper's analytic weights in the same shape (`w0 = −1/V`,
    /// `w1 = +1/V`): the baseline a tuning result is checked against.
    pub fn analytic(&self, speed: f64) -> Weights {
        let layout = Layout::PerUav;
        let ones: Vec<f64> = match self {
            Weights::Target { .. } => vec![-1.0],
            Weights::Mrp { .. } => {
                let n = self.params(1.0, layout).len() / 2;
                (0..n).flat_map(|_| [-1.0, 1.0]).collect()
            }
        };
        self.from_params(&ones, speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_round_trip_in_units_of_one_over_v() {
        let w = Weights::Mrp {
            per_uav: vec![
                MrpWeights { w0: -4.0, w1: 8.0 },
                MrpWeights { w0: -2.0, w1: 6.0 },
            ],
        };
        let x = w.params(0.5, Layout::PerUav);
        assert_eq!(x, vec![-2.0, 4.0, -1.0, 3.0]);
        assert_eq!(w.from_params(&x, 0.5), w);
        let shared = w.params(0.5, Layout::Shared);
        assert_eq!(shared, vec![-2.0, 4.0]);
        assert_eq!(
            w.from_params(&shared, 0.5),
            Weights::Mrp {
                per_uav: vec![MrpWeights { w0: -4.0, w1: 8.0 }; 2]
            }
        );
        assert_eq!(w.bounds(Layout::PerUav).len(), 4);
        let t = Weights::Target { w0: -3.0 };
        assert_eq!(t.analytic(0.25), Weights::Target { w0: -4.0 });
        assert_eq!(t.bounds(Layout::Shared), vec![(-10.0, 0.0)]);
    }
}
