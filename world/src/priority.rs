//! Priority maps: cells that matter more than others (a road, a
//! perimeter). A scenario's `[priorities]` lists rectangles of the area,
//! each with a weight; a cell whose centre lies in one or more of them
//! takes the largest of their weights, every other cell weight 1. A cell
//! of weight `w` and age `a` has the **weighted age** `w·a`: `weight = 4`
//! means that cell's age counts four times. The objective of a run with
//! priorities is the maximum weighted age, reported beside the plain
//! maximum age ([`crate::metrics`]).
//!
//! Only rectangles are supported (polygons are not built yet). The spec
//! holds the rectangles, not a per-cell map, so that a run's setup stays
//! small; the world and every agent build the per-cell weights from it
//! ([`PrioritySpec::weights`]).

use crate::age_map::{AgeMap, Tick};
use crate::check::{Checked, FieldError, in_range, num};
use crate::grid::Grid;
use serde::{Deserialize, Serialize};

/// Largest weight: far beyond any useful priority, small enough that a
/// weighted age of a long run stays exact in an `f64`.
pub const MAX_PRIORITY: f64 = 1e6;

/// One weighted rectangle, `[x0, y0, x1, y1]` in the area's length units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorityArea {
    /// Lower-left and upper-right corners: `[x0, y0, x1, y1]`. A list
    /// rather than a tuple, so that a wrong length is reported.
    pub rect: Vec<f64>,
    /// How many times the age of a cell in it counts; more than 0.
    pub weight: f64,
}

/// `[priorities]`: the weighted areas.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrioritySpec {
    /// `[[priorities.areas]]`, in file order.
    #[serde(default)]
    pub areas: Vec<PriorityArea>,
}

impl PrioritySpec {
    /// Whether any area is given (an empty `[priorities]` weighs nothing).
    pub fn is_empty(&self) -> bool {
        self.areas.is_empty()
    }

    /// Every rectangle lies in the `width × height` area, has
    /// `x0 < x1`, `y0 < y1` and holds at least one centre of `grid`; every
    /// weight is in `(0, MAX_PRIORITY]`. Paths relative to the table.
    pub fn check(&self, grid: &Grid) -> Checked {
        let (w, h) = (grid.width(), grid.height());
        for (i, a) in self.areas.iter().enumerate() {
            let at = format!("areas[{i}]");
            if !(a.weight.is_finite() && a.weight > 0.0 && a.weight <= MAX_PRIORITY) {
                return Err(FieldError::new(
                    format!("{at}.weight"),
                    num(a.weight),
                    format!(
                        "must be a number above 0 and at most {} (how many times a cell's age counts)",
                        num(MAX_PRIORITY)
                    ),
                ));
            }
            let field = format!("{at}.rect");
            if a.rect.len() != 4 {
                return Err(FieldError::new(
                    field,
                    format!("{:?}", a.rect),
                    "must be [x0, y0, x1, y1]",
                ));
            }
            let (x0, y0, x1, y1) = (a.rect[0], a.rect[1], a.rect[2], a.rect[3]);
            let inside = format!("(inside the {} × {} area)", num(w), num(h));
            in_range(&field, x0, 0.0, w, &inside)?;
            in_range(&field, x1, 0.0, w, &inside)?;
            in_range(&field, y0, 0.0, h, &inside)?;
            in_range(&field, y1, 0.0, h, &inside)?;
            if !(x0 < x1 && y0 < y1) {
                return Err(FieldError::new(
                    field,
                    format!("{:?}", a.rect),
                    "needs x0 < x1 and y0 < y1",
                ));
            }
            if !(0..grid.len() as u32).any(|c| contains(&a.rect, grid, c)) {
                return Err(FieldError::new(
                    field,
                    format!("{:?}", a.rect),
                    format!(
                        "holds no cell centre (cells of {}): it would weigh nothing",
                        num(grid.cell)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The weight of every cell of `grid`, by id: the largest weight of
    /// the areas holding its centre, else 1.
    pub fn weights(&self, grid: &Grid) -> Vec<f64> {
        (0..grid.len() as u32)
            .map(|c| {
                self.areas
                    .iter()
                    .filter(|a| contains(&a.rect, grid, c))
                    .map(|a| a.weight)
                    .fold(None, |m: Option<f64>, w| Some(m.map_or(w, |m| m.max(w))))
                    .unwrap_or(1.0)
            })
            .collect()
    }
}

/// Whether cell `c`'s centre lies in `rect` (closed on every side).
fn contains(rect: &[f64], grid: &Grid, c: u32) -> bool {
    let p = grid.centre(c);
    rect[0] <= p.x && p.x <= rect[2] && rect[1] <= p.y && p.y <= rect[3]
}

/// The largest weighted age `weights[c] · (now − last_seen[c])` of the
/// map at `now`: the objective of a run with priorities.
pub fn max_weighted_age(map: &AgeMap, weights: &[f64], now: Tick) -> f64 {
    map.last_seen_iter()
        .zip(weights)
        .map(|(seen, &w)| w * (now - seen) as f64)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn road() -> PrioritySpec {
        PrioritySpec {
            areas: vec![PriorityArea {
                rect: vec![0.0, 0.0, 4.0, 1.0],
                weight: 4.0,
            }],
        }
    }

    /// The bottom row of a 4×4 grid of unit cells weighs 4; the rest 1.
    #[test]
    fn cells_take_the_weight_of_the_area_holding_their_centre() {
        let g = Grid::new(4, 4, 1.0);
        let w = road().weights(&g);
        assert_eq!(&w[..4], &[4.0; 4]);
        assert!(w[4..].iter().all(|&x| x == 1.0));
        let mut two = road();
        two.areas.push(PriorityArea {
            rect: vec![0.0, 0.0, 1.0, 4.0],
            weight: 2.0,
        });
        let w = two.weights(&g);
        assert_eq!((w[0], w[4], w[5]), (4.0, 2.0, 1.0), "overlap takes the max");
    }

    /// A young heavy cell can beat an old plain one: 4·30 > 100.
    #[test]
    fn weighted_age_multiplies_each_age_by_its_weight() {
        let g = Grid::new(4, 4, 1.0);
        let w = road().weights(&g);
        let mut seen = vec![0; 16];
        seen[1] = 70; // heavy cell, age 30 at tick 100
        for s in seen.iter_mut().skip(4) {
            *s = 100;
        }
        seen[9] = 0; // plain cell, age 100
        for c in [0, 2, 3] {
            seen[c] = 100;
        }
        let map = AgeMap::on_grid(&g, seen);
        assert_eq!(map.max_age(100), 100);
        assert_eq!(max_weighted_age(&map, &w, 100), 120.0);
        let plain = PrioritySpec::default().weights(&g);
        assert_eq!(max_weighted_age(&map, &plain, 100), 100.0);
    }

    #[test]
    fn bad_areas_name_their_field() {
        let g = Grid::new(4, 4, 1.0);
        let mut s = road();
        s.areas[0].weight = -1.0;
        assert_eq!(s.check(&g).unwrap_err().field, "areas[0].weight");
        let mut s = road();
        s.areas[0].rect = vec![0.0, 0.0, 5.0, 1.0];
        assert_eq!(s.check(&g).unwrap_err().field, "areas[0].rect");
        let mut s = road();
        s.areas[0].rect = vec![0.1, 0.1, 0.2, 0.2];
        assert!(s.check(&g).unwrap_err().allowed.contains("no cell centre"));
        assert!(road().check(&g).is_ok());
    }
}
