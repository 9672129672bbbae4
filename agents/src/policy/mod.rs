//! Where a UAV flies next. There are eight policies, one file each:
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
//! What they share (the [`crate::decide::Policy`] trait, the decision
//! context, the tie-break) is in [`crate::decide`]; the two replicated
//! planners (`sd`, `cyclic`) agree their inputs by the rule of [`agree`]; the scenario's choice
//! of policy and its dispatch to these files is [`crate::spec::PolicySpec`].
//! Adding a policy is one new file here, one line in this list and one
//! variant of `PolicySpec`.

pub mod agree;
pub mod cyclic;
pub mod mrp;
pub mod planning;
pub mod potential_field;
pub mod random;
pub mod sd;
pub mod sum_of_value;
pub mod target;
