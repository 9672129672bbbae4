//! An axis-aligned box of the plane and the straight-line distances to
//! it that bound every point inside, which the distance models' bounds
//! over a block of cells ([`super::Metric::upper_over`]) and the searches
//! share.

use surveil_world::Point;

/// Relative slack on distance bounds: `hypot` and `sqrt(dx² + dy²)` agree
/// to a few ulps (≈ 1e-16); 1e-12 is far beyond that and far below the
/// tie tolerance (1e-9), so it costs no pruning.
pub const SLACK: f64 = 1e-12;

/// `√(dx² + dy²)` within a few ulps of `hypot` (far inside [`SLACK`]) at
/// a fraction of its cost; `hypot` itself where the squares would lose
/// precision to underflow (lengths below about 1e-150).
#[inline]
fn norm(dx: f64, dy: f64) -> f64 {
    let s = dx * dx + dy * dy;
    if s >= 1e-300 { s.sqrt() } else { dx.hypot(dy) }
}

/// An axis-aligned box of the plane, `lo ≤ hi` on both axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    pub lo: Point,
    pub hi: Point,
}

impl Span {
    /// Least straight-line distance from `p` to the box, never above any
    /// `p.dist(c)` for `c` inside it.
    pub fn min_dist(&self, p: Point) -> f64 {
        let dx = (self.lo.x - p.x).max(0.0).max(p.x - self.hi.x);
        let dy = (self.lo.y - p.y).max(0.0).max(p.y - self.hi.y);
        norm(dx, dy) * (1.0 - SLACK)
    }

    /// Greatest straight-line distance from `p` to the box, never below
    /// any `p.dist(c)` for `c` inside it.
    pub fn max_dist(&self, p: Point) -> f64 {
        let dx = (p.x - self.lo.x).abs().max((self.hi.x - p.x).abs());
        let dy = (p.y - self.lo.y).abs().max((self.hi.y - p.y).abs());
        norm(dx, dy) * (1.0 + SLACK)
    }

    pub fn corners(&self) -> [Point; 4] {
        [
            self.lo,
            Point::new(self.hi.x, self.lo.y),
            self.hi,
            Point::new(self.lo.x, self.hi.y),
        ]
    }
}
