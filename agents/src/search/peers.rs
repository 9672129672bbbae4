//! A spatial index of the peers' positions, so that the multi-UAV policy's
//! nearest-other term costs a handful of peers per block of cells instead
//! of every peer for every cell.
//!
//! A uniform bucket grid over the peers' bounding box, about two peers a
//! bucket, stored as one sorted array (no per-bucket allocation). Queries
//! visit buckets in rings of growing Chebyshev distance around the
//! buckets a box covers; a peer in ring `r ≥ 1` is at least `(r − 1)`
//! bucket sides from the box, which is when a ring search may stop.

use crate::distance::span::Span;
use surveil_world::Point;

/// Up to this many peers, queries visit every peer in one pass instead of
/// ring by ring (measured faster at 9 peers).
const LINEAR: usize = 16;

/// Peers bucketed by position.
#[derive(Clone, Debug, Default)]
pub struct PeerIndex {
    points: Vec<Point>,
    /// Bucket grid: origin, bucket side, size.
    origin: Point,
    side: f64,
    gx: usize,
    gy: usize,
    /// `start[b]..start[b + 1]` indexes `order` for bucket `b`.
    start: Vec<u32>,
    order: Vec<u32>,
}

impl PeerIndex {
    /// Rebuilds the index over `points` (reusing its buffers).
    pub fn rebuild(&mut self, points: impl IntoIterator<Item = Point>) {
        self.points.clear();
        self.points.extend(points);
        let n = self.points.len();
        if n <= LINEAR {
            return; // queries take one pass; no buckets needed
        }
        let (mut lo, mut hi) = (
            Point::new(f64::INFINITY, f64::INFINITY),
            Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in &self.points {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let extent = (hi.x - lo.x).max(hi.y - lo.y);
        let per_side = ((n as f64 / 2.0).sqrt().ceil() as usize).max(1);
        self.side = if extent > 0.0 && n > 0 {
            extent / per_side as f64
        } else {
            1.0
        };
        self.origin = if n > 0 { lo } else { Point::default() };
        let cells = |len: f64| ((len / self.side).floor() as usize + 1).min(per_side + 1);
        (self.gx, self.gy) = if n > 0 {
            (cells(hi.x - lo.x), cells(hi.y - lo.y))
        } else {
            (1, 1)
        };
        self.start.clear();
        self.start.resize(self.gx * self.gy + 1, 0);
        for k in 0..n {
            let b = self.bucket_of(self.points[k]);
            self.start[b + 1] += 1;
        }
        for b in 0..self.gx * self.gy {
            self.start[b + 1] += self.start[b];
        }
        self.order.clear();
        self.order.resize(n, 0);
        let mut fill = self.start.clone();
        for k in 0..n {
            let b = self.bucket_of(self.points[k]);
            self.order[fill[b] as usize] = k as u32;
            fill[b] += 1;
        }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    pub fn point(&self, k: usize) -> Point {
        self.points[k]
    }

    fn axis(&self, v: f64, o: f64, n: usize) -> usize {
        (((v - o) / self.side).floor().max(0.0) as usize).min(n - 1)
    }

    fn bucket_of(&self, p: Point) -> usize {
        self.axis(p.y, self.origin.y, self.gy) * self.gx + self.axis(p.x, self.origin.x, self.gx)
    }

    /// Visits the peers ring by ring around `span` until `stop(lower
    /// bound on the distance of the peers still unvisited)` says enough.
    fn rings<S>(
        &self,
        span: &Span,
        state: &mut S,
        visit: impl Fn(&mut S, usize),
        stop: impl Fn(&S, f64) -> bool,
    ) {
        if self.points.is_empty() {
            return;
        }
        if self.points.len() <= LINEAR {
            // A few peers: one pass costs less than the rings' bookkeeping
            // (the same peers are visited, in index order).
            for k in 0..self.points.len() {
                visit(state, k);
            }
            return;
        }
        let bx0 = self.axis(span.lo.x, self.origin.x, self.gx);
        let bx1 = self.axis(span.hi.x, self.origin.x, self.gx);
        let by0 = self.axis(span.lo.y, self.origin.y, self.gy);
        let by1 = self.axis(span.hi.y, self.origin.y, self.gy);
        let max_r = self.gx.max(self.gy);
        for r in 0..=max_r {
            if r >= 1 && stop(state, (r - 1) as f64 * self.side * (1.0 - 1e-12)) {
                return;
            }
            let (x0, x1) = (bx0 as isize - r as isize, (bx1 + r) as isize);
            let (y0, y1) = (by0 as isize - r as isize, (by1 + r) as isize);
            let gx = self.gx as isize;
            let bucket = |state: &mut S, x: isize, y: isize| {
                let b = y as usize * self.gx + x as usize;
                for &k in &self.order[self.start[b] as usize..self.start[b + 1] as usize] {
                    visit(state, k as usize);
                }
            };
            for y in y0.max(0)..=y1.min(self.gy as isize - 1) {
                if r == 0 || y == y0 || y == y1 {
                    for x in x0.max(0)..=x1.min(gx - 1) {
                        bucket(state, x, y);
                    }
                } else {
                    // Between its first and last rows a ring is its two
                    // end columns, where they exist.
                    if x0 >= 0 {
                        bucket(state, x0, y);
                    }
                    if x1 < gx {
                        bucket(state, x1, y);
                    }
                }
            }
        }
    }

    /// `min` over peers of their greatest distance to the box: an upper
    /// bound on every centre's nearest-peer distance (∞ without peers).
    pub fn nearest_max(&self, span: &Span) -> f64 {
        let mut best = f64::INFINITY;
        self.rings(
            span,
            &mut best,
            |b, k| *b = b.min(span.max_dist(self.points[k])),
            |b, lb| lb > *b,
        );
        best
    }

    /// `min` over peers `k` of `f(k)`, for an `f` never below peer `k`'s
    /// least distance to the box (∞ without peers): with `f` a peer's
    /// greatest flyable length to the box, an upper bound on every
    /// centre's nearest flyable length.
    /// `f` is given the least so far, which it may return for a peer that
    /// cannot go below it.
    pub fn nearest_by(&self, span: &Span, f: impl Fn(usize, f64) -> f64) -> f64 {
        let mut best = f64::INFINITY;
        self.rings(
            span,
            &mut best,
            |b, k| *b = b.min(f(k, *b)),
            |b, lb| lb > *b,
        );
        best
    }

    /// `min` over peers of their least distance to the box: a lower bound
    /// on every centre's nearest-peer distance (∞ without peers).
    pub fn nearest_min(&self, span: &Span) -> f64 {
        let mut best = f64::INFINITY;
        self.rings(
            span,
            &mut best,
            |b, k| *b = b.min(span.min_dist(self.points[k])),
            |b, lb| lb > *b,
        );
        best
    }

    /// Every peer whose least distance to the box is at most `reach`, in
    /// ascending index order (so ties are met in the order the plain scan
    /// meets them).
    pub fn within(&self, span: &Span, reach: f64, out: &mut Vec<u32>) {
        out.clear();
        self.rings(
            span,
            out,
            |o, k| {
                if span.min_dist(self.points[k]) <= reach {
                    o.push(k as u32);
                }
            },
            |_, lb| lb > reach,
        );
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The ring searches find what a pass over every peer finds.
        #[test]
        fn ring_searches_equal_a_full_pass(
            pts in proptest::collection::vec((0.0..100.0f64, 0.0..100.0f64), 0..80),
            (x, y, w, h) in (0.0..100.0f64, 0.0..100.0f64, 0.0..20.0f64, 0.0..20.0f64),
            reach in 0.0..60.0f64,
        ) {
            let mut idx = PeerIndex::default();
            idx.rebuild(pts.iter().map(|&(a, b)| Point::new(a, b)));
            let span = Span { lo: Point::new(x, y), hi: Point::new(x + w, y + h) };
            let all: Vec<Point> = pts.iter().map(|&(a, b)| Point::new(a, b)).collect();
            let max = all.iter().map(|&p| span.max_dist(p)).fold(f64::INFINITY, f64::min);
            let min = all.iter().map(|&p| span.min_dist(p)).fold(f64::INFINITY, f64::min);
            prop_assert_eq!(idx.nearest_max(&span), max);
            prop_assert_eq!(idx.nearest_min(&span), min);
            let want: Vec<u32> = (0..all.len() as u32).filter(|&k| span.min_dist(all[k as usize]) <= reach).collect();
            let mut got = vec![];
            idx.within(&span, reach, &mut got);
            prop_assert_eq!(got, want);
        }
    }
}
