//! Finding the best cell without looking at every cell: branch and bound
//! over the age map's pyramid ([`surveil_world::pyramid`]), for the
//! policies whose value is `max(age + distance terms, 0)` (target, MRP,
//! SD's in-rectangle target).
//!
//! - [`engine`]: the best-first search and the tie resolution;
//! - [`geom`]: distance and heading bounds over a box of cells;
//! - [`peers`]: a spatial index of the peers, for MRP's nearest-other term.
//!
//! **The bound.** A block's cells are at most as old as its oldest cell,
//! and every distance term is bounded over the block's box of centres
//! (straight-line distances by the box; flyable ones are never shorter,
//! [`crate::distance::Metric`]). So `oldest + Σ wᵢ·(bound of term i)`,
//! each term bounded on the side its weight's sign needs, is at least the
//! value of every cell beneath. Blocks are opened best bound first and the
//! search stops when no block left can reach the window below the best
//! value found.
//!
//! **Why the answer is the plain scan's, tie-break included.** The plain
//! scan offers every cell in id order to [`crate::decide::Best::offer`],
//! whose value tolerance (relative 1e-9) is not transitive, so its answer
//! can depend on cells slightly below the maximum. The search keeps every
//! cell within 8 tolerances of the maximum `M`, and looks for the first
//! gap wider than `2·tol(M)` going down from `M`. Every cell above the gap
//! beats every cell below it strictly, and every cell below loses to any
//! cell above, so in the scan the cells below the gap never change the
//! running best once a cell above has been offered, and before that they
//! are replaced outright: the scan's answer is the scan of the cells above
//! the gap alone, in id order, which is what the search returns. When
//! every value is zero the tie-break alone decides, and the same argument
//! runs on the heading change (tolerance 1e-12) with a lower bound of the
//! turn over a box. Without such a gap (a chain of near-ties, only in
//! constructed maps) the search declines and the caller scans.

pub mod engine;
pub mod geom;
pub mod peers;

pub use crate::distance::span::Span;
pub use engine::Scratch;
pub use geom::CellBox;

use serde::{Deserialize, Serialize};
use surveil_world::{AgeMap, Grid, Pose, Tick};

/// How a policy finds its best cell. Both give identical decisions; the
/// plain scan is the reference the tests and `surveil bench` compare with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchMode {
    /// Branch and bound over the map's pyramid.
    #[default]
    Pruned,
    /// Every cell, in id order.
    Plain,
}

impl SearchMode {
    pub fn is_plain(&self) -> bool {
        *self == SearchMode::Plain
    }

    pub fn is_pruned(&self) -> bool {
        *self == SearchMode::Pruned
    }
}

/// What one search is over.
pub struct Query<'a> {
    pub grid: &'a Grid,
    pub map: &'a AgeMap,
    pub now: Tick,
    /// The deciding UAV (the tie-break's heading).
    pub pose: Pose,
    /// Only cells inside count.
    pub region: CellBox,
}

/// A policy's value of a cell, as the search needs it. Every method is
/// called with the region's cells only.
pub trait Valuation {
    /// At least the value of every cell of `b` (centres spanning `span`)
    /// whose age is at most `oldest`; never below 0. `theta` is the
    /// search's threshold (it only rises): a node whose bound is below it
    /// is dropped, so any valid bound below `theta` may be returned in
    /// place of a tighter one (a cheap bound first, the costly one only
    /// when the cheap one reaches `theta`; the search is the same).
    fn node_bound(&mut self, b: &CellBox, span: &Span, oldest: f64, theta: f64) -> f64;

    /// Called before the rows of a leaf block are evaluated.
    fn enter_leaf(&mut self, _b: &CellBox, _span: &Span) {}

    /// `out[k]` ≥ the value of cell `(x0 + k, y)` of age `ages[k]`: a
    /// tight loop over a row of the current leaf.
    fn row_bounds(&mut self, y: u32, x0: u32, ages: &[f64], out: &mut [f64]);

    /// The value of cell `(x, y)` of age `age`, bit for bit as the plain
    /// scan computes it (cells of the current leaf, in any order).
    /// When that value is below `theta` (the search's threshold, which
    /// only rises, so such a cell never counts), any value below `theta`
    /// may be returned instead: a valuation may stop computing as soon
    /// as it knows the cell cannot reach `theta`.
    fn exact(&mut self, x: u32, y: u32, age: f64, theta: f64) -> f64;
}

/// `max(raw, 0)` for a bound, with a relative margin for rounding.
pub fn clamp_bound(raw: f64, scale: f64) -> f64 {
    (raw + 1e-12 * (scale.abs() + 1.0)).max(0.0)
}

#[cfg(test)]
pub(crate) mod testkit;
