//! Where a UAV flies next. There are eight policies, one file (or
//! folder) each, listed once in [`shipped!`] below:
//! - [`target`]: target-based, fly to the cell of highest value
//!   `max(T_j + w0·d_ij, 0)` (paper §2);
//! - [`sum_of_value`]: the vector sum of every cell's value over distance
//!   (paper footnote 8);
//! - [`potential_field`]: four quadrant sensors and a linear map to a
//!   heading (after Tumer et al.);
//! - [`planning`]: the longest path over a horizon of 1–3 moves;
//! - [`random`]: a random heading every tick;
//! - [`mrp`]: multi-agent reactive policy, the target value plus a term
//!   for the nearest peer's distance (paper §3);
//! - [`sd`]: space decomposition, one rectangle per UAV found by a GA and
//!   a bottleneck assignment replicated in every agent (paper §3);
//! - [`cyclic`]: every UAV on one closed tour through every cell, evenly
//!   spaced by a replicated slot assignment (beyond the paper).
//!
//! Each file holds the policy's parameters type, which implements
//! [`def::PolicyDef`] (its name in scenario files, checks, defaults,
//! tunable parameters, and how it builds the decision rule), beside the
//! decision code, which implements [`crate::decide::Policy`]. A scenario
//! holds any of them as a [`spec::PolicySpec`], read through the
//! [`registry`] by name; nothing else dispatches over the policies. The
//! two replicated planners (`sd`, `cyclic`) agree their inputs by the rule
//! of [`agree`], through the same [`crate::decide::Policy`] trait
//! (`hear`, `gossip`, `replicated`), so a planner from another crate can
//! do the same.
//!
//! Adding a shipped policy is one new file here and one line in the list
//! below; a policy of another crate is registered by that crate
//! ([`registry::Registry::with`]).

pub mod agree;
pub mod def;
#[cfg(test)]
mod handover_tests;
pub mod registry;
pub mod spec;

/// Declares the shipped policies' modules and registers their
/// parameters types, one line each.
macro_rules! shipped {
    ($($module:ident :: $spec:ident),* $(,)?) => {
        $(pub mod $module;)*
        $(pub use $module::$spec;)*
        /// `registry` with every shipped policy added.
        pub(crate) fn shipped(registry: registry::Registry) -> registry::Registry {
            registry$(.with::<$module::$spec>())*
        }
    };
}

shipped! {
    target::TargetSpec,
    sum_of_value::SumOfValueSpec,
    potential_field::PotentialFieldSpec,
    planning::PlanningSpec,
    random::RandomSpec,
    mrp::MrpSpec,
    sd::SdSpec,
    cyclic::CyclicSpec,
}
