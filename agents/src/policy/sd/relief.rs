//! How a relief takes over a rectangle flown as a tour in a hand-over
//! ([`Policy::relief`](crate::decide::Policy::relief) with `inside = "tour"`).

use super::{SdPolicy, inside};
use crate::decide::Context;
use crate::partition::Rect;
use surveil_world::Point;
use surveil_world::messages::UavId;

impl SdPolicy {
    /// [`Policy::relief`] with `inside = "tour"`: the leaver, last heard
    /// at tour visit `s` at tick `t`, is taken to go on along its tour at
    /// its pace (`V / cell` steps a tick: exact when a tick's flight is a
    /// cell, as under the tick rule's usual setting) whether or not it is
    /// still heard; the relief intercepts that moving point (the cyclic
    /// slot's [`crate::policy::cyclic::plan::intercept`]) and then rides
    /// it, so that it is where the leaver would have been when the
    /// leaver leaves and no cell ahead of it waits longer. Every agent
    /// holds the same last pose and tick of the leaver, so every agent
    /// computes the same ticks. `None` while the leaver is not on its
    /// rectangle (it is still flying there).
    pub(super) fn tour_relief(
        &self,
        ctx: &Context,
        leaver: UavId,
        rect: Rect,
        from: Point,
        speed: f64,
    ) -> Option<(surveil_world::Tick, Point)> {
        use crate::policy::cyclic::plan::intercept;
        let h = ctx.heard?;
        let (t, pose) = h.poses.last_by(leaver, h.latest)?;
        let on = rect
            .nearest_centre(ctx.grid, pose.pos)
            .is_some_and(|c| c.dist(pose.pos) <= 1e-6 * ctx.grid.cell);
        if !on {
            return None;
        }
        // Along the leaver's tour in the direction it flies it.
        let follower = inside::TourFollower::entering(ctx.grid, rect, pose);
        let tour = follower.as_tour(ctx.grid);
        let pace = self.fleet.as_ref().map_or(ctx.speed, |f| f.speed(leaver, ctx.speed));
        let rate = pace / ctx.grid.cell;
        let s = follower.next()? as f64 + rate * (ctx.now - t) as f64;
        let ticks = intercept(&tour, from, s, rate, speed, 1).0;
        let to = intercept(&tour, ctx.pose.pos, s, rate, ctx.speed, 1).1;
        Some((ticks, to))
    }
}
