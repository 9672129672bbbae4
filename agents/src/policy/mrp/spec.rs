//! `policy = "mrp"` as a scenario writes it: the weights `w0`, `w1`
//! (shared, or one pair per UAV), the distance model, the search.

use super::MrpPolicy;
use crate::decide::{BuildArgs, Policy};
use crate::distance::DistanceSpec;
use crate::policy::def::{MAX_WEIGHT, PolicyDef, Tunable, TuneEnv, check_weight};
use crate::search::SearchMode;
use serde::{Deserialize, Serialize};
use surveil_world::check::{Checked, FieldError, each, finite};
use surveil_world::messages::UavId;

/// One UAV's MRP weights, in ticks per unit distance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrpWeights {
    pub w0: f64,
    pub w1: f64,
}

impl MrpWeights {
    /// The two-cell analysis' weights for speed `v`: `w0 = −1/V`,
    /// `w1 = +1/V` (see the module docs of [`super`] for the sign).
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
}

/// The multi-agent reactive policy:
/// `V_j = max(T_j + w0·d_ij + w1·min_{k≠i} d_kj, 0)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrpSpec {
    /// Ticks per unit distance to the cell; `None` means
    /// [`crate::decide::default_w0`].
    #[serde(default)]
    pub w0: Option<f64>,
    /// Ticks per unit distance from the nearest peer to the cell; `None`
    /// means `+1/V` (the sign of the paper's Fig. 10 inequality).
    #[serde(default)]
    pub w1: Option<f64>,
    /// Per-UAV weights indexed by UAV id; a UAV beyond the list uses
    /// `w0`/`w1`. Tuned weights may differ between UAVs (paper §3).
    #[serde(default)]
    pub per_uav: Vec<MrpWeights>,
    #[serde(default)]
    pub distance: DistanceSpec,
    /// How the best cell is found; the decisions do not depend on it.
    #[serde(default, skip_serializing_if = "SearchMode::is_pruned")]
    pub search: SearchMode,
}

impl MrpSpec {
    /// The weights UAV `uav` flies with at speed `speed`, before a fleet's
    /// scaling: its own pair, else the shared one, else the analytic one.
    pub fn weights_of(&self, uav: UavId, speed: f64) -> MrpWeights {
        let analytic = MrpWeights::analytic(speed);
        self.per_uav
            .get(uav as usize)
            .copied()
            .unwrap_or(MrpWeights {
                w0: self.w0.unwrap_or(analytic.w0),
                w1: self.w1.unwrap_or(analytic.w1),
            })
    }
}

impl PolicyDef for MrpSpec {
    const NAME: &'static str = "mrp";

    fn check(&self) -> Checked {
        check_weight("w0", self.w0)?;
        check_weight("w1", self.w1)?;
        each("per_uav", &self.per_uav, MrpWeights::check)?;
        self.distance.check().map_err(|e| e.within("distance"))
    }

    /// Per-UAV weights must not name more UAVs than the scenario has.
    fn check_for(&self, uavs: usize) -> Checked {
        if self.per_uav.len() > uavs {
            return Err(FieldError::new(
                "per_uav",
                format!("{} pairs", self.per_uav.len()),
                format!("holds more pairs than the scenario's {uavs} UAVs"),
            ));
        }
        Ok(())
    }

    /// A weights file holds one pair per UAV of the scenario.
    fn check_tuned(&self, uavs: usize) -> Checked {
        if self.per_uav.len() != uavs {
            return Err(FieldError::new(
                "per_uav",
                format!("{} pairs", self.per_uav.len()),
                format!("must hold one pair per UAV of the scenario ({uavs})"),
            ));
        }
        Ok(())
    }

    fn resolve(&mut self, turn_radius: Option<f64>) {
        self.distance = self.distance.clone().with_turn_radius(turn_radius);
    }

    fn set_search(&mut self, mode: SearchMode) {
        self.search = mode;
    }

    fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        let mut w = self.weights_of(args.uav, args.speed);
        // Written weights (not the analytic defaults, which use the own
        // speed already) are scaled to the own speed.
        let scale = args.own_scale();
        let written = self.per_uav.get(args.uav as usize).is_some();
        if written || self.w0.is_some() {
            w.w0 *= scale;
        }
        if written || self.w1.is_some() {
            w.w1 *= scale;
        }
        Box::new(
            MrpPolicy::new(w, self.distance.build())
                .with_search(self.search)
                .with_fleet(args.fleet, args.speed)
                .with_priorities(args.priorities),
        )
    }

    /// One `(w0, w1)` pair shared by every UAV, or one per UAV, in units
    /// of `1/V` (times the speed), so one box suits every speed: `w0` in
    /// `[−10, 0]` (never reward distance), `w1` in `[−10, 20]` (the
    /// analytic `+1` well inside; crowding-averse weights up to 20 cells'
    /// worth of peer distance).
    fn tunable(&self, env: &TuneEnv) -> Option<Tunable> {
        let pairs = if env.per_uav { env.uavs } else { env.uavs.min(1) };
        let mut names = vec![];
        let mut start = vec![];
        for u in 0..pairs {
            let w = self.weights_of(u as UavId, env.speed);
            start.extend([w.w0 * env.speed, w.w1 * env.speed]);
            if env.per_uav {
                names.extend([format!("per_uav[{u}].w0"), format!("per_uav[{u}].w1")]);
            } else {
                names.extend(["w0".to_owned(), "w1".to_owned()]);
            }
        }
        let bounds = (0..pairs)
            .flat_map(|_| [(-10.0, 0.0), (-10.0, 20.0)])
            .collect();
        Some(Tunable {
            names,
            start,
            bounds,
        })
    }

    /// Every UAV's pair written out (`per_uav`); a shared vector is
    /// repeated for every UAV.
    fn tuned(&self, x: &[f64], env: &TuneEnv) -> Self {
        let pairs: Vec<MrpWeights> = x
            .chunks(2)
            .map(|c| MrpWeights {
                w0: c[0] / env.speed,
                w1: c[1] / env.speed,
            })
            .collect();
        MrpSpec {
            per_uav: (0..env.uavs).map(|i| pairs[i % pairs.len()]).collect(),
            ..self.clone()
        }
    }

    /// The paper's analytic weights, `w0 = −1/V`, `w1 = +1/V`.
    fn reference(&self) -> Option<Self> {
        Some(MrpSpec {
            w0: None,
            w1: None,
            per_uav: vec![],
            ..self.clone()
        })
    }

    fn tuned_fields() -> &'static [&'static str] {
        &["per_uav"]
    }
}
