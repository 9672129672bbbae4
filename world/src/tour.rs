//! A closed tour through every cell of a grid: the path the cyclic
//! strategy flies (Chevaleyre 2004: UAVs evenly spaced on one closed walk
//! through every node), and the length its bound is made of.
//!
//! **Shape.** Boustrophedon with a return lane: the first row left to
//! right, the other rows snaking back and forth over every column but the
//! first, and the first column as the lane back to the start. Every step
//! goes to a 4-neighbour, one cell side long, so at one cell per tick a
//! UAV is on a cell centre at every tick.
//!
//! - An even number of cells (one side even): a Hamiltonian cycle, `N`
//!   steps (rows snake if the row count is even, else columns do).
//! - Both sides odd: no closed walk of `N` unit steps exists (the grid is
//!   bipartite with one colour in excess), so the shortest closed walk of
//!   unit steps takes `N + 1`: the last two rows are covered by a vertical
//!   zigzag that ends in the top-left corner, and the return lane passes
//!   the cell below that corner a second time.
//! - One row or one column: there and back, `2(N − 1)` steps (one cell:
//!   a tour of one step that stays put).
//!
//! A tour with one diagonal step instead of the extra cell would be
//! shorter in length (`N − 1 + √2`) but puts UAVs between centres at tick
//! boundaries; at one cell per tick the worst age, a whole number of
//! ticks, comes out the same.

use crate::geometry::Point;
use crate::grid::{CellId, Grid};

/// A closed tour: `cells[k]` is visited at step `k`, and the step after
/// the last goes back to `cells[0]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tour {
    pub grid: Grid,
    pub cells: Vec<CellId>,
}

impl Tour {
    /// The boustrophedon tour of `grid` (see the module text).
    pub fn boustrophedon(grid: &Grid) -> Self {
        let (nx, ny) = (grid.nx, grid.ny);
        let xy = |v: Vec<(u32, u32)>| v.into_iter().map(|(x, y)| grid.id(x, y)).collect();
        let cells = if nx == 1 || ny == 1 {
            let n = grid.len() as u32;
            let line: Vec<u32> = (0..n).chain((1..n.saturating_sub(1)).rev()).collect();
            line.into_iter().collect()
        } else if ny % 2 == 0 {
            xy(snake(nx, ny))
        } else if nx % 2 == 0 {
            xy(snake(ny, nx).into_iter().map(|(a, b)| (b, a)).collect())
        } else {
            xy(odd(nx, ny))
        };
        Self { grid: *grid, cells }
    }

    /// Steps in one lap (each one cell side long).
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The point at arc position `s` steps along the tour (taken modulo
    /// the length): between the centres of `cells[⌊s⌋]` and the next.
    pub fn point(&self, s: f64) -> Point {
        let l = self.len() as f64;
        let s = s.rem_euclid(l);
        let k = (s.floor() as usize).min(self.len() - 1);
        let f = s - k as f64;
        let a = self.grid.centre(self.cells[k]);
        if f == 0.0 {
            return a;
        }
        let b = self.grid.centre(self.cells[(k + 1) % self.len()]);
        Point::new(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y))
    }
}

/// Steps of [`Tour::boustrophedon`] on `grid`, without building it.
pub fn steps(grid: &Grid) -> usize {
    let n = grid.len();
    match (grid.nx, grid.ny) {
        (1, 1) => 1,
        (1, _) | (_, 1) => 2 * (n - 1),
        _ => n + n % 2,
    }
}

/// `na × nb` cells with `nb` even, in `(a, b)` coordinates: row 0 left to
/// right, rows `1..nb` snaking over columns `1..na`, column 0 back down.
fn snake(na: u32, nb: u32) -> Vec<(u32, u32)> {
    let mut v: Vec<(u32, u32)> = (0..na).map(|a| (a, 0)).collect();
    for b in 1..nb {
        if b % 2 == 1 {
            v.extend((1..na).rev().map(|a| (a, b)));
        } else {
            v.extend((1..na).map(|a| (a, b)));
        }
    }
    v.extend((1..nb).rev().map(|b| (0, b)));
    v
}

/// `na × nb` cells, both odd and at least 3: row 0, rows `1..nb−2`
/// snaking over columns `1..na`, the last two rows by a vertical zigzag
/// from the right ending in the top-left corner, then column 0 back down
/// (passing `(0, nb − 2)` a second time): `na·nb + 1` steps.
fn odd(na: u32, nb: u32) -> Vec<(u32, u32)> {
    let mut v: Vec<(u32, u32)> = (0..na).map(|a| (a, 0)).collect();
    for b in 1..nb - 2 {
        if b % 2 == 1 {
            v.extend((1..na).rev().map(|a| (a, b)));
        } else {
            v.extend((1..na).map(|a| (a, b)));
        }
    }
    for (j, a) in (0..na).rev().enumerate() {
        if j % 2 == 0 {
            v.extend([(a, nb - 2), (a, nb - 1)]);
        } else {
            v.extend([(a, nb - 1), (a, nb - 2)]);
        }
    }
    v.extend((1..nb - 1).rev().map(|b| (0, b)));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_tour(nx: u32, ny: u32) -> usize {
        let g = Grid::new(nx, ny, 0.5);
        let t = Tour::boustrophedon(&g);
        let l = t.len();
        let mut seen = vec![false; g.len()];
        for k in 0..l {
            let (a, b) = (t.cells[k], t.cells[(k + 1) % l]);
            seen[a as usize] = true;
            let ((ax, ay), (bx, by)) = (g.coords(a), g.coords(b));
            let step = ax.abs_diff(bx) + ay.abs_diff(by);
            assert!(
                step == 1 || l == 1,
                "{nx}x{ny}: step {k} from {:?} to {:?}",
                (ax, ay),
                (bx, by)
            );
        }
        assert!(seen.iter().all(|&s| s), "{nx}x{ny}: a cell is missed");
        l
    }

    /// Every step to a 4-neighbour, every cell on it, and the length the
    /// parity argument allows: `N` for even `N`, `N + 1` for odd, there
    /// and back on a line.
    #[test]
    fn tour_is_closed_covers_every_cell_at_the_shortest_length() {
        for nx in 1..=8 {
            for ny in 1..=8 {
                let n = (nx * ny) as usize;
                let want = match (nx, ny) {
                    (1, 1) => 1,
                    (1, _) | (_, 1) => 2 * (n - 1),
                    _ if n.is_multiple_of(2) => n,
                    _ => n + 1,
                };
                assert_eq!(check_tour(nx, ny), want, "{nx}x{ny}");
                assert_eq!(steps(&Grid::new(nx, ny, 0.5)), want, "{nx}x{ny}");
            }
        }
        assert_eq!(check_tour(25, 25), 626);
    }

    #[test]
    fn points_interpolate_between_centres_and_wrap() {
        let g = Grid::new(2, 2, 1.0);
        let t = Tour::boustrophedon(&g);
        assert_eq!(t.point(0.0), g.centre(t.cells[0]));
        assert_eq!(t.point(4.0), g.centre(t.cells[0]));
        let p = t.point(0.25);
        let (a, b) = (g.centre(t.cells[0]), g.centre(t.cells[1]));
        assert!((p.dist(a) - 0.25).abs() < 1e-12 && (p.dist(b) - 0.75).abs() < 1e-12);
        assert!(t.point(-1.0).dist(g.centre(t.cells[3])) < 1e-12);
    }
}
