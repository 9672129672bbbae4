//! `policy = "mrp"` as a scenario writes it: the weights `w0`, `w1`
//! (shared, or one pair per UAV) and their units, the distance model,
//! the search.
//!
//! **Units.** `units = "scaled"` reads the weights in the scenario's own
//! units ([`crate::scale`]: ticks of age per unit distance times `s/B`),
//! so one pair means the same on any area, speed and swarm size; that is
//! what `surveil tune` writes and what the default pair ([`DEFAULT`]) is.
//! Without `units` (`"distance"`), written weights are ticks per unit
//! distance at the scenario's `[uav] speed`, as in every file written
//! before the scaling: those files load with the meaning they had.
//!
//! **Pairs.** `per_uav` holds any number of pairs, by UAV id, and UAV `i`
//! flies pair `i mod n`: a list of one is a shared pair, a list tuned
//! for `m` UAVs runs any other `m′` (extra pairs are unused, missing ones
//! repeat from the first), in a scenario and in a weights file alike.
//! `per_uav` with `w0`/`w1` beside it is refused, since the shared pair
//! would never be used.
//!
//! **Spread: symmetry broken by a rule.** UAVs that fly one pair and meet
//! stay together (equal inputs, equal decisions), which is why one shared
//! pair does 1.7–2× worse than a tuned pair per UAV in Table 1. `spread`
//! breaks the tie without a fitted table: UAV `i` flies
//! `w0·(1 + σ0·q0(i))`, `w1·(1 + σ1·q1(i))`, where `q(i) = 2·frac((i+1)·α) − 1`
//! with `α` the golden ratio's fraction for `w0` and `√2 − 1` for `w1`:
//! low-discrepancy sequences, so any `m` UAVs' factors spread evenly over
//! `[1 − σ, 1 + σ]`, UAV `i`'s weights do not depend on the swarm's size,
//! and the two weights vary independently.

use super::MrpPolicy;
use crate::decide::{BuildArgs, Policy};
use crate::distance::DistanceSpec;
use crate::policy::def::{MAX_WEIGHT, PolicyDef, Tunable, TuneEnv, check_weight};
use crate::search::SearchMode;
use serde::{Deserialize, Serialize};
use surveil_world::check::{Checked, FieldError, each, finite};
use surveil_world::messages::UavId;

/// One UAV's MRP weights, in the spec's [`WeightUnits`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrpWeights {
    pub w0: f64,
    pub w1: f64,
}

/// `policy = "mrp"` with no weights: this pair in scaled units
/// ([`crate::scale`]) with [`DEFAULT_SPREAD`], found by `surveil tune`
/// over a family (`experiments/weights/mrp-family.toml` records it and
/// its checks; `experiments/README.md`, *MRP's default*):
///
/// - **family**: `experiments/mrp-family/train/*.toml` (6 rectangles of
///   aspect 1–6, 3–12 UAVs, tick and dwell), objective the worst over
///   them of mean worst age / lower bound; checked on those and on the 6
///   of `experiments/mrp-family/held-out/`, on trials no evaluation saw;
/// - **budget**: the rule's (`TuneOptions::budget`): population 8 (twice
///   the 4 parameters, pair and spread), 50 generations, 16 trials an
///   evaluation, ISIS seed 1; started from the pair a 20-generation,
///   8-trial tune of the same family found from Table 1's mean tunings;
/// - **found**: worst training ratio 3.11 in the last generation; on the
///   scenarios' own 8 trials 2.38–3.05 (train) and 2.39–3.14 (held out),
///   better than the target policy on every UAV in all 12; above 3× in 3
///   of 12 (r18x12-10-dwell 3.05, r24x4-4-tick 3.14, r42x7-3-dwell 3.07).
pub const DEFAULT: MrpWeights = MrpWeights {
    w0: -1.7730294645000328,
    w1: 2.0694428709787402,
};

/// The spread that goes with [`DEFAULT`], found with it: `w0` spread
/// widely between UAVs, `w1` almost not (the family tune moved it from
/// 0.67 to 0.05).
pub const DEFAULT_SPREAD: Spread = Spread {
    w0: 0.6288247538547606,
    w1: 0.05125501568829556,
};

/// How far UAVs' weights spread around the pair (module doc, *Spread*):
/// `σ0`, `σ1`, each in `[0, 1)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    pub w0: f64,
    pub w1: f64,
}

impl Spread {
    /// `q(i) = 2·frac((i+1)·α) − 1` for each weight (module doc).
    pub fn factors(&self, uav: UavId) -> (f64, f64) {
        const GOLDEN: f64 = 0.618_033_988_749_894_8;
        const SILVER: f64 = std::f64::consts::SQRT_2 - 1.0;
        let q = |a: f64| 2.0 * ((uav as f64 + 1.0) * a).fract() - 1.0;
        (1.0 + self.w0 * q(GOLDEN), 1.0 + self.w1 * q(SILVER))
    }

    fn check(&self) -> Checked {
        for (f, x) in [("w0", self.w0), ("w1", self.w1)] {
            if !(0.0..1.0).contains(&x) {
                return Err(FieldError::new(
                    f,
                    surveil_world::check::num(x),
                    "must be a number from 0 up to (not including) 1",
                ));
            }
        }
        Ok(())
    }
}

impl MrpWeights {
    /// The two-cell analysis' weights for speed `v`, in ticks per unit
    /// distance: `w0 = −1/V`, `w1 = +1/V` (see the module docs of
    /// [`super`] for the sign).
    pub fn analytic(v: f64) -> Self {
        Self {
            w0: crate::decide::default_w0(v),
            w1: 1.0 / v,
        }
    }

    /// Both weights finite and at most [`MAX_WEIGHT`] in size.
    pub fn check(&self) -> Checked {
        finite("w0", self.w0, MAX_WEIGHT)?;
        finite("w1", self.w1, MAX_WEIGHT)
    }

    fn times(self, k: f64) -> Self {
        Self {
            w0: self.w0 * k,
            w1: self.w1 * k,
        }
    }
}

/// What a written weight is measured in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WeightUnits {
    /// Ticks per unit distance at the scenario's `[uav] speed` (files
    /// written before the scaling; left out of a results file).
    #[default]
    Distance,
    /// Ticks per unit distance times `s/B` ([`crate::scale`]).
    Scaled,
}

impl WeightUnits {
    pub fn is_distance(&self) -> bool {
        *self == WeightUnits::Distance
    }
}

/// The multi-agent reactive policy:
/// `V_j = max(T_j + w0·d_ij + w1·min_{k≠i} d_kj, 0)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrpSpec {
    /// The weight of the distance to the cell; `None`: [`DEFAULT`]'s.
    #[serde(default)]
    pub w0: Option<f64>,
    /// The weight of the nearest peer's distance to the cell (positive:
    /// the sign of the paper's Fig. 10 inequality); `None`: [`DEFAULT`]'s.
    #[serde(default)]
    pub w1: Option<f64>,
    /// Per-UAV weights: UAV `i` flies `per_uav[i mod len]` (module doc).
    /// Tuned weights may differ between UAVs (paper §3).
    #[serde(default)]
    pub per_uav: Vec<MrpWeights>,
    /// What the written weights are measured in.
    #[serde(default, skip_serializing_if = "WeightUnits::is_distance")]
    pub units: WeightUnits,
    /// Each UAV's weights spread around the pair by a rule (module doc);
    /// `None`: no spread where weights are written, [`DEFAULT_SPREAD`]
    /// where none are.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread: Option<Spread>,
    #[serde(default)]
    pub distance: DistanceSpec,
    /// How the best cell is found; the decisions do not depend on it.
    #[serde(default, skip_serializing_if = "SearchMode::is_pruned")]
    pub search: SearchMode,
}

impl MrpSpec {
    /// The weights UAV `uav` flies, in ticks per unit distance at the
    /// scenario's speed, before a fleet's scaling: its pair (`i mod n`),
    /// else the shared one, a weight left out taking [`DEFAULT`]'s, then
    /// spread ([`MrpSpec::spread_of`]); `per_distance` is `B/s`, the size
    /// of a scaled unit.
    pub fn weights_of(&self, uav: UavId, per_distance: f64) -> MrpWeights {
        let default = DEFAULT.times(per_distance);
        let written = match self.units {
            WeightUnits::Distance => 1.0,
            WeightUnits::Scaled => per_distance,
        };
        let base = if self.per_uav.is_empty() {
            MrpWeights {
                w0: self.w0.map_or(default.w0, |w| w * written),
                w1: self.w1.map_or(default.w1, |w| w * written),
            }
        } else {
            self.per_uav[uav as usize % self.per_uav.len()].times(written)
        };
        match self.spread_of() {
            Some(s) => {
                let (f0, f1) = s.factors(uav);
                MrpWeights {
                    w0: base.w0 * f0,
                    w1: base.w1 * f1,
                }
            }
            None => base,
        }
    }

    /// The spread flown: the written one, else [`DEFAULT_SPREAD`] when no
    /// weight is written (the default pair), else none.
    pub fn spread_of(&self) -> Option<Spread> {
        let written = self.w0.is_some() || self.w1.is_some() || !self.per_uav.is_empty();
        self.spread.or((!written).then_some(DEFAULT_SPREAD))
    }
}

impl PolicyDef for MrpSpec {
    const NAME: &'static str = "mrp";

    /// Every weight checked; a shared pair beside `per_uav` is refused
    /// (it would never be flown: module doc, *Pairs*).
    fn check(&self) -> Checked {
        check_weight("w0", self.w0)?;
        check_weight("w1", self.w1)?;
        each("per_uav", &self.per_uav, MrpWeights::check)?;
        if let Some(s) = &self.spread {
            s.check().map_err(|e| e.within("spread"))?;
        }
        if !self.per_uav.is_empty() {
            for (field, w) in [("w0", self.w0), ("w1", self.w1)] {
                if let Some(w) = w {
                    return Err(FieldError::new(
                        field,
                        surveil_world::check::num(w),
                        "is never flown beside `per_uav` (UAV i flies per_uav[i mod n]): give one or the other",
                    ));
                }
            }
        }
        self.distance.check().map_err(|e| e.within("distance"))
    }

    fn resolve(&mut self, turn_radius: Option<f64>) {
        self.distance = self.distance.clone().with_turn_radius(turn_radius);
    }

    fn set_search(&mut self, mode: SearchMode) {
        self.search = mode;
    }

    /// Weights in ticks per unit distance at the scenario's speed
    /// ([`MrpSpec::weights_of`]), scaled to the own speed (a fleet's
    /// `V/V_i`).
    fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        let w = self
            .weights_of(args.uav, args.scale.per_distance())
            .times(args.own_scale());
        Box::new(
            MrpPolicy::new(w, self.distance.build())
                .with_search(self.search)
                .with_fleet(args.fleet, args.speed)
                .with_priorities(args.priorities),
        )
    }

    /// One `(w0, w1)` pair shared by every UAV with its spread
    /// `(σ0, σ1)`, or one pair per UAV, in scaled units ([`crate::scale`]),
    /// so one box suits every scenario: `w0` in `[−4, 0]` (never reward
    /// distance; Table 1's tunings are near −0.6), `w1` in `[−4, 8]` (the
    /// analytic pair is about `+0.1`), each `σ` in `[0, 0.95]`.
    fn tunable(&self, env: &TuneEnv) -> Option<Tunable> {
        let pairs = if env.per_uav { env.uavs } else { env.uavs.min(1) };
        let per_distance = env.scale.per_distance();
        let unspread = MrpSpec {
            spread: Some(Spread { w0: 0.0, w1: 0.0 }),
            ..self.clone()
        };
        let mut names = vec![];
        let mut start = vec![];
        let mut bounds = vec![];
        for u in 0..pairs {
            let w = unspread.weights_of(u as UavId, per_distance);
            start.extend([w.w0 / per_distance, w.w1 / per_distance]);
            bounds.extend([(-4.0, 0.0), (-4.0, 8.0)]);
            if env.per_uav {
                names.extend([format!("per_uav[{u}].w0"), format!("per_uav[{u}].w1")]);
            } else {
                names.extend(["w0".to_owned(), "w1".to_owned()]);
            }
        }
        if !env.per_uav {
            let s = self.spread_of().unwrap_or(Spread { w0: 0.0, w1: 0.0 });
            start.extend([s.w0, s.w1]);
            bounds.extend([(0.0, 0.95), (0.0, 0.95)]);
            names.extend(["spread.w0".to_owned(), "spread.w1".to_owned()]);
        }
        // A start outside the box (old weights) is clamped into it.
        let start = start
            .iter()
            .zip(&bounds)
            .map(|(x, (lo, hi)): (&f64, &(f64, f64))| x.clamp(*lo, *hi))
            .collect();
        Some(Tunable {
            names,
            start,
            bounds,
        })
    }

    /// In scaled units: the shared pair as `w0`, `w1` with its `spread`,
    /// or every UAV's pair (`per_uav`).
    fn tuned(&self, x: &[f64], env: &TuneEnv) -> Self {
        if env.per_uav {
            return MrpSpec {
                w0: None,
                w1: None,
                per_uav: x
                    .chunks(2)
                    .map(|c| MrpWeights { w0: c[0], w1: c[1] })
                    .collect(),
                units: WeightUnits::Scaled,
                spread: None,
                ..self.clone()
            };
        }
        MrpSpec {
            w0: Some(x[0]),
            w1: Some(x[1]),
            per_uav: vec![],
            units: WeightUnits::Scaled,
            spread: Some(Spread {
                w0: x[2],
                w1: x[3],
            }),
            ..self.clone()
        }
    }

    /// The paper's analytic weights, `w0 = −1/V`, `w1 = +1/V`.
    fn reference(&self, env: &TuneEnv) -> Option<Self> {
        let a = MrpWeights::analytic(env.speed);
        Some(MrpSpec {
            w0: Some(a.w0),
            w1: Some(a.w1),
            per_uav: vec![],
            units: WeightUnits::Distance,
            spread: None,
            ..self.clone()
        })
    }

    fn tuned_fields() -> &'static [&'static str] {
        &["w0", "w1", "per_uav", "units", "spread"]
    }
}
