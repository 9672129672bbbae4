//! How a UAV covers its own rectangle.
//!
//! The paper's SD searches each partition with the single-UAV policy
//! (`Inside::Target`, the default): the target-based choice restricted to
//! the rectangle's cells. Under the dwell rule that policy flies at about
//! 1.1 × its rectangle's cells, the cost of its diagonal jumps.
//!
//! `Inside::Tour` (beyond the paper) flies the closed boustrophedon tour
//! of the rectangle instead ([`surveil_world::tour`]): a lap of `w·h`
//! steps (`w·h + 1` with both sides odd, `2(n − 1)` for a single row),
//! one cell centre after the other, so each of its cells is seen once a
//! lap. The UAV enters at the tour cell nearest to it (lowest tour index
//! on ties) and goes on from there; a new rectangle (after a re-plan)
//! starts a new tour. The partition estimate is the same (it already
//! rates a rectangle by its tour), so only the in-rectangle flight
//! changes, and with it nothing that the agents must agree on.

use crate::partition::Rect;
use serde::{Deserialize, Serialize};
use surveil_world::tour::Tour;
use surveil_world::{CellId, Grid, Point, Pose};

/// How a UAV covers its own rectangle (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Inside {
    /// The target-based policy restricted to the rectangle (paper §3).
    #[default]
    Target,
    /// The closed boustrophedon tour of the rectangle.
    Tour,
}

impl Inside {
    pub fn is_target(&self) -> bool {
        *self == Inside::Target
    }
}

/// A UAV flying the tour of one rectangle.
#[derive(Clone, Debug)]
pub struct TourFollower {
    rect: Rect,
    /// The tour's cells, as cells of the whole grid.
    cells: Vec<CellId>,
    /// The tour index of the cell flown to.
    next: Option<usize>,
}

impl TourFollower {
    /// The tour of `rect`, a rectangle of `grid`.
    pub fn new(grid: &Grid, rect: Rect) -> Self {
        let sub = Grid {
            nx: rect.w,
            ny: rect.h,
            ..*grid
        };
        let tour = Tour::boustrophedon(&sub);
        let cells = tour
            .cells
            .iter()
            .map(|&c| {
                let (x, y) = sub.coords(c);
                grid.id(rect.x0 + x, rect.y0 + y)
            })
            .collect();
        Self {
            rect,
            cells,
            next: None,
        }
    }

    /// The tour of `rect` entered by a UAV taking it over from its owner
    /// in a hand-over, at `pose` on the owner's track, laid out in the
    /// direction the owner flew it and entered at the visit it was
    /// making: the tour cell nearest to `pose`, the direction (the tour's
    /// or its reverse, which a re-plan's first pass may have chosen,
    /// [`super::sweep`]) whose step into that cell points more nearly
    /// along `pose`'s heading, and where a cell is twice in the tour
    /// (both sides odd) the visit entered along the heading. The lowest
    /// index, or the wrong direction, would send the new owner back along
    /// a stretch the old one had just flown, and the cells after it would
    /// wait that much longer.
    pub fn entering(grid: &Grid, rect: Rect, pose: Pose) -> Self {
        let mut t = Self::new(grid, rect);
        let (k, forward) = along(grid, &t.cells, pose);
        let mut back = t.cells.clone();
        back.reverse();
        let (j, backward) = along(grid, &back, pose);
        t.next = Some(k);
        if backward > forward {
            t.cells = back;
            t.next = Some(j);
        }
        t
    }

    /// The tour index of the visit this follower makes next, once set.
    pub fn next(&self) -> Option<usize> {
        self.next
    }

    /// The tour as the world's [`Tour`] type, for the arc arithmetic of
    /// an intercept.
    pub fn as_tour(&self, grid: &Grid) -> Tour {
        Tour {
            grid: *grid,
            cells: self.cells.clone(),
        }
    }

    /// The tour of `rect` laid out as `cells` (a rotation of its tour in
    /// either direction, [`super::sweep::order`]), entered at the first.
    pub fn with_order(rect: Rect, cells: Vec<CellId>) -> Self {
        Self {
            rect,
            cells,
            next: Some(0),
        }
    }

    pub fn rect(&self) -> Rect {
        self.rect
    }

    /// The tour's cells in order.
    pub fn cells(&self) -> &[CellId] {
        &self.cells
    }

    /// The point to fly to from `pos`: the current tour cell's centre
    /// until the UAV is on it (within a millionth of a cell), then the
    /// next one.
    pub fn waypoint(&mut self, grid: &Grid, pos: Point) -> Point {
        let k = *self
            .next
            .get_or_insert_with(|| nearest(grid, &self.cells, pos));
        let at = grid.centre(self.cells[k]);
        if at.dist(pos) <= 1e-6 * grid.cell {
            let k = (k + 1) % self.cells.len();
            self.next = Some(k);
            return grid.centre(self.cells[k]);
        }
        at
    }
}

/// The tour index of the cell whose centre is nearest to `pos` (the
/// lowest index on ties).
fn nearest(grid: &Grid, cells: &[CellId], pos: Point) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (k, &c) in cells.iter().enumerate() {
        let d = grid.centre(c).dist(pos);
        if d < best.0 {
            best = (d, k);
        }
    }
    best.1
}

/// The tour index of the cell nearest to `pose`'s position; among the
/// visits of that cell, the one entered most nearly along its heading;
/// with how well that step fits the heading (the cosine times a step).
fn along(grid: &Grid, cells: &[CellId], pose: Pose) -> (usize, f64) {
    let k = nearest(grid, cells, pose.pos);
    let n = cells.len();
    let dir = Point::new(pose.heading.cos(), pose.heading.sin());
    let fit = |j: usize| {
        let (a, b) = (grid.centre(cells[(j + n - 1) % n]), grid.centre(cells[j]));
        (b.x - a.x) * dir.x + (b.y - a.y) * dir.y
    };
    let mut best = (k, fit(k));
    for j in (0..n).filter(|&j| j != k && cells[j] == cells[k]) {
        if fit(j) > best.1 {
            best = (j, fit(j));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid::new(10, 8, 1.0)
    }

    #[test]
    fn the_tour_visits_every_cell_of_the_rectangle_and_no_other() {
        let g = grid();
        let r = Rect {
            x0: 3,
            y0: 2,
            w: 5,
            h: 3,
        };
        let t = TourFollower::new(&g, r);
        let mut seen: Vec<CellId> = t.cells().to_vec();
        seen.sort_unstable();
        seen.dedup();
        let mut want: Vec<CellId> = (2..5)
            .flat_map(|y| (3..8).map(move |x| (x, y)))
            .map(|(x, y)| g.id(x, y))
            .collect();
        want.sort_unstable();
        assert_eq!(seen, want);
        // 5 × 3, both odd: one extra step.
        assert_eq!(t.cells().len(), 16);
        for w in t.cells().windows(2) {
            assert_eq!(g.centre(w[0]).dist(g.centre(w[1])), 1.0, "unit steps");
        }
    }

    #[test]
    fn the_follower_enters_at_the_nearest_cell_and_steps_on_when_there() {
        let g = grid();
        let r = Rect {
            x0: 0,
            y0: 0,
            w: 4,
            h: 4,
        };
        let mut t = TourFollower::new(&g, r);
        let start = Point::new(3.4, 0.6);
        let first = t.waypoint(&g, start);
        assert_eq!(first, g.centre(g.id(3, 0)));
        // Not there yet: the same waypoint.
        assert_eq!(t.waypoint(&g, Point::new(3.45, 0.55)), first);
        // On it: the next tour cell, one step away.
        let next = t.waypoint(&g, first);
        assert_eq!(next.dist(first), 1.0);
        // A lap of waypoints from there passes every cell once.
        let mut pos = next;
        let mut visited = vec![g.cell_at(first), g.cell_at(next)];
        for _ in 0..14 {
            pos = t.waypoint(&g, pos);
            visited.push(g.cell_at(pos));
        }
        visited.sort_unstable();
        visited.dedup();
        assert_eq!(visited.len(), 16);
    }

    #[test]
    fn a_uav_taking_over_goes_on_at_the_visit_its_heading_says() {
        // 5 × 3, both odd: one cell is twice in the tour.
        let g = grid();
        let r = Rect {
            x0: 0,
            y0: 0,
            w: 5,
            h: 3,
        };
        let t = TourFollower::new(&g, r);
        let cells = t.cells().to_vec();
        let n = cells.len();
        let (a, b) = (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .find(|&(a, b)| cells[a] == cells[b])
            .expect("a cell visited twice");
        let heading = |k: usize| {
            let (p, q) = (g.centre(cells[(k + n - 1) % n]), g.centre(cells[k]));
            (q.y - p.y).atan2(q.x - p.x)
        };
        for k in [a, b] {
            let pose = Pose {
                pos: g.centre(cells[k]),
                heading: heading(k),
            };
            let want = g.centre(cells[(k + 1) % n]);
            let e = TourFollower::entering(&g, r, pose);
            assert_eq!(e.next(), Some(k), "visit {k} of {a}, {b}");
            assert_eq!(e.cells(), t.cells(), "the tour's own direction");
            let mut e = TourFollower::entering(&g, r, pose);
            assert_eq!(e.waypoint(&g, pose.pos), want, "entering at visit {k}");
        }
        // Elsewhere the heading does not matter: the one visit.
        let k = (0..n).find(|&k| cells[k] != cells[a]).unwrap();
        let pose = Pose {
            pos: g.centre(cells[k]),
            heading: 0.0,
        };
        assert_eq!(TourFollower::entering(&g, r, pose).next(), Some(k));
    }
}
