//! Recursive rectangular partitioning of the grid (paper §3, "Re-parameterization
//! of Space for SD"): `m` UAVs need `m` rectangles, obtained by `m − 1`
//! horizontal or vertical cuts applied recursively. A rectangle holding `k`
//! UAVs is cut in two; the lower/left part gets `⌈k/2⌉` UAVs (footnote 15:
//! the extra one when `k` is odd), the upper/right part `⌊k/2⌋`, and each
//! part is cut again until every part holds one UAV.
//!
//! **Genes.** One real gene per cut, in `[0, 2)`, used in pre-order (the
//! cut of a rectangle, then all cuts of its lower/left part, then those of
//! its upper/right part). The integer part is the orientation: `0` a
//! vertical line (left | right), `1` a horizontal line (lower / upper).
//! The fractional part is the line's position relative to the rectangle
//! being cut, `0` at its left/bottom edge. Genes outside `[0, 2)` are
//! clamped into it.
//!
//! **Snapping.** Lines lie on cell boundaries: a rectangle `L` cells long
//! across the line is cut after `round(f·L)` cells. The cut is then
//! clamped so each part has at least as many cells as UAVs (`⌈k_lo/S⌉ ≤ c
//! ≤ L − ⌈k_hi/S⌉`, `S` the side along the line), and moved to the
//! nearest position (the lower one on a tie) whose two parts can each
//! still be cut into non-empty rectangles for their UAVs
//! ([`Feasibility`]). Enough cells is not enough: whole rows and
//! columns lose cells to rounding, so a 3 × 3 part cannot give 8 UAVs a
//! cell each by halving cuts, and without that look-ahead the optimizer's
//! cuts made such parts on grids with room to spare (3 × 39 cells with 15
//! UAVs). If no cut in the chosen orientation works, the other is tried.
//! If neither can, the rectangle itself is infeasible (only when the
//! whole grid is: too few cells, or too few in whole rows and columns,
//! e.g. 3 × 3 with 8 UAVs): it is cut along its longer side with both
//! parts non-empty when possible, and a part that runs out of cells
//! yields *empty* rectangles (`w = 0` or `h = 0`). Every cell is still
//! covered exactly once and there are always exactly `m` rectangles; a
//! UAV given an empty one has nothing of its own to watch (the space
//! decomposition lets it patrol the whole area).

use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use surveil_world::{CellId, Grid, Point};

/// A rectangle of whole cells: columns `x0 .. x0 + w`, rows `y0 .. y0 + h`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Rect {
    pub x0: u32,
    pub y0: u32,
    pub w: u32,
    pub h: u32,
}

impl Rect {
    /// The whole grid.
    pub fn of_grid(grid: &Grid) -> Self {
        Rect {
            x0: 0,
            y0: 0,
            w: grid.nx,
            h: grid.ny,
        }
    }

    pub fn len(&self) -> usize {
        self.w as usize * self.h as usize
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn contains(&self, ix: u32, iy: u32) -> bool {
        ix >= self.x0 && ix < self.x0 + self.w && iy >= self.y0 && iy < self.y0 + self.h
    }

    /// The cells inside, row by row from the bottom, in increasing id.
    pub fn cells(&self, grid: &Grid) -> impl Iterator<Item = CellId> + '_ {
        let g = *grid;
        (self.y0..self.y0 + self.h)
            .flat_map(move |iy| (self.x0..self.x0 + self.w).map(move |ix| g.id(ix, iy)))
    }

    /// The cell centre of this rectangle closest to `p` (`None` if empty).
    pub fn nearest_centre(&self, grid: &Grid, p: Point) -> Option<Point> {
        if self.is_empty() {
            return None;
        }
        let axis = |v: f64, lo: u32, n: u32| {
            let i = (v / grid.cell - 0.5).round();
            i.clamp(lo as f64, (lo + n - 1) as f64) as u32
        };
        Some(grid.centre_of(axis(p.x, self.x0, self.w), axis(p.y, self.y0, self.h)))
    }
}

/// Genes needed for `m` parts.
pub fn gene_count(m: usize) -> usize {
    m.saturating_sub(1)
}

/// Decodes `m − 1` genes into exactly `m` rectangles covering every cell
/// of `grid` once, in pre-order (lower/left parts first).
pub fn decode(grid: &Grid, genes: &[f64], m: usize) -> Vec<Rect> {
    assert!(m >= 1, "a partition needs at least one part");
    assert_eq!(genes.len(), gene_count(m), "need m - 1 genes");
    let mut out = Vec::with_capacity(m);
    let mut next = 0;
    let mut feasible = Feasibility::default();
    split(
        Rect::of_grid(grid),
        m,
        genes,
        &mut next,
        &mut feasible,
        &mut out,
    );
    debug_assert_eq!(out.len(), m);
    out
}

/// The genes of a balanced partition: every cut along the longer side,
/// at the fraction of the area its UAV count deserves. A good individual
/// to seed the optimizer with.
pub fn balanced_genes(grid: &Grid, m: usize) -> Vec<f64> {
    let mut genes = vec![];
    balanced(Rect::of_grid(grid), m, &mut genes);
    genes
}

fn balanced(r: Rect, k: usize, genes: &mut Vec<f64>) {
    if k <= 1 {
        return;
    }
    let (lo, hi) = halves(k);
    let vertical = r.w >= r.h;
    let orient = if vertical { 0.0 } else { 1.0 };
    genes.push(orient + lo as f64 / k as f64);
    let (a, b) = cut(r, k, genes[genes.len() - 1], &mut Feasibility::default());
    balanced(a, lo, genes);
    balanced(b, hi, genes);
}

/// UAVs of the lower/left and the upper/right part.
fn halves(k: usize) -> (usize, usize) {
    (k.div_ceil(2), k / 2)
}

fn split(
    r: Rect,
    k: usize,
    genes: &[f64],
    next: &mut usize,
    feasible: &mut Feasibility,
    out: &mut Vec<Rect>,
) {
    if k == 1 {
        out.push(r);
        return;
    }
    let gene = genes[*next];
    *next += 1;
    let (lo, hi) = halves(k);
    let (a, b) = cut(r, k, gene, feasible);
    split(a, lo, genes, next, feasible, out);
    split(b, hi, genes, next, feasible, out);
}

/// Rectangles past this many memoized shapes are taken as feasible (the
/// old rule: enough cells), so that a huge swarm on a huge grid cannot
/// make decoding slow; the count is deterministic, so the answer is too.
/// 20 000 shapes are far more than any feasible case short of that needs
/// (grids where `k ≤` the longer side answer at once).
const FEASIBILITY_BUDGET: usize = 20_000;

/// Whether a `w × h` rectangle can be cut by the halving rule into `k`
/// non-empty rectangles, memoized per shape for one decode.
#[derive(Default)]
pub struct Feasibility {
    memo: HashMap<(u32, u32, usize), bool>,
}

impl Feasibility {
    /// Exact (within [`FEASIBILITY_BUDGET`]): fewer cells than UAVs never
    /// fit; `k` no more than the longer side always does (cut strips along
    /// it: each part keeps at least as many rows or columns as UAVs);
    /// otherwise some cut must leave both parts feasible.
    pub fn check(&mut self, w: u32, h: u32, k: usize) -> bool {
        if (w as u64 * h as u64) < k as u64 {
            return false;
        }
        if k <= w.max(h) as usize {
            return true;
        }
        let key = (w.min(h), w.max(h), k);
        if let Some(&f) = self.memo.get(&key) {
            return f;
        }
        if self.memo.len() >= FEASIBILITY_BUDGET {
            return true;
        }
        let (lo, hi) = halves(k);
        let r = Rect { x0: 0, y0: 0, w, h };
        let f = [true, false].into_iter().any(|v| {
            let len = if v { w } else { h };
            (1..len).any(|c| self.parts_fit(parts(r, v, c), lo, hi))
        });
        self.memo.insert(key, f);
        f
    }

    fn parts_fit(&mut self, (a, b): (Rect, Rect), lo: usize, hi: usize) -> bool {
        self.check(a.w, a.h, lo) && self.check(b.w, b.h, hi)
    }
}

/// Cuts `r` (holding `k` UAVs) as `gene` says, applying the snapping
/// rules of the module docs.
fn cut(r: Rect, k: usize, gene: f64, feasible: &mut Feasibility) -> (Rect, Rect) {
    let g = if gene.is_finite() {
        gene.clamp(0.0, 2.0 - 1e-12)
    } else {
        0.0
    };
    let vertical = g < 1.0;
    let frac = g - g.floor();
    let (lo, hi) = halves(k);
    for v in [vertical, !vertical] {
        if let Some(c) = cut_index(r, v, frac, lo, hi, Some(&mut *feasible)) {
            return parts(r, v, c);
        }
    }
    // `r` itself is infeasible: enough cells per part, if either way can.
    for v in [vertical, !vertical] {
        if let Some(c) = cut_index(r, v, frac, lo, hi, None) {
            return parts(r, v, c);
        }
    }
    // Not enough cells for the counts either way: longer side, both parts
    // non-empty when the side allows it.
    let v = r.w >= r.h;
    let len = if v { r.w } else { r.h };
    let c = if len < 2 {
        len
    } else {
        ((frac * len as f64).round() as u32).clamp(1, len - 1)
    };
    parts(r, v, c)
}

/// The snapped, clamped cut position nearest the gene's whose parts are
/// both feasible (the lower one on a tie; with no `feasible`, the
/// clamped position itself), or `None` if no position in this
/// orientation has that.
fn cut_index(
    r: Rect,
    vertical: bool,
    frac: f64,
    lo: usize,
    hi: usize,
    feasible: Option<&mut Feasibility>,
) -> Option<u32> {
    let (len, side) = if vertical { (r.w, r.h) } else { (r.h, r.w) };
    if side == 0 || len < 2 {
        return None;
    }
    let min_c = (lo as u64).div_ceil(side as u64);
    let max_c = (len as u64).checked_sub((hi as u64).div_ceil(side as u64))?;
    if min_c > max_c {
        return None;
    }
    let c = ((frac * len as f64).round() as u64).clamp(min_c, max_c);
    let Some(f) = feasible else {
        return Some(c as u32);
    };
    let mut fits = |at: u64| {
        (min_c..=max_c).contains(&at) && f.parts_fit(parts(r, vertical, at as u32), lo, hi)
    };
    for d in 0..=(max_c - min_c) {
        if let Some(at) = c.checked_sub(d)
            && fits(at)
        {
            return Some(at as u32);
        }
        if d > 0 && fits(c + d) {
            return Some((c + d) as u32);
        }
    }
    None
}

fn parts(r: Rect, vertical: bool, c: u32) -> (Rect, Rect) {
    if vertical {
        (
            Rect { w: c, ..r },
            Rect {
                x0: r.x0 + c,
                w: r.w - c,
                ..r
            },
        )
    } else {
        (
            Rect { h: c, ..r },
            Rect {
                y0: r.y0 + c,
                h: r.h - c,
                ..r
            },
        )
    }
}

#[cfg(test)]
#[path = "partition_tests.rs"]
mod tests;
