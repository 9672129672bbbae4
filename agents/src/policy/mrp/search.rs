//! The MRP's best cell by branch and bound over the map's pyramid
//! ([`crate::search`]), deciding exactly as [`super::MrpPolicy`]'s plain
//! scan.
//!
//! **The bound.** Over a box of cells, the own term `w0·d` is bounded as
//! the target policy bounds it, and the nearest-other term
//! `w1·min_k d_kj` by the peers' spatial index ([`PeerIndex`]): with
//! `w1 ≥ 0` by `w1` times the least, over peers, of their greatest
//! distance to the box (straight-line, or for flyable distances each
//! peer's bound over the box from its own pose and heading,
//! [`crate::distance::flyable_bound`]); with `w1 < 0` by the least distance of
//! any peer to the box.
//!
//! **The exact value.** A cell's nearest peer is among the peers whose
//! least distance to the cell's leaf block is within the block's upper
//! bound on the nearest distance; the minimum over that subset is the
//! minimum over all peers, bit for bit (the minimum of a set does not
//! depend on the order it is taken in), so the value is the scan's.

use super::MrpWeights;
use crate::decide::{Best, Context};
use crate::distance::{Metric, Model};
use crate::search::peers::PeerIndex;
use crate::search::{self, CellBox, Query, Scratch, Span, Valuation};
use surveil_world::{Grid, Point, Pose};

/// Relative margin on the leaf's peer bound for the rounding of the
/// values it bounds (the rows' bounds and `exact`'s early stop).
const PEER_MARGIN: f64 = 1e-12;

/// Buffers kept between decisions.
#[derive(Debug, Default)]
pub struct MrpScratch {
    search: Scratch,
    index: PeerIndex,
    poses: Vec<Pose>,
    near: Vec<u32>,
}

/// The pruned search for the MRP value over the whole map; `None` when it
/// declines (the caller scans).
pub fn best(ctx: &Context, w: MrpWeights, model: Model, s: &mut MrpScratch) -> Option<Best> {
    s.poses.clear();
    s.poses.extend(
        ctx.peers
            .iter()
            .filter(|(id, _)| *id != ctx.me)
            .map(|&(_, p)| p),
    );
    s.index.rebuild(s.poses.iter().map(|p| p.pos));
    let q = Query {
        grid: ctx.grid,
        map: ctx.map,
        now: ctx.now,
        pose: ctx.pose,
        region: CellBox::of_grid(ctx.grid),
    };
    match model {
        Model::Straight(m) => run(&q, w, m, s),
        Model::Flyable(m) => run(&q, w, m, s),
    }
}

fn run<M: Metric>(q: &Query, w: MrpWeights, m: M, s: &mut MrpScratch) -> Option<Best> {
    let MrpScratch {
        search: scratch,
        index,
        poses,
        near,
    } = s;
    // Nothing is allocated for the straight line (its `Prepared` is `()`).
    let prepared: Vec<M::Prepared> = poses.iter().map(|p| m.prepare(p)).collect();
    let mut v = MrpValue {
        w,
        metric: m,
        pose: q.pose,
        own: m.prepare(&q.pose),
        grid: *q.grid,
        index,
        poses,
        prepared: &prepared,
        near,
        leaf_peer: 0.0,
    };
    search::engine::best(q, &mut v, scratch)
}

struct MrpValue<'a, M: Metric> {
    w: MrpWeights,
    metric: M,
    pose: Pose,
    own: M::Prepared,
    grid: Grid,
    index: &'a PeerIndex,
    poses: &'a [Pose],
    /// `metric.prepare` of each of `poses`.
    prepared: &'a [M::Prepared],
    /// The peers that may be nearest to a cell of the current leaf.
    near: &'a mut Vec<u32>,
    /// The peer term's bound over the current leaf.
    leaf_peer: f64,
}

impl<M: Metric> MrpValue<'_, M> {
    fn own_bound(&self, span: &Span) -> f64 {
        let p = self.pose.pos;
        if self.w.w0 <= 0.0 {
            self.w.w0 * self.metric.lower(span.min_dist(p))
        } else {
            self.w.w0 * self.metric.upper(span.max_dist(p))
        }
    }

    /// At least the nearest peer's distance (by the metric) from every
    /// point of the box: the straight line's `nearest_max`, or for a
    /// flyable metric the least over peers of each one's bound over the
    /// box from its own pose.
    fn nearest_upper(&self, span: &Span) -> f64 {
        if M::STRAIGHT {
            self.metric.upper(self.index.nearest_max(span))
        } else {
            let (m, poses) = (self.metric, self.poses);
            // A peer whose line to the box's far corner already reaches
            // the least bound so far cannot lower it (its flyable bound is
            // at least that line); leaving it out keeps a valid bound.
            self.index.nearest_by(span, |k, best| {
                let p = &poses[k];
                if span.max_dist(p.pos) * (1.0 - 1e-9) >= best {
                    best
                } else {
                    m.upper_over(p, span)
                }
            })
        }
    }

    /// At least `w1 · nearest` for every cell of the box (0 without peers,
    /// as the scan leaves the term out).
    fn peer_bound(&self, span: &Span) -> f64 {
        if self.index.is_empty() {
            return 0.0;
        }
        if self.w.w1 >= 0.0 {
            self.w.w1 * self.nearest_upper(span)
        } else {
            self.w.w1 * self.metric.lower(self.index.nearest_min(span))
        }
    }
}

impl<M: Metric> Valuation for MrpValue<'_, M> {
    fn node_bound(&mut self, _b: &CellBox, span: &Span, oldest: f64, theta: f64) -> f64 {
        let own = self.own_bound(span);
        let bound = |peer: f64| {
            search::clamp_bound(oldest + own + peer, oldest.abs() + own.abs() + peer.abs())
        };
        if self.w.w1 >= 0.0 && !self.index.is_empty() {
            // Cheap bounds first, each valid: when one already drops the
            // node, the tighter ones (most of a search's cost) are not
            // needed. One peer's greatest distance bounds the nearest's.
            let one = self.metric.upper(span.max_dist(self.index.point(0)));
            let loose = bound(self.w.w1 * one);
            if loose < theta {
                return loose;
            }
            if !M::STRAIGHT {
                // The pose-free bound of the nearest flyable length.
                let loose = bound(self.w.w1 * self.metric.upper(self.index.nearest_max(span)));
                if loose < theta {
                    return loose;
                }
            }
        }
        bound(self.peer_bound(span))
    }

    fn enter_leaf(&mut self, _b: &CellBox, span: &Span) {
        self.near.clear();
        if self.index.is_empty() {
            self.leaf_peer = 0.0;
            return;
        }
        // Every cell's nearest peer is at most `reach` away in a line.
        let u = self.nearest_upper(span);
        self.leaf_peer = if self.w.w1 >= 0.0 {
            self.w.w1 * u
        } else {
            self.peer_bound(span)
        };
        let reach = if M::STRAIGHT {
            u
        } else {
            // lower(s) <= u for the nearest peer's straight-line distance
            // s; invert `lower` generously.
            (u + 1e-9) / (1.0 - 1e-9) * (1.0 + 1e-9) + 1e-9
        };
        self.index.within(span, reach, self.near);
        if !M::STRAIGHT {
            // Closest to the leaf first, so that `exact` skips the most
            // flyable lengths (the order changes no minimum).
            let d = |k: &u32| span.min_dist(self.poses[*k as usize].pos);
            self.near.sort_by(|a, b| d(a).total_cmp(&d(b)));
        }
    }

    fn row_bounds(&mut self, y: u32, x0: u32, ages: &[f64], out: &mut [f64]) {
        let peer = self.leaf_peer;
        let extra = [peer, peer.abs() * PEER_MARGIN];
        search::geom::own_row_bounds(
            &self.grid,
            &self.pose,
            self.w.w0,
            self.metric,
            extra,
            y,
            x0,
            ages,
            out,
        );
    }

    fn exact(&mut self, x: u32, y: u32, age: f64, theta: f64) -> f64 {
        let c: Point = self.grid.centre_of(x, y);
        let own = self.metric.dist_at(&self.own, c, self.pose.pos.dist(c));
        // The scan's arithmetic, operation for operation: `(base + w1·n)
        // .max(0)`, `w1·n` left out without peers. Rounding is monotone,
        // so with `leaf_peer ≥ w1·n` the value is at most `(base +
        // leaf_peer).max(0)`, and with `w1 ≥ 0` at most the value for any
        // `n'` ≥ the nearest distance `n`: once either is below `theta`
        // the cell cannot count and the rest is not computed (the search
        // only needs values that reach `theta`, [`Valuation::exact`]).
        let base = age + self.w.w0 * own;
        let value = |n: f64| {
            let peer_term = if n.is_finite() { self.w.w1 * n } else { 0.0 };
            (base + peer_term).max(0.0)
        };
        let cap = self.leaf_peer + self.leaf_peer.abs() * PEER_MARGIN;
        if (base + cap).max(0.0) < theta {
            return f64::NEG_INFINITY;
        }
        let nearest = if M::STRAIGHT {
            self.near
                .iter()
                .map(|&k| self.poses[k as usize].pos.dist2(c))
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        } else {
            // A flyable length is never below `lower` of the straight
            // line, so a peer whose line already reaches the running
            // minimum cannot lower it: its length is not computed. The
            // minimum of the rest is the minimum of all, bit for bit.
            let stop_early = self.w.w1 >= 0.0;
            let mut nearest = f64::INFINITY;
            for &k in self.near.iter() {
                let straight = self.poses[k as usize].pos.dist(c);
                if self.metric.lower(straight) < nearest {
                    let prepared = &self.prepared[k as usize];
                    nearest = nearest.min(self.metric.dist_at(prepared, c, straight));
                    if stop_early && value(nearest) < theta {
                        return f64::NEG_INFINITY;
                    }
                }
            }
            nearest
        };
        value(nearest)
    }
}

#[cfg(test)]
mod tests {
    use super::super::MrpPolicy;
    use super::*;
    use crate::distance::dubins::Dubins;
    use crate::distance::euclidean::Euclidean;
    use crate::search::SearchMode;
    use crate::search::testkit::{Case, case, pose_in, weight};
    use proptest::prelude::*;
    use surveil_world::messages::UavId;
    use surveil_world::rng::{below, uniform};

    fn same(a: &Best, b: &Best) -> bool {
        a.cell == b.cell
            && a.value.to_bits() == b.value.to_bits()
            && a.turn.to_bits() == b.turn.to_bits()
    }

    /// Peers anywhere, on cell centres, on top of the deciding UAV or of
    /// each other (the nearest-other term then ties exactly); sometimes
    /// none, sometimes the deciding UAV's own entry among them.
    fn peers(c: &mut Case, me: Pose) -> Vec<(UavId, Pose)> {
        let n = [0, 1, 2, 5, 40][below(&mut c.rng, 5) as usize];
        let mut out: Vec<(UavId, Pose)> = vec![];
        for k in 0..n {
            let p = match below(&mut c.rng, 4) {
                0 => me,
                1 if !out.is_empty() => out[below(&mut c.rng, out.len() as u64) as usize].1,
                _ => pose_in(&c.grid, &mut c.rng),
            };
            out.push((k + 1, p));
        }
        if below(&mut c.rng, 4) == 0 {
            out.push((0, pose_in(&c.grid, &mut c.rng)));
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Branch and bound picks exactly the plain scan's cell, value and
        /// turn, on random maps (distinct ages, exact ties, all equal, all
        /// zero), poses, peers, weights of either sign and both distance
        /// models, on grids whose blocks are cut by the edges.
        #[test]
        fn pruned_mrp_decides_as_the_plain_scan(seed in any::<u64>()) {
            let mut c = case(seed, 70);
            let w = MrpWeights {
                w0: weight(&c.grid, &mut c.rng, -30.0, 2.0),
                w1: weight(&c.grid, &mut c.rng, -5.0, 30.0),
            };
            let radius = (below(&mut c.rng, 3) == 0)
                .then(|| uniform(&mut c.rng, 0.0, 4.0) * c.grid.cell);
            let make = |mode| {
                let d: Box<dyn crate::distance::Distance> = match radius {
                    Some(r) => Box::new(Dubins::new(r)),
                    None => Box::new(Euclidean),
                };
                MrpPolicy::new(w, d).with_search(mode)
            };
            let (fast, slow) = (make(SearchMode::Pruned), make(SearchMode::Plain));
            for _ in 0..2 {
                let pose = pose_in(&c.grid, &mut c.rng);
                let peers = peers(&mut c, pose);
                let ctx = Context {
                    grid: &c.grid,
                    map: &c.map,
                    now: c.now,
                    me: 0,
                    pose,
                    peers: &peers,
                    speed: c.grid.cell,
                    r_sensor: c.grid.cell / 2.0,
                    sensing: Default::default(),
                    membership_changed: false,
                    pose_as_heard: None,
                    heard: None,
                };
                let model = match radius {
                    Some(r) => Model::Flyable(crate::distance::Flyable { radius: r }),
                    None => Model::Straight(crate::distance::Straight),
                };
                let pruned = best(&ctx, w, model, &mut MrpScratch::default());
                let pruned = pruned.expect("the search declined an ordinary case");
                let plain = slow.best(&ctx);
                prop_assert!(same(&pruned, &plain), "seed {seed}: pruned {pruned:?}, plain {plain:?}");
                prop_assert!(same(&fast.best(&ctx), &plain));
                // Again, starting from its own answer (the search's hint).
                prop_assert!(same(&fast.best(&ctx), &plain), "seed {seed}: from its hint");
            }
        }
    }
}
