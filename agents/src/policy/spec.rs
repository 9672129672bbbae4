//! [`PolicySpec`]: any registered policy's parameters, as a scenario
//! holds them. It serialises as the policy's own table with its
//! `policy = "NAME"` tag first, and deserialises through the
//! [`super::registry`] (whose file holds that impl), which finds the type
//! by that tag; every other method forwards to the policy's
//! [`PolicyDef`].

use super::def::{PolicyDef, Tunable, TuneEnv};
use crate::decide::{BuildArgs, Policy};
use crate::search::SearchMode;
use serde::Serialize;
use std::any::Any;
use surveil_world::check::Checked;

/// One policy and its parameters.
pub struct PolicySpec(Box<dyn Erased>);

impl PolicySpec {
    /// The spec of policy `T`.
    pub fn new<T: PolicyDef>(def: T) -> Self {
        PolicySpec(Box::new(def))
    }

    /// The name scenario files give the policy (`planning`).
    pub fn name(&self) -> &'static str {
        self.0.name()
    }

    /// The name results give it (`planning-h2`).
    pub fn label(&self) -> String {
        self.0.label()
    }

    /// The parameters, when the policy is `T`.
    pub fn get<T: PolicyDef>(&self) -> Option<&T> {
        self.0.as_any().downcast_ref()
    }

    /// See [`PolicyDef::check`].
    pub fn check(&self) -> Checked {
        self.0.check()
    }

    /// See [`PolicyDef::check_motion`].
    pub fn check_motion(&self, turn_radius: Option<f64>) -> Checked {
        self.0.check_motion(turn_radius)
    }

    /// See [`PolicyDef::check_for`].
    pub fn check_for(&self, uavs: usize) -> Checked {
        self.0.check_for(uavs)
    }

    /// See [`PolicyDef::check_tuned`].
    pub fn check_tuned(&self, uavs: usize) -> Checked {
        self.0.check_tuned(uavs)
    }

    /// This spec completed with the vehicle's minimum turn radius
    /// ([`PolicyDef::resolve`]).
    pub fn resolved(mut self, turn_radius: Option<f64>) -> Self {
        self.0.resolve(turn_radius);
        self
    }

    /// This spec finding its cells by `mode` ([`PolicyDef::set_search`]).
    pub fn with_search(mut self, mode: SearchMode) -> Self {
        self.0.set_search(mode);
        self
    }

    /// The decision rule of one UAV.
    pub fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        self.0.build(args)
    }

    /// See [`PolicyDef::tunable`].
    pub fn tunable(&self, env: &TuneEnv) -> Option<Tunable> {
        self.0.tunable(env)
    }

    /// See [`PolicyDef::tuned`].
    pub fn tuned(&self, x: &[f64], env: &TuneEnv) -> PolicySpec {
        PolicySpec(self.0.tuned(x, env))
    }

    /// See [`PolicyDef::reference`]; `None`: this spec itself.
    pub fn reference(&self, env: &TuneEnv) -> Option<PolicySpec> {
        self.0.reference(env).map(PolicySpec)
    }

    /// See [`PolicyDef::tuned_fields`].
    pub fn tuned_fields(&self) -> &'static [&'static str] {
        self.0.tuned_fields()
    }

    /// The spec as a value tree: its table with the `policy` tag.
    pub fn to_value(&self) -> serde_value::Value {
        serde_value::to_value(self).expect("a policy's table serialises to a value tree")
    }
}

impl Clone for PolicySpec {
    fn clone(&self) -> Self {
        PolicySpec(self.0.clone_box())
    }
}

impl PartialEq for PolicySpec {
    fn eq(&self, other: &Self) -> bool {
        self.0.eq_dyn(other.0.as_any())
    }
}

impl std::fmt::Debug for PolicySpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt_debug(f)
    }
}

impl Serialize for PolicySpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        erased_serde::serialize(self.0.tagged().as_ref(), s)
    }
}

/// The table with its tag, `policy` first, as serde's internally tagged
/// enums write it.
#[derive(Serialize)]
struct Tagged<'a, T: Serialize> {
    policy: &'static str,
    #[serde(flatten)]
    table: &'a T,
}

/// [`PolicyDef`] without its type: what [`PolicySpec`] holds.
trait Erased: Send + Sync {
    fn name(&self) -> &'static str;
    fn label(&self) -> String;
    fn check(&self) -> Checked;
    fn check_motion(&self, turn_radius: Option<f64>) -> Checked;
    fn check_for(&self, uavs: usize) -> Checked;
    fn check_tuned(&self, uavs: usize) -> Checked;
    fn resolve(&mut self, turn_radius: Option<f64>);
    fn set_search(&mut self, mode: SearchMode);
    fn build(&self, args: BuildArgs) -> Box<dyn Policy>;
    fn tunable(&self, env: &TuneEnv) -> Option<Tunable>;
    fn tuned(&self, x: &[f64], env: &TuneEnv) -> Box<dyn Erased>;
    fn reference(&self, env: &TuneEnv) -> Option<Box<dyn Erased>>;
    fn tuned_fields(&self) -> &'static [&'static str];
    fn clone_box(&self) -> Box<dyn Erased>;
    fn as_any(&self) -> &dyn Any;
    fn eq_dyn(&self, other: &dyn Any) -> bool;
    fn fmt_debug(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result;
    fn tagged(&self) -> Box<dyn erased_serde::Serialize + '_>;
}

impl<T: PolicyDef> Erased for T {
    fn name(&self) -> &'static str {
        T::NAME
    }
    fn label(&self) -> String {
        PolicyDef::label(self)
    }
    fn check(&self) -> Checked {
        PolicyDef::check(self)
    }
    fn check_motion(&self, turn_radius: Option<f64>) -> Checked {
        PolicyDef::check_motion(self, turn_radius)
    }
    fn check_for(&self, uavs: usize) -> Checked {
        PolicyDef::check_for(self, uavs)
    }
    fn check_tuned(&self, uavs: usize) -> Checked {
        PolicyDef::check_tuned(self, uavs)
    }
    fn resolve(&mut self, turn_radius: Option<f64>) {
        PolicyDef::resolve(self, turn_radius)
    }
    fn set_search(&mut self, mode: SearchMode) {
        PolicyDef::set_search(self, mode)
    }
    fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        PolicyDef::build(self, args)
    }
    fn tunable(&self, env: &TuneEnv) -> Option<Tunable> {
        PolicyDef::tunable(self, env)
    }
    fn tuned(&self, x: &[f64], env: &TuneEnv) -> Box<dyn Erased> {
        Box::new(PolicyDef::tuned(self, x, env))
    }
    fn reference(&self, env: &TuneEnv) -> Option<Box<dyn Erased>> {
        PolicyDef::reference(self, env).map(|r| Box::new(r) as Box<dyn Erased>)
    }
    fn tuned_fields(&self) -> &'static [&'static str] {
        T::tuned_fields()
    }
    fn clone_box(&self) -> Box<dyn Erased> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn eq_dyn(&self, other: &dyn Any) -> bool {
        other.downcast_ref::<T>() == Some(self)
    }
    fn fmt_debug(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
    fn tagged(&self) -> Box<dyn erased_serde::Serialize + '_> {
        Box::new(Tagged {
            policy: T::NAME,
            table: self,
        })
    }
}
