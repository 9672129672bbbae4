//! Random cases for the identical-decision tests of the pruned searches
//! (target, MRP, SD's rectangle): maps with distinct ages, with many exact
//! ties, all equal, all zero; poses anywhere, on cell centres with headings
//! along the axes and diagonals (where heading changes tie exactly).

use surveil_world::rng::{ChaCha8Rng, Purpose, below, stream, uniform};
use surveil_world::{AgeMap, Grid, Point, Pose, Tick};

/// One random search problem.
pub struct Case {
    pub grid: Grid,
    pub map: AgeMap,
    pub now: Tick,
    pub rng: ChaCha8Rng,
}

/// The case of `seed`: shapes up to `max_side` cells across.
pub fn case(seed: u64, max_side: u32) -> Case {
    let mut rng = stream(seed, 0, 0, Purpose::Policy);
    let nx = 1 + below(&mut rng, max_side as u64) as u32;
    let ny = 1 + below(&mut rng, max_side as u64) as u32;
    let cell = [1.0, 0.04, 5.0][below(&mut rng, 3) as usize];
    let grid = Grid::new(nx, ny, cell);
    let now = 1000 + below(&mut rng, 4000) as Tick;
    let kind = below(&mut rng, 6);
    let seen: Vec<Tick> = (0..grid.len())
        .map(|_| match kind {
            0 => now - below(&mut rng, 3000) as Tick,
            // Mostly recent, a few old.
            1 => {
                if below(&mut rng, 50) == 0 {
                    below(&mut rng, 100) as Tick
                } else {
                    now - below(&mut rng, 40) as Tick
                }
            }
            // A few distinct ages: many exact ties.
            2 => now - 7 * below(&mut rng, 3) as Tick,
            // All equal.
            3 => now - 25,
            // All zero ages.
            4 => now,
            _ => now - below(&mut rng, 2) as Tick * 1000,
        })
        .collect();
    let map = AgeMap::on_grid(&grid, seen);
    Case {
        grid,
        map,
        now,
        rng,
    }
}

/// A pose anywhere in (or just beside) the area, or on a cell centre with
/// a heading along an axis or a diagonal.
pub fn pose_in(grid: &Grid, rng: &mut ChaCha8Rng) -> Pose {
    if below(rng, 2) == 0 {
        let c = grid.centre(below(rng, grid.len() as u64) as u32);
        let heading = below(rng, 8) as f64 * std::f64::consts::FRAC_PI_4 - std::f64::consts::PI;
        Pose { pos: c, heading }
    } else {
        Pose {
            pos: Point::new(
                uniform(rng, -0.1, 1.1) * grid.width(),
                uniform(rng, -0.1, 1.1) * grid.height(),
            ),
            heading: uniform(rng, -3.2, 3.2),
        }
    }
}

/// A weight in ticks per cell side: mostly the paper's negative `w0`
/// scale, sometimes zero or positive.
pub fn weight(grid: &Grid, rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    match below(rng, 8) {
        0 => 0.0,
        _ => uniform(rng, lo, hi) / grid.cell,
    }
}
