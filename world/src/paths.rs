//! UAV paths as the world records them: each UAV's end-of-tick positions,
//! only the last few when that is all a picture draws.
//!
//! Why a tail: a path picture shows the last stretch of a run, yet a run
//! that kept every position grew by 16 bytes a UAV a tick for its whole
//! length (30 UAVs over 100 000 ticks: 48 MB in the world, then copied
//! to the coordinator), which is memory that follows a run's length, not
//! its state. A tail of `keep` positions holds at most `2 keep` points a
//! UAV (it is trimmed in one move when it reaches that, so pushing stays
//! amortised O(1)), and [`Paths::tails`] hands out exactly the last
//! `keep`. Indices stay absolute: position `i` is the end of tick `i`
//! (index 0 the start), whatever was dropped before it.

use crate::geometry::Point;
use serde::{Deserialize, Serialize};

/// The last positions of one UAV's path: `points[j]` is absolute
/// position `first + j`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PathTail {
    /// Absolute index of `points[0]`: how many positions were dropped.
    pub first: usize,
    pub points: Vec<Point>,
}

impl PathTail {
    /// Positions recorded in all, kept or dropped: one more than the
    /// ticks the UAV flew (a UAV that failed stops recording).
    pub fn end(&self) -> usize {
        self.first + self.points.len()
    }

    /// Absolute position `i`, if it is kept.
    pub fn at(&self, i: usize) -> Option<Point> {
        i.checked_sub(self.first)
            .and_then(|j| self.points.get(j))
            .copied()
    }

    /// The kept positions from absolute index `from` on (empty when
    /// `from` is at or past the end, all kept ones when before them).
    pub fn from(&self, from: usize) -> &[Point] {
        let j = from.saturating_sub(self.first).min(self.points.len());
        &self.points[j..]
    }

    /// The last position (a path always has its start).
    pub fn last(&self) -> Option<Point> {
        self.points.last().copied()
    }
}

/// Every UAV's path tail while a world runs.
#[derive(Clone, Debug)]
pub struct Paths {
    keep: usize,
    tails: Vec<PathTail>,
}

impl Paths {
    /// Starts recording from `starts`, keeping at least the last `keep`
    /// positions of each UAV (`usize::MAX`: all of them; at least 1).
    pub fn new(starts: impl IntoIterator<Item = Point>, keep: usize) -> Self {
        Self {
            keep: keep.max(1),
            tails: starts
                .into_iter()
                .map(|p| PathTail {
                    first: 0,
                    points: vec![p],
                })
                .collect(),
        }
    }

    /// Records `p`. A tail grows to `2 keep` points and is then cut back
    /// to the last `keep`, so a push costs O(1) amortized and a tail holds
    /// at most `2 keep` points.
    pub fn push(&mut self, uav: usize, p: Point) {
        let t = &mut self.tails[uav];
        t.points.push(p);
        if t.points.len() >= self.keep.saturating_mul(2) {
            let cut = t.points.len() - self.keep;
            t.points.drain(..cut);
            t.first += cut;
        }
    }

    /// Each UAV's last `keep` positions (fewer when it has fewer).
    pub fn tails(&self) -> Vec<PathTail> {
        self.tails
            .iter()
            .map(|t| {
                let cut = t.points.len().saturating_sub(self.keep);
                PathTail {
                    first: t.first + cut,
                    points: t.points[cut..].to_vec(),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(i: usize) -> Point {
        Point::new(i as f64, 0.0)
    }

    /// The cut goes back to `keep` points, not a few fewer: otherwise the
    /// tail stays near `2 keep` and every push drains again (O(keep) each).
    #[test]
    fn a_full_tail_is_cut_back_to_keep_points() {
        for keep in [3, 10, 64] {
            let paths = record(2 * keep, keep);
            assert_eq!(paths.tails[0].points.len(), keep, "keep {keep}");
            assert_eq!(paths.tails[0].first, keep, "keep {keep}");
        }
    }

    fn record(n: usize, keep: usize) -> Paths {
        let mut paths = Paths::new([p(0)], keep);
        for i in 1..n {
            paths.push(0, p(i));
        }
        paths
    }

    #[test]
    fn a_tail_is_the_last_keep_positions_at_their_absolute_indices() {
        for n in [1, 2, 9, 10, 11, 19, 20, 21, 57] {
            let t = &record(n, 10).tails()[0];
            assert_eq!(t.end(), n);
            let want: Vec<Point> = (n.saturating_sub(10)..n).map(p).collect();
            assert_eq!(t.points, want, "n = {n}");
            assert_eq!(t.at(n - 1), Some(p(n - 1)));
            assert_eq!(t.at(n), None);
            if n > 10 {
                assert_eq!(t.at(n - 11), None, "dropped");
                assert_eq!(t.from(0), &want[..]);
            }
            assert_eq!(t.from(n - 1), &[p(n - 1)]);
            assert!(t.from(n).is_empty());
            assert_eq!(t.last(), Some(p(n - 1)));
        }
    }

    #[test]
    fn memory_stays_within_twice_keep_however_long_the_run() {
        let paths = record(100_000, 50);
        assert!(
            paths.tails[0].points.len() < 100,
            "{}",
            paths.tails[0].points.len()
        );
        assert_eq!(paths.tails()[0].first, 100_000 - 50);
    }

    #[test]
    fn keeping_everything_keeps_everything() {
        let t = &record(1000, usize::MAX).tails()[0];
        assert_eq!((t.first, t.points.len()), (0, 1000));
    }
}
