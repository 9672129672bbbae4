//! Best-first branch and bound over an age map's pyramid, returning
//! exactly what the plain scan (every cell in id order through
//! [`Best::offer`]) returns. See [`super`] for why the answer is the same.

use super::geom::{CellBox, min_turn};
use super::{Query, Valuation};
use crate::decide::{Best, TIE_EPS, heading_change};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Width of the value window kept below the best, in tie tolerances.
const WINDOW: f64 = 8.0;
/// A gap wider than this many tie tolerances separates the cells that can
/// still matter to the tie-break from those that cannot.
const GAP: f64 = 2.0;
/// The turn tie-break's tolerance in [`Best::offer`], and the window and
/// gap used for it when every value is zero.
const TURN_EPS: f64 = 1e-12;
const TURN_WINDOW: f64 = 16.0 * TURN_EPS;
const TURN_GAP: f64 = 2.0 * TURN_EPS;

fn tol(v: f64) -> f64 {
    TIE_EPS * v.abs().max(1.0)
}

/// A pyramid node waiting in the queue: `key` is its bound (values) or
/// minus its least turn (turns), so the heap pops the most promising.
#[derive(Clone, Copy, Debug)]
struct Node {
    key: f64,
    level: u32,
    i: u32,
    j: u32,
}

impl PartialEq for Node {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        self.key
            .total_cmp(&o.key)
            .then(o.level.cmp(&self.level))
            .then(o.j.cmp(&self.j))
            .then(o.i.cmp(&self.i))
    }
}

/// Buffers a policy keeps between decisions, so a search allocates nothing.
#[derive(Debug, Default)]
pub struct Scratch {
    heap: BinaryHeap<Node>,
    /// `(value or turn, cell)` of the cells that may matter.
    cands: Vec<(f64, u32)>,
    ages: Vec<f64>,
    bounds: Vec<f64>,
    /// The last answer: evaluated first in the next search (a reactive
    /// policy's best cell seldom moves from one tick to the next), so
    /// that the threshold starts high and most blocks are dropped
    /// unopened. Only the amount of work depends on it, not the answer.
    hint: Option<u32>,
    /// The cell evaluated ahead of the search (not offered again).
    seeded: Option<u32>,
}

/// The cells of node `(i, j)` of pyramid level `k` (0 = the leaf blocks),
/// clipped to the query's region.
fn node_box(q: &Query, k: usize, i: u32, j: u32) -> CellBox {
    let s = q.map.pyramid().levels()[k].span_shift;
    CellBox {
        x0: i << s,
        y0: j << s,
        x1: ((i + 1) << s).min(q.grid.nx),
        y1: ((j + 1) << s).min(q.grid.ny),
    }
    .clip(&q.region)
}

/// Pushes the non-empty children of node `n` (level ≥ 1) that `key`
/// keeps (`Some(key)`), given each child's box and index.
fn push_children(
    q: &Query,
    n: &Node,
    heap: &mut BinaryHeap<Node>,
    mut key: impl FnMut(&CellBox, u32, u32) -> Option<f64>,
) {
    let levels = q.map.pyramid().levels();
    let k = n.level as usize;
    let (below, shift) = (&levels[k - 1], levels[k].shift);
    for cj in (n.j << shift)..((n.j + 1) << shift).min(below.ny) {
        for ci in (n.i << shift)..((n.i + 1) << shift).min(below.nx) {
            let b = node_box(q, k - 1, ci, cj);
            if b.is_empty() {
                continue;
            }
            if let Some(key) = key(&b, ci, cj) {
                heap.push(Node {
                    key,
                    level: (k - 1) as u32,
                    i: ci,
                    j: cj,
                });
            }
        }
    }
}

/// The age (as the plain scan computes it) of a stored value.
fn age_of(q: &Query, stored: u32) -> f64 {
    (q.now - (q.map.base() + stored as i64)) as f64
}

/// The best cell of the region, or `None` when the tie structure is too
/// dense to prove the answer from a part of the map (the caller then
/// scans; never seen outside constructed cases).
pub fn best<V: Valuation>(q: &Query, v: &mut V, s: &mut Scratch) -> Option<Best> {
    let found = search(q, v, s);
    s.hint = found.as_ref().map(|b| b.cell);
    found
}

fn search<V: Valuation>(q: &Query, v: &mut V, s: &mut Scratch) -> Option<Best> {
    if !q.map.fits(q.grid) || q.region.is_empty() {
        return None;
    }
    let levels = q.map.pyramid().levels();
    let top = levels.len() - 1;
    s.heap.clear();
    s.cands.clear();
    let root = node_box(q, top, 0, 0);
    let key = v.node_bound(
        &root,
        &root.centres(q.grid),
        age_of(q, levels[top].get(0, 0)),
        f64::NEG_INFINITY,
    );
    s.heap.push(Node {
        key,
        level: top as u32,
        i: 0,
        j: 0,
    });
    let (mut best, mut theta) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    s.seeded = None;
    if let Some(cell) = s.hint.filter(|&c| (c as usize) < q.grid.len()) {
        let (x, y) = (cell % q.grid.nx, cell / q.grid.nx);
        if q.region.contains(x, y) {
            // The value any leaf would give it: an ordinary candidate.
            let shift = levels[0].span_shift;
            let b = node_box(q, 0, x >> shift, y >> shift);
            v.enter_leaf(&b, &b.centres(q.grid));
            let age = (q.now - q.map.base()) as f64 - q.map.stored()[cell as usize] as f64;
            let val = v.exact(x, y, age, f64::NEG_INFINITY);
            s.cands.push((val, cell));
            s.seeded = Some(cell);
            best = val;
            theta = val - WINDOW * tol(val);
        }
    }
    while let Some(n) = s.heap.pop() {
        if n.key < theta {
            break;
        }
        if n.key <= 0.0 && best <= 0.0 {
            // Nothing explored is above zero and nothing left can be:
            // every value is exactly zero, the tie-break alone decides.
            return least_turn(q, s);
        }
        let k = n.level as usize;
        if k == 0 {
            leaf(q, v, s, n, &mut best, &mut theta);
            continue;
        }
        let below = &levels[k - 1];
        push_children(q, &n, &mut s.heap, |b, ci, cj| {
            let oldest = age_of(q, below.get(ci, cj));
            let key = v.node_bound(b, &b.centres(q.grid), oldest, theta);
            (key >= theta).then_some(key)
        });
    }
    resolve(q, s, best, theta)
}

/// Evaluates the cells of one leaf block: cheap bounds for the whole
/// block, row by row, then the exact value of each cell whose bound
/// reaches the threshold, the highest bound first (so the threshold
/// rises before the weaker cells are reached; a full sort by bound was
/// measured no faster), then id order. Every cell whose value reaches the
/// final threshold is still evaluated, since its bound is at least its
/// value.
fn leaf<V: Valuation>(
    q: &Query,
    v: &mut V,
    s: &mut Scratch,
    n: Node,
    best: &mut f64,
    theta: &mut f64,
) {
    let b = node_box(q, 0, n.i, n.j);
    v.enter_leaf(&b, &b.centres(q.grid));
    let (nx, w) = (q.grid.nx, (b.x1 - b.x0) as usize);
    let cells = w * (b.y1 - b.y0) as usize;
    s.ages.resize(cells, 0.0);
    s.bounds.resize(cells, 0.0);
    let stored = q.map.stored();
    let base_age = (q.now - q.map.base()) as f64;
    for (r, y) in (b.y0..b.y1).enumerate() {
        let row = &stored[(y * nx + b.x0) as usize..(y * nx + b.x1) as usize];
        let ages = &mut s.ages[r * w..(r + 1) * w];
        for (a, &st) in ages.iter_mut().zip(row) {
            // Exact: both are integers far below 2^53.
            *a = base_age - st as f64;
        }
        v.row_bounds(y, b.x0, ages, &mut s.bounds[r * w..(r + 1) * w]);
    }
    // The cell of the highest bound first, then the rest in id order.
    let first = (0..cells).fold(0, |m, i| if s.bounds[i] > s.bounds[m] { i } else { m });
    let rest = (0..cells).filter(|&i| i != first);
    for i in std::iter::once(first).chain(rest) {
        if s.bounds[i] < *theta {
            continue;
        }
        let (x, y) = (b.x0 + (i % w) as u32, b.y0 + (i / w) as u32);
        if s.seeded == Some(y * nx + x) {
            continue; // already a candidate
        }
        let val = v.exact(x, y, s.ages[i], *theta);
        if val >= *theta {
            s.cands.push((val, y * nx + x));
            if val > *best {
                *best = val;
                *theta = val - WINDOW * tol(val);
            }
        }
    }
}

/// From the cells within the window of the maximum, the set the plain
/// scan's answer depends on (those above the first wide gap), scanned in
/// id order exactly as the plain scan offers them.
fn resolve(q: &Query, s: &mut Scratch, best: f64, theta: f64) -> Option<Best> {
    if best == f64::NEG_INFINITY {
        return None;
    }
    s.cands.retain(|c| c.0 >= theta);
    s.cands
        .sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let gap = GAP * tol(best);
    let keep = (0..s.cands.len()).find(|&i| {
        let next = s.cands.get(i + 1).map_or(theta, |c| c.0);
        s.cands[i].0 - next > gap
    })?;
    let kept = &mut s.cands[..=keep];
    kept.sort_unstable_by_key(|c| c.1);
    let mut out = Best::NONE;
    for &(val, cell) in kept.iter() {
        out.offer(val, cell, || heading_change(&q.pose, q.grid.centre(cell)));
    }
    Some(out)
}

/// Every value is zero: the plain scan keeps the least heading change
/// (within its 1e-12), then the lowest id. Best-first over the pyramid by
/// a lower bound on the turn, with the same window-and-gap argument.
fn least_turn(q: &Query, s: &mut Scratch) -> Option<Best> {
    let levels = q.map.pyramid().levels();
    let top = levels.len() - 1;
    s.heap.clear();
    s.cands.clear();
    let turn_key = |b: &CellBox| -min_turn(&q.pose, &b.centres(q.grid));
    let root = node_box(q, top, 0, 0);
    s.heap.push(Node {
        key: turn_key(&root),
        level: top as u32,
        i: 0,
        j: 0,
    });
    let mut least = f64::INFINITY;
    while let Some(n) = s.heap.pop() {
        if -n.key > least + TURN_WINDOW {
            break;
        }
        let k = n.level as usize;
        if k == 0 {
            let b = node_box(q, 0, n.i, n.j);
            for y in b.y0..b.y1 {
                for x in b.x0..b.x1 {
                    let t = heading_change(&q.pose, q.grid.centre_of(x, y));
                    if t <= least + TURN_WINDOW {
                        s.cands.push((t, q.grid.id(x, y)));
                        least = least.min(t);
                    }
                }
            }
            continue;
        }
        push_children(q, &n, &mut s.heap, |b, _, _| {
            let key = turn_key(b);
            (-key <= least + TURN_WINDOW).then_some(key)
        });
    }
    let limit = least + TURN_WINDOW;
    s.cands.retain(|c| c.0 <= limit);
    s.cands
        .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let keep = (0..s.cands.len()).find(|&i| {
        let next = s.cands.get(i + 1).map_or(limit, |c| c.0);
        next - s.cands[i].0 > TURN_GAP
    })?;
    let kept = &mut s.cands[..=keep];
    kept.sort_unstable_by_key(|c| c.1);
    let mut out = Best::NONE;
    for &(t, cell) in kept.iter() {
        out.offer(0.0, cell, || t);
    }
    Some(out)
}
