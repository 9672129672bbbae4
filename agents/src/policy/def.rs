//! What a policy is to the rest of the system: [`PolicyDef`], the one
//! trait a policy's parameters type implements, beside its decision code
//! (a [`Policy`]). A scenario names the policy by [`PolicyDef::NAME`] and
//! gives its parameters as a table that deserialises into the type; the
//! runtime checks them, completes them with the vehicle, builds one
//! [`Policy`] per UAV and, where the policy says which of its parameters
//! may be tuned, tunes them. Nothing outside the policy's own file knows
//! which policy it runs: the [`super::registry`] finds the type by name.

use crate::decide::{BuildArgs, Policy};
use crate::search::SearchMode;
use serde::Serialize;
use serde::de::DeserializeOwned;
use surveil_world::check::{Checked, finite};

/// Largest magnitude of a weight, in ticks per unit distance: far beyond
/// any useful value (tuned weights are a few hundred at the paper's
/// speeds), small enough that no sum of them overflows.
pub const MAX_WEIGHT: f64 = 1e9;

/// Checks an optional weight: finite and at most [`MAX_WEIGHT`] in size.
pub fn check_weight(field: &str, w: Option<f64>) -> Checked {
    w.map_or(Ok(()), |x| finite(field, x, MAX_WEIGHT))
}

/// A policy's parameters as a scenario writes them, and how they become
/// the decision rule of one UAV.
///
/// The type is the policy's table (`[policy]` or a variant's `policy = {
/// ... }`) without its `policy = "NAME"` tag: give it
/// `#[serde(deny_unknown_fields)]` so that a misspelt field is an error,
/// and defaults for what may be left out. Every method but
/// [`PolicyDef::build`] has a default that suits a policy with nothing
/// to check, complete or tune.
///
/// Register the type with [`super::registry::Registry::with`]; a user's
/// binary passes its registry to the coordinator's `main_with`, which
/// gives it the whole command line, every run mode included.
pub trait PolicyDef:
    Serialize + DeserializeOwned + Clone + std::fmt::Debug + PartialEq + Send + Sync + 'static
{
    /// The name scenario files use (`policy = "target"`): lowercase
    /// letters, digits and `-`.
    const NAME: &'static str;

    /// The name results use for this policy (`planning-h2`); by default
    /// [`PolicyDef::NAME`].
    fn label(&self) -> String {
        Self::NAME.to_owned()
    }

    /// Checks every parameter; field paths are relative to the policy's
    /// table (`w0`, `ga.population`, `per_uav[1].w1`).
    fn check(&self) -> Checked {
        Ok(())
    }

    /// Checks what depends on the vehicle: `turn_radius` is the variant's
    /// motion model's minimum turn radius (`None`: it turns on the spot).
    /// An error names the motion model's field (`model`).
    fn check_motion(&self, _turn_radius: Option<f64>) -> Checked {
        Ok(())
    }

    /// Checks what depends on the swarm's size.
    fn check_for(&self, _uavs: usize) -> Checked {
        Ok(())
    }

    /// Completes what needs the vehicle's minimum turn radius (a flyable
    /// distance model), once, when the scenario is resolved.
    fn resolve(&mut self, _turn_radius: Option<f64>) {}

    /// Finds cells by `mode` where the policy searches by area (the
    /// decisions are the same either way; `surveil bench` times both).
    fn set_search(&mut self, _mode: SearchMode) {}

    /// The decision rule of one UAV.
    fn build(&self, args: BuildArgs) -> Box<dyn Policy>;

    /// The parameters a tuner may change, as a vector with a search box
    /// (`None`: nothing to tune).
    fn tunable(&self, _env: &TuneEnv) -> Option<Tunable> {
        None
    }

    /// This spec with the tunable parameters set to `x` (a point of the
    /// box [`PolicyDef::tunable`] gave for the same `env`).
    fn tuned(&self, _x: &[f64], _env: &TuneEnv) -> Self {
        self.clone()
    }

    /// The spec a tuned result is checked against (the paper's analytic
    /// weights, say, for the scenario `env` describes); `None`: the spec
    /// as it was before tuning.
    fn reference(&self, _env: &TuneEnv) -> Option<Self> {
        None
    }

    /// The fields of the policy's table that a weights file of tuned
    /// parameters holds (`surveil tune` writes them, a variant's
    /// `weights = "FILE"` reads them over its own); empty: none.
    fn tuned_fields() -> &'static [&'static str] {
        &[]
    }

    /// Checks the tuned fields a weights file gave this spec for a swarm
    /// of `uavs` (by default as [`PolicyDef::check_for`]).
    fn check_tuned(&self, uavs: usize) -> Checked {
        self.check_for(uavs)
    }
}

/// What a tuner tells a policy about the scenario it is tuned on.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct TuneEnv {
    /// The scenario's `[uav] speed`, length units per tick.
    pub speed: f64,
    /// UAVs in the scenario.
    pub uavs: usize,
    /// One set of parameters per UAV where the policy has them
    /// (`surveil tune --per-uav`), else one shared set.
    pub per_uav: bool,
    /// The scenario's bound and spacing, the units of scaled weights.
    pub scale: crate::scale::SwarmScale,
}

impl TuneEnv {
    pub fn new(speed: f64, uavs: usize, per_uav: bool, scale: crate::scale::SwarmScale) -> Self {
        Self {
            speed,
            uavs,
            per_uav,
            scale,
        }
    }
}

/// Tunable parameters: where a tuner starts and the box it searches.
#[derive(Clone, Debug, PartialEq)]
pub struct Tunable {
    /// One name per parameter (`w0`, `per_uav[2].w1`), for messages.
    pub names: Vec<String>,
    /// The spec's own values (defaults filled in).
    pub start: Vec<f64>,
    /// The search box, one `(low, high)` per parameter.
    pub bounds: Vec<(f64, f64)>,
}
