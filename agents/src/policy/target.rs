//! Target-based policy (paper §2): every cell gets the value
//! `V_j = max(T_j + w0·d_ij, 0)` (age in ticks, `w0` in ticks per unit
//! distance, default `-1/V` from the two-cell analysis) and the UAV flies
//! toward the cell of highest value, ties going to the least heading change.

use super::{Best, Context, Policy};
use crate::distance::Distance;
use surveil_world::Point;

pub struct TargetPolicy {
    w0: f64,
    distance: Box<dyn Distance>,
}

impl TargetPolicy {
    pub fn new(w0: f64, distance: Box<dyn Distance>) -> Self {
        Self { w0, distance }
    }

    /// The chosen cell and its value.
    pub fn best(&self, ctx: &Context) -> Best {
        let mut best = Best::NONE;
        let ages = ctx.map.as_slice();
        for (j, &seen) in ages.iter().enumerate() {
            let c = ctx.grid.centre(j as u32);
            let t_j = (ctx.now - seen) as f64;
            let v = (t_j + self.w0 * self.distance.dist(&ctx.pose, c)).max(0.0);
            best.offer(v, j as u32, || super::heading_change(&ctx.pose, c));
        }
        best
    }
}

impl Policy for TargetPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        ctx.grid.centre(self.best(ctx).cell)
    }
}
