//! Target-based policy (paper §2): every cell gets the value
//! `V_j = max(T_j + w0·d_ij, 0)` (age in ticks, `w0` in ticks per unit
//! distance, default `-1/V` from the two-cell analysis) and the UAV flies
//! toward the cell of highest value, ties going to the least heading change.
//!
//! The best cell is found by branch and bound over the map's pyramid
//! ([`crate::search`]): a block is worth at most its oldest age plus `w0`
//! times its nearest distance (`w0 ≤ 0`) or farthest (`w0 > 0`, flyable
//! distances by their upper bound). The plain scan of every cell is kept
//! as the reference ([`SearchMode::Plain`]); both decide identically.
//!
//! **Priorities.** With a priority map (`surveil_world::priority`) the
//! age is weighted: `V_j = max(w_j·T_j + w0·d_ij, 0)`. The pyramid bounds
//! plain ages only, so with weights the policy takes the plain scan
//! (exact by construction; a per-node maximum weight would let the search
//! prune again and is not built yet).

use super::def::{PolicyDef, Tunable, TuneEnv, check_weight};
use crate::decide::{Best, BuildArgs, CellWeights, Context, Policy, heading_change};
use crate::distance::{DistanceSpec, Metric, Model};
use crate::search::{self, CellBox, Query, Scratch, SearchMode, Span, Valuation};
use serde::{Deserialize, Serialize};
use surveil_world::check::Checked;
use surveil_world::{Grid, Point, Pose};

/// `policy = "target"`: `V_j = max(T_j + w0·d_ij, 0)`, fly to the maximum.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// Ticks per unit distance; `None` means [`crate::decide::default_w0`].
    #[serde(default)]
    pub w0: Option<f64>,
    #[serde(default)]
    pub distance: DistanceSpec,
    /// How the best cell is found; the decisions do not depend on it.
    #[serde(default, skip_serializing_if = "SearchMode::is_pruned")]
    pub search: SearchMode,
}

impl PolicyDef for TargetSpec {
    const NAME: &'static str = "target";

    fn check(&self) -> Checked {
        check_weight("w0", self.w0)?;
        self.distance.check().map_err(|e| e.within("distance"))
    }

    fn resolve(&mut self, turn_radius: Option<f64>) {
        self.distance = self.distance.clone().with_turn_radius(turn_radius);
    }

    fn set_search(&mut self, mode: SearchMode) {
        self.search = mode;
    }

    fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        Box::new(
            TargetPolicy::new(args.w0(self.w0), self.distance.model(), self.search)
                .with_priorities(args.priorities),
        )
    }

    /// `w0` in units of `1/V` (times the speed), so one box suits every
    /// speed: `[−10, 0]`, never rewarding distance; the paper's value is
    /// `−1` there.
    fn tunable(&self, env: &TuneEnv) -> Option<Tunable> {
        let w0 = self.w0.unwrap_or_else(|| crate::decide::default_w0(env.speed));
        Some(Tunable {
            names: vec!["w0".into()],
            start: vec![w0 * env.speed],
            bounds: vec![(-10.0, 0.0)],
        })
    }

    fn tuned(&self, x: &[f64], env: &TuneEnv) -> Self {
        TargetSpec {
            w0: Some(x[0] / env.speed),
            ..self.clone()
        }
    }

    /// The paper's `w0 = −1/V`.
    fn reference(&self, _env: &TuneEnv) -> Option<Self> {
        Some(TargetSpec {
            w0: None,
            ..self.clone()
        })
    }

    fn tuned_fields() -> &'static [&'static str] {
        &["w0"]
    }
}

pub struct TargetPolicy {
    w0: f64,
    model: Model,
    search: SearchMode,
    scratch: Scratch,
    priorities: Option<CellWeights>,
}

impl TargetPolicy {
    pub fn new(w0: f64, model: Model, search: SearchMode) -> Self {
        Self {
            w0,
            model,
            search,
            scratch: Scratch::default(),
            priorities: None,
        }
    }

    /// This policy weighting each cell's age by `priorities` (by cell id).
    pub fn with_priorities(mut self, priorities: Option<CellWeights>) -> Self {
        self.priorities = priorities;
        self
    }

    /// The chosen cell and its value.
    pub fn best(&mut self, ctx: &Context) -> Best {
        let region = CellBox::of_grid(ctx.grid);
        if !self.search.is_plain() && self.priorities.is_none() {
            let q = Query {
                grid: ctx.grid,
                map: ctx.map,
                now: ctx.now,
                pose: ctx.pose,
                region,
            };
            let found = match self.model {
                Model::Straight(m) => best_in(&q, self.w0, m, &mut self.scratch),
                Model::Flyable(m) => best_in(&q, self.w0, m, &mut self.scratch),
            };
            if let Some(b) = found {
                return b;
            }
        }
        self.scan(ctx)
    }

    /// The reference: every cell in id order.
    pub fn scan(&self, ctx: &Context) -> Best {
        match self.model {
            Model::Straight(m) => scan_with(ctx, self.w0, m, self.priorities.as_deref()),
            Model::Flyable(m) => scan_with(ctx, self.w0, m, self.priorities.as_deref()),
        }
    }
}

fn scan_with<M: Metric>(ctx: &Context, w0: f64, m: M, weights: Option<&[f64]>) -> Best {
    let mut best = Best::NONE;
    for (j, seen) in ctx.map.last_seen_iter().enumerate() {
        let c = ctx.grid.centre(j as u32);
        let t_j = weights.map_or(1.0, |w| w[j]) * (ctx.now - seen) as f64;
        let v = (t_j + w0 * m.dist(&ctx.pose, c)).max(0.0);
        best.offer(v, j as u32, || heading_change(&ctx.pose, c));
    }
    best
}

/// The pruned search for the target value over `q.region` (also SD's
/// in-rectangle choice); `None` when it declines (see [`search`]).
pub fn best_in<M: Metric>(q: &Query, w0: f64, m: M, s: &mut Scratch) -> Option<Best> {
    let mut v = TargetValue {
        w0,
        metric: m,
        pose: q.pose,
        own: m.prepare(&q.pose),
        grid: *q.grid,
    };
    search::engine::best(q, &mut v, s)
}

/// `max(age + w0·d, 0)` for the search.
pub struct TargetValue<M: Metric> {
    pub w0: f64,
    pub metric: M,
    pub pose: Pose,
    /// `metric.prepare(&pose)`.
    pub own: M::Prepared,
    pub grid: Grid,
}

impl<M: Metric> TargetValue<M> {
    /// `w0·d` bounded above for a straight-line distance in `[lo, hi]`.
    pub fn own_bound(&self, lo: f64, hi: f64) -> f64 {
        if self.w0 <= 0.0 {
            self.w0 * self.metric.lower(lo)
        } else {
            self.w0 * self.metric.upper(hi)
        }
    }
}

impl<M: Metric> Valuation for TargetValue<M> {
    fn node_bound(&mut self, _b: &CellBox, span: &Span, oldest: f64, _theta: f64) -> f64 {
        let p = self.pose.pos;
        let own = self.own_bound(span.min_dist(p), span.max_dist(p));
        search::clamp_bound(oldest + own, oldest.abs() + own.abs())
    }

    fn row_bounds(&mut self, y: u32, x0: u32, ages: &[f64], out: &mut [f64]) {
        let extra = [0.0, 0.0];
        search::geom::own_row_bounds(
            &self.grid,
            &self.pose,
            self.w0,
            self.metric,
            extra,
            y,
            x0,
            ages,
            out,
        );
    }

    fn exact(&mut self, x: u32, y: u32, age: f64, _theta: f64) -> f64 {
        let c: Point = self.grid.centre_of(x, y);
        let straight = self.pose.pos.dist(c);
        (age + self.w0 * self.metric.dist_at(&self.own, c, straight)).max(0.0)
    }
}

impl Policy for TargetPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        ctx.grid.centre(self.best(ctx).cell)
    }
}

#[cfg(test)]
mod tests;
