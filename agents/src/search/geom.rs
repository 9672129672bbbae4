//! Bounds over a box of cells, each valid for every cell centre in it as
//! the plain scan computes things: distances never under- or
//! over-estimated (a relative slack of [`SLACK`] absorbs the rounding of
//! `hypot` against the box's own arithmetic), heading changes never
//! over-estimated.

use crate::distance::span::{SLACK, Span};
use surveil_world::{Grid, Pose};

/// Cells `[x0, x1) × [y0, y1)` of the grid (never empty when searched).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellBox {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl CellBox {
    pub fn of_grid(grid: &Grid) -> Self {
        Self {
            x0: 0,
            y0: 0,
            x1: grid.nx,
            y1: grid.ny,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    pub fn contains(&self, x: u32, y: u32) -> bool {
        (self.x0..self.x1).contains(&x) && (self.y0..self.y1).contains(&y)
    }

    /// The part of `self` inside `other`.
    pub fn clip(&self, other: &CellBox) -> CellBox {
        CellBox {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        }
    }

    /// The extreme cell centres: the box the centres span.
    pub fn centres(&self, grid: &Grid) -> Span {
        Span {
            lo: grid.centre_of(self.x0, self.y0),
            hi: grid.centre_of(self.x1 - 1, self.y1 - 1),
        }
    }
}

/// A lower bound on [`crate::decide::heading_change`] from `pose` to any
/// point of the box. 0 when the line of the heading meets the box (or
/// nearly does); otherwise the box lies strictly on one side of that line,
/// the bearings of its points form an interval ending at two corners, and
/// the least change is the least over the corners.
pub fn min_turn(pose: &Pose, span: &Span) -> f64 {
    let (s, c) = pose.heading.sin_cos();
    let p = pose.pos;
    let corners = span.corners();
    let scale = corners
        .iter()
        .map(|q| (q.x - p.x).abs() + (q.y - p.y).abs())
        .fold(0.0, f64::max);
    let tiny = 1e-9 * scale.max(1e-300);
    let cross: Vec<f64> = corners
        .iter()
        .map(|q| c * (q.y - p.y) - s * (q.x - p.x))
        .collect();
    let all_left = cross.iter().all(|&x| x > tiny);
    let all_right = cross.iter().all(|&x| x < -tiny);
    if !(all_left || all_right) {
        return 0.0;
    }
    let least = corners
        .iter()
        .map(|&q| crate::decide::heading_change(pose, q))
        .fold(f64::INFINITY, f64::min);
    (least - 1e-9).max(0.0)
}

/// Upper bounds, for the cells `x0..` of row `y` with ages `ages`, on
/// `max(age + w0·d + extra, 0)` where `d` is the distance `m` gives from
/// `pose` to the cell's centre: the nearest distance (`w0 ≤ 0`) or the
/// farthest (`w0 > 0`) the straight line allows. `extra` is added term
/// by term as given (the target policy has none; MRP adds its peer-term
/// bound and the slack of that bound), so each caller's rounding is its
/// own. Rounding is monotone, so bounding each term bounds the sum; the
/// slack covers `sqrt` against the scan's `hypot`.
#[allow(clippy::too_many_arguments)]
pub fn own_row_bounds<M: crate::distance::Metric>(
    grid: &Grid,
    pose: &Pose,
    w0: f64,
    m: M,
    extra: [f64; 2],
    y: u32,
    x0: u32,
    ages: &[f64],
    out: &mut [f64],
) {
    let (c, p) = (grid.cell, pose.pos);
    let dy = (y as f64 + 0.5) * c - p.y;
    let [e1, e2] = extra;
    if w0 <= 0.0 {
        for (k, (o, &a)) in out.iter_mut().zip(ages).enumerate() {
            let dx = ((x0 + k as u32) as f64 + 0.5) * c - p.x;
            let d = (dx * dx + dy * dy).sqrt() * (1.0 - SLACK);
            *o = (a + w0 * m.lower(d) + e1 + e2).max(0.0);
        }
    } else {
        for (k, (o, &a)) in out.iter_mut().zip(ages).enumerate() {
            let dx = ((x0 + k as u32) as f64 + 0.5) * c - p.x;
            let d = (dx * dx + dy * dy).sqrt() * (1.0 + SLACK);
            *o = (a + w0 * m.upper(d) + e1 + e2).max(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decide::heading_change;
    use proptest::prelude::*;
    use surveil_world::Point;

    proptest! {
        /// Every bound holds for every cell centre of random boxes seen
        /// from random poses (inside, beside and far from the box).
        #[test]
        fn bounds_hold_for_every_centre(
            nx in 1u32..30, ny in 1u32..30, x0 in 0u32..30, y0 in 0u32..30,
            w in 1u32..12, h in 1u32..12,
            px in -5.0..35.0f64, py in -5.0..35.0f64, hd in -4.0..4.0f64,
        ) {
            let g = Grid::new(nx, ny, 1.0);
            let b = CellBox { x0: x0 % nx, y0: y0 % ny, x1: (x0 % nx + w).min(nx), y1: (y0 % ny + h).min(ny) };
            let span = b.centres(&g);
            let pose = Pose { pos: Point::new(px, py), heading: hd };
            let turn = min_turn(&pose, &span);
            for iy in b.y0..b.y1 {
                for ix in b.x0..b.x1 {
                    let c = g.centre_of(ix, iy);
                    let d = pose.pos.dist(c);
                    prop_assert!(span.min_dist(pose.pos) <= d);
                    prop_assert!(span.max_dist(pose.pos) >= d);
                    prop_assert!(turn <= heading_change(&pose, c), "{turn} > {}", heading_change(&pose, c));
                }
            }
        }
    }

    #[test]
    fn a_box_straight_ahead_needs_no_turn_and_one_beside_does() {
        let g = Grid::new(20, 20, 1.0);
        let pose = Pose {
            pos: Point::new(0.5, 10.5),
            heading: 0.0,
        };
        let ahead = CellBox {
            x0: 10,
            y0: 8,
            x1: 14,
            y1: 12,
        };
        assert_eq!(min_turn(&pose, &ahead.centres(&g)), 0.0);
        let above = CellBox {
            x0: 0,
            y0: 15,
            x1: 4,
            y1: 19,
        };
        let t = min_turn(&pose, &above.centres(&g));
        assert!(t > 0.8 && t < std::f64::consts::FRAC_PI_2, "{t}");
    }
}
