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
//! ≤ L − ⌈k_hi/S⌉`, `S` the side along the line). If no cut in the chosen
//! orientation can do that, the other orientation is tried; if neither
//! can (only in tiny grids with nearly as many UAVs as cells), the
//! rectangle is cut along its longer side with both parts non-empty when
//! possible, and a part that runs out of cells yields *empty* rectangles
//! (`w = 0` or `h = 0`). Every cell is still covered exactly once and there
//! are always exactly `m` rectangles; a UAV given an empty one has nothing
//! of its own to watch (the space decomposition lets it patrol the whole
//! area).

use serde::{Deserialize, Serialize};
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
    split(Rect::of_grid(grid), m, genes, &mut next, &mut out);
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
    let (a, b) = cut(r, k, genes[genes.len() - 1]);
    balanced(a, lo, genes);
    balanced(b, hi, genes);
}

/// UAVs of the lower/left and the upper/right part.
fn halves(k: usize) -> (usize, usize) {
    (k.div_ceil(2), k / 2)
}

fn split(r: Rect, k: usize, genes: &[f64], next: &mut usize, out: &mut Vec<Rect>) {
    if k == 1 {
        out.push(r);
        return;
    }
    let gene = genes[*next];
    *next += 1;
    let (lo, hi) = halves(k);
    let (a, b) = cut(r, k, gene);
    split(a, lo, genes, next, out);
    split(b, hi, genes, next, out);
}

/// Cuts `r` (holding `k` UAVs) as `gene` says, applying the snapping
/// rules of the module docs.
fn cut(r: Rect, k: usize, gene: f64) -> (Rect, Rect) {
    let g = if gene.is_finite() {
        gene.clamp(0.0, 2.0 - 1e-12)
    } else {
        0.0
    };
    let vertical = g < 1.0;
    let frac = g - g.floor();
    let (lo, hi) = halves(k);
    for v in [vertical, !vertical] {
        if let Some(c) = cut_index(r, v, frac, lo, hi) {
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

/// The snapped, clamped cut position, or `None` if no position in this
/// orientation leaves each part as many cells as UAVs.
fn cut_index(r: Rect, vertical: bool, frac: f64, lo: usize, hi: usize) -> Option<u32> {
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
    Some(c as u32)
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
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// How many rectangles cover each cell.
    fn cover_counts(grid: &Grid, rects: &[Rect]) -> Vec<u32> {
        let mut n = vec![0u32; grid.len()];
        for r in rects {
            for c in r.cells(grid) {
                n[c as usize] += 1;
            }
        }
        n
    }

    proptest! {
        #[test]
        fn decoding_is_an_exact_cover_with_m_parts(
            nx in 1u32..12, ny in 1u32..12, m in 1usize..12,
            seed in proptest::collection::vec(-0.5f64..2.5, 11),
        ) {
            let grid = Grid::new(nx, ny, 1.0);
            let rects = decode(&grid, &seed[..gene_count(m)], m);
            prop_assert_eq!(rects.len(), m);
            prop_assert!(cover_counts(&grid, &rects).iter().all(|&k| k == 1));
            for r in &rects {
                prop_assert!(r.x0 + r.w <= nx && r.y0 + r.h <= ny);
            }
            // With room to spare, no part is ever empty.
            if grid.len() >= 4 * m {
                prop_assert!(rects.iter().all(|r| !r.is_empty()));
            }
        }

        #[test]
        fn balanced_genes_give_near_equal_areas(m in 1usize..=12) {
            let grid = Grid::new(25, 25, 0.04);
            let rects = decode(&grid, &balanced_genes(&grid, m), m);
            let ideal = grid.len() as f64 / m as f64;
            for r in &rects {
                // One row or column of slack per cut level.
                prop_assert!((r.len() as f64 - ideal).abs() <= 25.0 * 4.0, "{r:?}");
            }
        }
    }

    #[test]
    fn odd_count_gives_the_extra_uav_to_the_lower_left_part() {
        // 3 UAVs, first cut vertical at the middle: the left half holds two
        // parts (cut again), the right half one.
        let grid = Grid::new(10, 10, 1.0);
        let rects = decode(&grid, &[0.5, 1.5], 3);
        assert_eq!(
            rects[0],
            Rect {
                x0: 0,
                y0: 0,
                w: 5,
                h: 5
            }
        );
        assert_eq!(
            rects[1],
            Rect {
                x0: 0,
                y0: 5,
                w: 5,
                h: 5
            }
        );
        assert_eq!(
            rects[2],
            Rect {
                x0: 5,
                y0: 0,
                w: 5,
                h: 10
            }
        );
    }

    #[test]
    fn cut_is_clamped_so_each_part_has_a_cell_per_uav() {
        // A line at the very edge would leave the right part empty.
        let grid = Grid::new(4, 1, 1.0);
        let rects = decode(&grid, &[0.99, 0.0, 0.0], 4);
        assert!(rects.iter().all(|r| r.len() == 1), "{rects:?}");
        // Orientation 1 is impossible in one row, so the cut turns vertical.
        let rects = decode(&grid, &[1.5], 2);
        assert_eq!(rects[0].w + rects[1].w, 4);
        assert!(rects.iter().all(|r| r.h == 1));
    }

    #[test]
    fn too_many_uavs_yield_empty_parts_but_an_exact_cover() {
        let grid = Grid::new(1, 1, 1.0);
        let rects = decode(&grid, &[0.5, 0.5], 3);
        assert_eq!(rects.len(), 3);
        assert_eq!(rects.iter().filter(|r| !r.is_empty()).count(), 1);
        assert_eq!(cover_counts(&grid, &rects), vec![1]);
    }

    #[test]
    fn nearest_centre_is_inside_and_closest() {
        let grid = Grid::new(10, 10, 1.0);
        let r = Rect {
            x0: 2,
            y0: 3,
            w: 3,
            h: 2,
        };
        assert_eq!(
            r.nearest_centre(&grid, Point::new(0.0, 0.0)),
            Some(grid.centre_of(2, 3))
        );
        assert_eq!(
            r.nearest_centre(&grid, Point::new(3.4, 4.2)),
            Some(grid.centre_of(3, 4))
        );
    }
}
