//! Target-based policy (paper §2): every cell gets the value
//! `V_j = max(T_j + w0·d_ij, 0)` (age in ticks, `w0` in ticks per unit
//! distance, default `-1/V` from the two-cell analysis) and the UAV flies
//! toward the cell of highest value, ties going to the least heading change.
//!
//! On large grids the search is branch-and-bound over square tiles of
//! cells: a tile's value is at most `its oldest age + w0·(distance to the
//! nearest cell centre of the tile)` when `w0 ≤ 0` and the distance model is
//! never shorter than the straight line, so tiles are visited best bound
//! first and the search stops once no remaining tile can beat the best
//! cell. Small grids, and `w0 > 0`, are scanned cell by cell.

use crate::decide::{Best, Context, Policy, TIE_EPS};
use crate::distance::Distance;
use surveil_world::{Grid, Point, Pose};

/// Tile side in cells: 16 × 16 = 256 cells per tile keeps the tile pass
/// cheap (one linear min over the map) and the tile list short.
const TILE: u32 = 16;
/// Grids below this many cells are scanned directly (the tile pass would
/// cost about as much as the scan).
const MIN_CELLS_FOR_TILES: usize = 4096;

pub struct TargetPolicy {
    w0: f64,
    distance: Box<dyn Distance>,
    tile_min: Vec<i64>,
    order: Vec<(f64, u32)>,
}

impl TargetPolicy {
    pub fn new(w0: f64, distance: Box<dyn Distance>) -> Self {
        Self {
            w0,
            distance,
            tile_min: vec![],
            order: vec![],
        }
    }

    /// Value of cell `j` as seen from `pose` at `ctx.now`.
    fn value(&self, ctx: &Context, j: u32, c: Point) -> f64 {
        let t_j = (ctx.now - ctx.map.last_seen(j)) as f64;
        (t_j + self.w0 * self.distance.dist(&ctx.pose, c)).max(0.0)
    }

    /// The chosen cell and its value.
    pub fn best(&mut self, ctx: &Context) -> Best {
        if self.w0 > 0.0 || ctx.grid.len() < MIN_CELLS_FOR_TILES {
            return self.scan(ctx);
        }
        self.branch_and_bound(ctx)
    }

    fn scan(&self, ctx: &Context) -> Best {
        let mut best = Best::NONE;
        for j in 0..ctx.grid.len() as u32 {
            let c = ctx.grid.centre(j);
            best.offer(self.value(ctx, j, c), j, || {
                crate::decide::heading_change(&ctx.pose, c)
            });
        }
        best
    }

    fn branch_and_bound(&mut self, ctx: &Context) -> Best {
        let g = ctx.grid;
        let (tx, ty) = (g.nx.div_ceil(TILE), g.ny.div_ceil(TILE));
        self.fill_tile_mins(ctx, tx, ty);
        self.order.clear();
        for t in 0..tx * ty {
            let oldest = (ctx.now - self.tile_min[t as usize]) as f64;
            let d = dist_to_tile(g, t % tx, t / tx, ctx.pose);
            self.order.push(((oldest + self.w0 * d).max(0.0), t));
        }
        self.order
            .sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut best = Best::NONE;
        for k in 0..self.order.len() {
            let (bound, t) = self.order[k];
            if bound < best.value - TIE_EPS * best.value.abs().max(1.0) {
                break;
            }
            let (x0, y0) = ((t % tx) * TILE, (t / tx) * TILE);
            for iy in y0..(y0 + TILE).min(g.ny) {
                for ix in x0..(x0 + TILE).min(g.nx) {
                    let j = g.id(ix, iy);
                    let c = g.centre_of(ix, iy);
                    best.offer(self.value(ctx, j, c), j, || {
                        crate::decide::heading_change(&ctx.pose, c)
                    });
                }
            }
        }
        best
    }

    /// Oldest last-seen tick of every tile, in one pass over the map.
    fn fill_tile_mins(&mut self, ctx: &Context, tx: u32, ty: u32) {
        let g = ctx.grid;
        self.tile_min.clear();
        self.tile_min.resize((tx * ty) as usize, i64::MAX);
        let seen = ctx.map.as_slice();
        for iy in 0..g.ny {
            let row = &seen[(iy * g.nx) as usize..((iy + 1) * g.nx) as usize];
            let base = ((iy / TILE) * tx) as usize;
            for (k, chunk) in row.chunks(TILE as usize).enumerate() {
                let m = chunk.iter().copied().min().unwrap_or(i64::MAX);
                let slot = &mut self.tile_min[base + k];
                *slot = (*slot).min(m);
            }
        }
    }
}

/// Straight-line distance from the pose to the nearest cell centre of tile
/// `(tx, ty)` (a lower bound on any flyable distance to its cells).
fn dist_to_tile(g: &Grid, tx: u32, ty: u32, pose: Pose) -> f64 {
    let lo = g.centre_of(tx * TILE, ty * TILE);
    let hi = g.centre_of(
        ((tx + 1) * TILE).min(g.nx) - 1,
        ((ty + 1) * TILE).min(g.ny) - 1,
    );
    let dx = (lo.x - pose.pos.x).max(0.0).max(pose.pos.x - hi.x);
    let dy = (lo.y - pose.pos.y).max(0.0).max(pose.pos.y - hi.y);
    dx.hypot(dy)
}

impl Policy for TargetPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        ctx.grid.centre(self.best(ctx).cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distance::euclidean::Euclidean;
    use surveil_world::AgeMap;
    use surveil_world::rng::{Purpose, below, stream, uniform};

    /// Branch-and-bound picks exactly the cell the plain scan picks, on
    /// random maps, positions and grid shapes (tiles cut by the edges too).
    #[test]
    fn branch_and_bound_equals_full_scan() {
        let mut rng = stream(11, 0, 0, Purpose::Policy);
        for case in 0..60 {
            let (nx, ny) = (
                64 + below(&mut rng, 60) as u32,
                64 + below(&mut rng, 60) as u32,
            );
            let grid = Grid::new(nx, ny, 1.0);
            let now = 5000;
            // Mostly recent cells with a few old ones, and some exact ties.
            let seen: Vec<i64> = (0..grid.len())
                .map(|_| {
                    if below(&mut rng, 50) == 0 {
                        below(&mut rng, 100) as i64
                    } else {
                        now - below(&mut rng, 40) as i64
                    }
                })
                .collect();
            let map = AgeMap::from_last_seen(seen);
            let pose = Pose {
                pos: Point::new(
                    uniform(&mut rng, 0.0, nx as f64),
                    uniform(&mut rng, 0.0, ny as f64),
                ),
                heading: uniform(&mut rng, -3.0, 3.0),
            };
            let ctx = Context {
                grid: &grid,
                map: &map,
                now,
                me: 0,
                pose,
                peers: &[],
                speed: 1.0,
                r_sensor: 0.5,
                membership_changed: false,
                pose_as_heard: None,
            };
            let w0 = -uniform(&mut rng, 0.5, 30.0);
            let mut p = TargetPolicy::new(w0, Box::new(Euclidean));
            let (fast, slow) = (p.branch_and_bound(&ctx), p.scan(&ctx));
            assert_eq!(
                (fast.cell, fast.value),
                (slow.cell, slow.value),
                "case {case}"
            );
        }
    }

    /// With every value clamped to zero (a fresh all-zero map) every cell
    /// ties, and both searches fall back to the least heading change.
    #[test]
    fn all_zero_values_tie_break_the_same() {
        let grid = Grid::new(80, 80, 1.0);
        let map = AgeMap::for_grid(&grid);
        let pose = Pose {
            pos: grid.centre(grid.id(10, 10)),
            heading: 0.0,
        };
        let ctx = Context {
            grid: &grid,
            map: &map,
            now: 0,
            me: 0,
            pose,
            peers: &[],
            speed: 1.0,
            r_sensor: 0.5,
            membership_changed: false,
            pose_as_heard: None,
        };
        let mut p = TargetPolicy::new(-1.0, Box::new(Euclidean));
        let (fast, slow) = (p.branch_and_bound(&ctx), p.scan(&ctx));
        assert_eq!(fast.cell, slow.cell);
        assert_eq!(
            fast.cell,
            grid.id(11, 10),
            "straight ahead, nearest id first"
        );
    }
}
