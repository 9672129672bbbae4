//! The space decomposition's in-loop assignment heuristic, nearest first:
//! pairs (UAV, rectangle) taken in order of the squared distance from the
//! UAV to the rectangle's nearest cell centre (then UAV index, then
//! rectangle index), each UAV and rectangle used once; empty rectangles
//! (distance ∞) last.
//!
//! Sorting all `m²` pairs costs `O(m² log m)` per call, and the GA calls it
//! for every candidate partition: minutes for a thousand UAVs. The same
//! answer comes from a heap holding, for every UAV still free, its nearest
//! free rectangle: the smallest entry whose rectangle is still free is the
//! next pair the sorted order would accept (a pair that is valid now was
//! valid at every earlier step, so it was never passed over), and an entry
//! whose rectangle was taken is refreshed with the UAV's next nearest. The
//! nearest free rectangle comes from a bucket grid over the cells (each
//! rectangle listed in every bucket it overlaps), searched in rings.
//! Up to [`TABLE_UP_TO`] rectangles the same rule runs on the table of all
//! distances (no index, no heap). [`crate::policy::sd::greedy`] keeps the
//! sorted form as the reference.

use crate::partition::Rect;
use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeSet, BinaryHeap};
use surveil_world::{Grid, Point, Pose};

/// `(squared distance, uav, rect)`, ordered as the sorted form orders pairs.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Pair(f64, usize, usize);

impl Eq for Pair {}
impl PartialOrd for Pair {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Pair {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0
            .total_cmp(&o.0)
            .then(self.1.cmp(&o.1))
            .then(self.2.cmp(&o.2))
    }
}

/// Rectangles bucketed by the cells they cover.
struct RectIndex<'a> {
    grid: &'a Grid,
    rects: &'a [Rect],
    /// Bucket side in cells, bucket counts.
    side: u32,
    bx: u32,
    by: u32,
    buckets: Vec<Vec<u32>>,
}

impl<'a> RectIndex<'a> {
    fn new(grid: &'a Grid, rects: &'a [Rect]) -> Self {
        let k = (rects.len() as f64).sqrt().ceil().max(1.0) as u32;
        let side = grid.nx.max(grid.ny).div_ceil(k).max(1);
        let (bx, by) = (grid.nx.div_ceil(side), grid.ny.div_ceil(side));
        let mut buckets = vec![vec![]; (bx * by) as usize];
        for (p, r) in rects.iter().enumerate().filter(|(_, r)| !r.is_empty()) {
            for j in r.y0 / side..=(r.y0 + r.h - 1) / side {
                for i in r.x0 / side..=(r.x0 + r.w - 1) / side {
                    buckets[(j * bx + i) as usize].push(p as u32);
                }
            }
        }
        Self {
            grid,
            rects,
            side,
            bx,
            by,
            buckets,
        }
    }

    /// The free non-empty rectangle nearest to `p` (least squared distance
    /// to its nearest centre, then least index), if any.
    fn nearest_free(&self, p: Point, taken: &[bool]) -> Option<(f64, usize)> {
        let g = self.grid;
        let len = self.side as f64 * g.cell;
        let axis = |v: f64, n: u32| ((v / len).floor().max(0.0) as u32).min(n - 1);
        let (ci, cj) = (axis(p.x, self.bx), axis(p.y, self.by));
        let mut best: Option<(f64, usize)> = None;
        for r in 0..=self.bx.max(self.by) {
            if r >= 1 {
                let lb = (r - 1) as f64 * len * (1.0 - 1e-12);
                if best.is_some_and(|(d, _)| lb * lb > d) {
                    break;
                }
            }
            let (i0, i1) = (ci as i64 - r as i64, ci as i64 + r as i64);
            let (j0, j1) = (cj as i64 - r as i64, cj as i64 + r as i64);
            for j in j0.max(0)..=j1.min(self.by as i64 - 1) {
                for i in i0.max(0)..=i1.min(self.bx as i64 - 1) {
                    if r > 0 && j != j0 && j != j1 && i != i0 && i != i1 {
                        continue; // inside the ring: seen already
                    }
                    for &q in &self.buckets[(j as u32 * self.bx + i as u32) as usize] {
                        let q = q as usize;
                        if taken[q] {
                            continue;
                        }
                        let c = self.rects[q].nearest_centre(g, p).expect("non-empty");
                        let d = p.dist2(c);
                        if best.is_none_or(|(bd, bq)| d.total_cmp(&bd).then(q.cmp(&bq)).is_lt()) {
                            best = Some((d, q));
                        }
                    }
                }
            }
        }
        best
    }
}

/// Rectangles up to which [`nearest_first`] works on the table of all
/// `m²` distances instead of the bucket grid and the heap: 32. The GA
/// calls it hundreds of times a plan, and for a dozen UAVs the index's
/// allocations and ring scans cost several times the table (on a 60 × 10
/// strip with 12 UAVs the buckets are 15 cells wide, so most rectangles
/// are scanned for every UAV anyway); sorting the table's pairs costs as
/// much again as the heap.
pub const TABLE_UP_TO: usize = 32;

/// Per rectangle, the index into `uavs` of the UAV the nearest-first
/// heuristic gives it (identical to sorting all pairs).
pub fn nearest_first(grid: &Grid, rects: &[Rect], uavs: &[(u32, Pose)]) -> Vec<usize> {
    if rects.len() <= TABLE_UP_TO {
        return by_table(grid, rects, uavs);
    }
    by_heap(grid, rects, uavs)
}

/// The heap's rule on a table of distances: every free UAV's nearest
/// free rectangle is kept, the least of those pairs is taken, and the
/// UAVs whose nearest it was look again. `O(m²)` distances, no sorting.
fn by_table(grid: &Grid, rects: &[Rect], uavs: &[(u32, Pose)]) -> Vec<usize> {
    let m = rects.len();
    let mut d = Vec::with_capacity(m * uavs.len());
    for &(_, pose) in uavs {
        // [`Rect::nearest_centre`] rounds the point to a cell and clamps
        // that into the rectangle: the rounding is the UAV's, done once.
        let p = pose.pos;
        let (fx, fy) = (
            (p.x / grid.cell - 0.5).round(),
            (p.y / grid.cell - 0.5).round(),
        );
        d.extend(rects.iter().map(|r| {
            if r.is_empty() {
                return f64::INFINITY;
            }
            let ix = fx.clamp(r.x0 as f64, (r.x0 + r.w - 1) as f64) as u32;
            let iy = fy.clamp(r.y0 as f64, (r.y0 + r.h - 1) as f64) as u32;
            p.dist2(grid.centre_of(ix, iy))
        }));
    }
    let mut owner = vec![usize::MAX; m];
    let nearest = |i: usize, owner: &[usize]| -> Option<Pair> {
        let row = &d[i * m..(i + 1) * m];
        let mut best: Option<Pair> = None;
        for (p, &dp) in row.iter().enumerate() {
            let c = Pair(dp, i, p);
            if owner[p] == usize::MAX && best.is_none_or(|b| c < b) {
                best = Some(c);
            }
        }
        best
    };
    let mut next: Vec<Option<Pair>> = (0..uavs.len()).map(|i| nearest(i, &owner)).collect();
    while let Some(Pair(_, i, p)) = next.iter().flatten().min().copied() {
        owner[p] = i;
        next[i] = None;
        for (k, e) in next.iter_mut().enumerate() {
            if e.is_some_and(|e| e.2 == p) {
                *e = nearest(k, &owner);
            }
        }
    }
    owner
}

/// The heap over each free UAV's nearest free rectangle (module notes).
fn by_heap(grid: &Grid, rects: &[Rect], uavs: &[(u32, Pose)]) -> Vec<usize> {
    let m = rects.len();
    let index = RectIndex::new(grid, rects);
    let mut taken = vec![false; m];
    let mut empty_free: BTreeSet<usize> = (0..m).filter(|&p| rects[p].is_empty()).collect();
    let mut owner = vec![usize::MAX; m];
    let next = |i: usize, taken: &[bool], empty_free: &BTreeSet<usize>| -> Option<Pair> {
        match index.nearest_free(uavs[i].1.pos, taken) {
            Some((d, p)) => Some(Pair(d, i, p)),
            None => empty_free.first().map(|&p| Pair(f64::INFINITY, i, p)),
        }
    };
    let mut heap: BinaryHeap<Reverse<Pair>> = (0..uavs.len())
        .filter_map(|i| next(i, &taken, &empty_free))
        .map(Reverse)
        .collect();
    while let Some(Reverse(Pair(d, i, p))) = heap.pop() {
        if !taken[p] {
            taken[p] = true;
            empty_free.remove(&p);
            owner[p] = i;
            continue;
        }
        if let Some(pair) = next(i, &taken, &empty_free) {
            debug_assert!(pair.0.total_cmp(&d).is_ge());
            heap.push(Reverse(pair));
        }
    }
    owner
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::partition::{decode, gene_count};
    use proptest::prelude::*;

    proptest! {
        /// The heap form gives every rectangle the UAV the sorted form
        /// gives it, on random partitions (with empty parts when UAVs
        /// outnumber cells) and UAVs anywhere, also stacked on one point.
        #[test]
        fn equals_sorting_every_pair(
            nx in 1u32..40, ny in 1u32..40, m in 1usize..60,
            genes in proptest::collection::vec(0.0f64..2.0, 60),
            at in proptest::collection::vec((-0.2f64..1.2, -0.2f64..1.2), 60),
            stacked in any::<bool>(),
        ) {
            let grid = Grid::new(nx, ny, 0.5);
            let rects = decode(&grid, &genes[..gene_count(m)], m);
            let uavs: Vec<(u32, Pose)> = (0..m)
                .map(|i| {
                    let (x, y) = if stacked { at[0] } else { at[i] };
                    (i as u32, Pose { pos: Point::new(x * grid.width(), y * grid.height()), heading: 0.0 })
                })
                .collect();
            let reference = crate::policy::sd::greedy(&grid, &rects, &uavs);
            prop_assert_eq!(&by_heap(&grid, &rects, &uavs), &reference);
            prop_assert_eq!(&by_table(&grid, &rects, &uavs), &reference);
            prop_assert_eq!(&nearest_first(&grid, &rects, &uavs), &reference);
        }
    }
}
