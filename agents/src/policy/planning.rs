//! Finite-horizon planning (paper §2, "Comparison with Planning Based
//! Approach"): the longest path of `h` moves through the cell graph, the
//! length being the sum of the ages of the cells entered, found by a
//! longest-path variant of Dijkstra's algorithm; the UAV flies toward the
//! first cell of that path and replans every tick. Horizons 1, 2 and 3 are
//! the paper's (`planning-h1` .. `planning-h3`).
//!
//! **Graph.** Nodes are cells. The successors of a cell are the cells whose
//! centres lie within `√5` cell sides of its centre: the 5×5 block around
//! it without its corners and without itself, **20 cells**, the paper's
//! "~20 for our problem" (a 3×3 block gives 8, a radius of 2 gives 12,
//! the full 5×5 block 24). Near the walls the cells outside are dropped.
//! The path starts in the cell holding the UAV; its first move may also
//! stay in that cell (go to its centre, which an off-centre UAV may not
//! have covered yet: then its age is not zero and it may be worth it).
//!
//! **Edge weight.** Each move is one step of the plan, taken as one tick
//! whatever its length: the graph is the paper's "cells reachable in one
//! tick", and the weight of a move is the age of the cell entered at that
//! step, `T_c + k` at step `k` (1-based) if the path has not entered `c`
//! before, `k - k_v` if it entered `c` at step `k_v`. Moves are *not*
//! timed by their true flight time: with every age equal, "age at
//! arrival" would reward the farthest cell, and a UAV replanning every
//! tick would flip between far cells on opposite sides and never leave
//! its cell. Counting steps keeps the paper's weights (ages) and lets
//! ties fall to the least heading change. The cells swept between centres
//! are not credited: the paper weighs only "the age of the cell" entered.
//!
//! **Search.** Because the weights depend on the path (revisits), a label
//! is a partial path, not a cell. Labels are settled in order of an upper
//! bound on any completion (`value + Σ_remaining (A_max + k)`, with
//! `A_max` the oldest age in the map and `k` the step): Dijkstra's order
//! with the sign of the objective flipped, which is exact because the
//! bound never underestimates. The first complete
//! path settled is a longest one; every path tying with it (relative
//! [`crate::decide::TIE_EPS`]) is then settled too, and among those the least
//! heading change toward the first cell wins, then the lower cell id (the
//! paper's tie-break). The worst case settles `O(20^h)` labels.

use super::def::PolicyDef;
use crate::decide::{Best, BuildArgs, Context, Policy, heading_change};
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use surveil_world::{CellId, Point};

/// Longest planning horizon: the search settles up to `20^h` labels per
/// tick, 160 000 at 4 (the paper stops at 3); 5 would be 3.2 million.
pub const MAX_HORIZON: u32 = 4;

/// `policy = "planning"`: the longest path of `horizon` moves through the
/// 20-neighbour cell graph; results name it `planning-h<horizon>`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanningSpec {
    /// Moves looked ahead, 1 to [`MAX_HORIZON`]; the paper uses 1–3.
    pub horizon: u32,
}

impl PolicyDef for PlanningSpec {
    const NAME: &'static str = "planning";

    fn label(&self) -> String {
        format!("planning-h{}", self.horizon)
    }

    fn check(&self) -> surveil_world::check::Checked {
        surveil_world::check::int_in("horizon", self.horizon, 1, MAX_HORIZON)
    }

    fn build(&self, _args: BuildArgs) -> Box<dyn Policy> {
        Box::new(PlanningPolicy::new(self.horizon as usize))
    }
}

/// Squared reach of one move, in cell sides (see the module doc).
const REACH2: i32 = 5;

/// The finite-horizon planning policy for one UAV.
pub struct PlanningPolicy {
    horizon: usize,
    offsets: Vec<(i32, i32)>,
    labels: Vec<Label>,
    heap: BinaryHeap<Open>,
}

/// A partial path: its last cell, arrival time and length so far.
#[derive(Clone, Copy, Debug)]
struct Label {
    parent: u32,
    cell: CellId,
    depth: u32,
    t: f64,
    value: f64,
}

/// A label waiting to be settled: highest bound first, then oldest label.
#[derive(Clone, Copy, Debug)]
struct Open {
    bound: f64,
    label: u32,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        self.bound
            .total_cmp(&o.bound)
            .then_with(|| o.label.cmp(&self.label))
    }
}

const ROOT: u32 = u32::MAX;

impl PlanningPolicy {
    /// A planner looking `horizon` moves ahead (0 is taken as 1).
    pub fn new(horizon: usize) -> Self {
        let mut offsets = vec![];
        for dy in -2i32..=2 {
            for dx in -2i32..=2 {
                if (dx, dy) != (0, 0) && dx * dx + dy * dy <= REACH2 {
                    offsets.push((dx, dy));
                }
            }
        }
        Self {
            horizon: horizon.max(1),
            offsets,
            labels: vec![],
            heap: BinaryHeap::new(),
        }
    }

    /// Number of successors of an interior cell (20).
    pub fn degree(&self) -> usize {
        self.offsets.len()
    }

    /// Age of `cell` entered at step `t` after the path ending in `parent`.
    fn weight(&self, ctx: &Context, parent: u32, cell: CellId, t: f64) -> f64 {
        let mut p = parent;
        while p != ROOT {
            let l = &self.labels[p as usize];
            if l.cell == cell {
                return t - l.t;
            }
            p = l.parent;
        }
        ctx.map.age(cell, ctx.now) as f64 + t
    }

    fn push(&mut self, ctx: &Context, parent: u32, cell: CellId, a_max: f64) {
        let (v0, depth) = match parent {
            ROOT => (0.0, 0),
            p => {
                let l = &self.labels[p as usize];
                (l.value, l.depth)
            }
        };
        let depth = depth + 1;
        let t = depth as f64;
        let value = v0 + self.weight(ctx, parent, cell, t);
        // Σ_{k = depth+1 ..= horizon} (a_max + k)
        let (d, h) = (t, self.horizon as f64);
        let bound = value + (h - d) * a_max + (h * (h + 1.0) - d * (d + 1.0)) / 2.0;
        let label = self.labels.len() as u32;
        self.labels.push(Label {
            parent,
            cell,
            depth,
            t,
            value,
        });
        self.heap.push(Open { bound, label });
    }

    fn first_cell(&self, mut label: u32) -> CellId {
        while self.labels[label as usize].parent != ROOT {
            label = self.labels[label as usize].parent;
        }
        self.labels[label as usize].cell
    }

    /// The longest path's first cell and its length.
    pub fn plan(&mut self, ctx: &Context) -> Best {
        self.labels.clear();
        self.heap.clear();
        let g = ctx.grid;
        let a_max = ctx.map.max_age(ctx.now).max(0) as f64;
        let start = g.cell_at(ctx.pose.pos);
        let mut kids: Vec<CellId> = vec![start];
        kids.extend(self.neighbours(ctx, start));
        for &c in &kids {
            self.push(ctx, ROOT, c, a_max);
        }
        let mut best = Best::NONE;
        while let Some(Open { bound, label }) = self.heap.pop() {
            if bound < best.value - crate::decide::TIE_EPS * best.value.abs().max(1.0) {
                break;
            }
            let l = self.labels[label as usize];
            kids.clear();
            if l.depth < self.horizon as u32 {
                kids.extend(self.neighbours(ctx, l.cell));
            }
            if kids.is_empty() {
                let first = self.first_cell(label);
                best.offer(l.value, first, || {
                    heading_change(&ctx.pose, g.centre(first))
                });
                continue;
            }
            for &c in &kids {
                self.push(ctx, label, c, a_max);
            }
        }
        best
    }

    fn neighbours<'a>(
        &'a self,
        ctx: &'a Context,
        cell: CellId,
    ) -> impl Iterator<Item = CellId> + 'a {
        let g = ctx.grid;
        let (ix, iy) = g.coords(cell);
        self.offsets.iter().filter_map(move |&(dx, dy)| {
            let (x, y) = (ix as i64 + dx as i64, iy as i64 + dy as i64);
            (x >= 0 && y >= 0 && x < g.nx as i64 && y < g.ny as i64)
                .then(|| g.id(x as u32, y as u32))
        })
    }
}

impl Policy for PlanningPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        ctx.grid.centre(self.plan(ctx).cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_world::{AgeMap, Grid, Pose};

    fn ctx<'a>(grid: &'a Grid, map: &'a AgeMap, pos: Point, speed: f64) -> Context<'a> {
        Context {
            grid,
            map,
            now: 1000,
            me: 0,
            pose: Pose { pos, heading: 0.0 },
            peers: &[],
            speed,
            r_sensor: grid.cell / 2.0,
            sensing: Default::default(),
            membership_changed: false,
            pose_as_heard: None,
            heard: None,
        }
    }

    /// Brute force over every path of `h` moves, same weights.
    fn brute(p: &PlanningPolicy, c: &Context, h: usize) -> f64 {
        fn go(p: &PlanningPolicy, c: &Context, path: &mut Vec<(CellId, f64)>, left: usize) -> f64 {
            if left == 0 {
                return 0.0;
            }
            let cands: Vec<CellId> = match path.last() {
                None => {
                    let s = c.grid.cell_at(c.pose.pos);
                    std::iter::once(s).chain(p.neighbours(c, s)).collect()
                }
                Some(&(cell, _)) => p.neighbours(c, cell).collect(),
            };
            let mut best = f64::NEG_INFINITY;
            for n in cands {
                let tn = path.len() as f64 + 1.0;
                let w = match path.iter().rev().find(|(v, _)| *v == n) {
                    Some(&(_, tv)) => tn - tv,
                    None => c.map.age(n, c.now) as f64 + tn,
                };
                path.push((n, tn));
                best = best.max(w + go(p, c, path, left - 1));
                path.pop();
            }
            best
        }
        go(p, c, &mut vec![], h)
    }

    #[test]
    fn an_interior_cell_has_twenty_successors() {
        let p = PlanningPolicy::new(1);
        assert_eq!(p.degree(), 20);
        let g = Grid::new(9, 9, 1.0);
        let map = AgeMap::for_grid(&g);
        let c = ctx(&g, &map, g.centre(40), 1.0);
        assert_eq!(p.neighbours(&c, 40).count(), 20);
        // A corner keeps the quarter-block: 7 cells.
        assert_eq!(p.neighbours(&c, 0).count(), 7);
    }

    /// The best-first search returns the brute-force longest path length
    /// on random maps, for every horizon the paper uses.
    #[test]
    fn search_matches_brute_force() {
        use surveil_world::rng::{Purpose, below, stream, uniform};
        let g = Grid::new(7, 6, 1.0);
        let mut r = stream(9, 0, 0, Purpose::Policy);
        for case in 0..30 {
            let last: Vec<i64> = (0..g.len())
                .map(|_| 1000 - below(&mut r, 40) as i64)
                .collect();
            let map = AgeMap::from_last_seen(last);
            let pos = Point::new(uniform(&mut r, 0.0, 7.0), uniform(&mut r, 0.0, 6.0));
            let speed = [0.6, 1.0, 2.5][case % 3]; // must not matter
            let c = ctx(&g, &map, pos, speed);
            for h in 1..=3 {
                let mut p = PlanningPolicy::new(h);
                let got = p.plan(&c).value;
                let want = brute(&p, &c, h);
                assert!(
                    (got - want).abs() < 1e-9,
                    "case {case} h {h}: {got} vs {want}"
                );
            }
        }
    }

    /// A cell entered twice counts only the ticks since the first entry:
    /// on two cells, `1 → 0 → 1` weighs `(T1 + 1) + 2 + 2`, not `2·T1 + …`.
    #[test]
    fn revisits_are_weighed_by_the_time_since_the_visit() {
        let g = Grid::new(2, 1, 1.0);
        let map = AgeMap::from_last_seen(vec![1000, 950]);
        let c = ctx(&g, &map, g.centre(0), 1.0);
        let best = PlanningPolicy::new(3).plan(&c);
        assert_eq!(best.cell, 1);
        assert!((best.value - 55.0).abs() < 1e-9, "{}", best.value);
    }
}
