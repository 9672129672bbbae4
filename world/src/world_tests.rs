use super::*;

fn world(n: u32) -> World {
    world_on(Grid::new(n, 1, 1.0), 1.0, 100)
}

fn world_on(grid: Grid, speed: f64, ticks: Tick) -> World {
    world_by(SensingRule::Dwell, grid, speed, ticks)
}

fn world_by(sensing: SensingRule, grid: Grid, speed: f64, ticks: Tick) -> World {
    let cfg = WorldConfig {
        grid,
        r_sensor: 0.5,
        speed,
        sensing,
        motion: MotionSpec::Kinematic,
        ticks,
        fleet: vec![],
        priorities: None,
        energy: None,
    };
    let start = Pose {
        pos: grid.centre(0),
        heading: 0.0,
    };
    World::new(cfg, &[start], AgeMap::for_grid(&grid))
}

/// The cells of a 4×4 grid in a closed tour (a Hamiltonian cycle from
/// cell 0): along row 0, serpentine over columns 1–3 of rows 1–3, and
/// back down column 0.
fn cycle_4x4() -> Vec<(u32, u32)> {
    let mut c = vec![];
    for ix in 0..4 {
        c.push((ix, 0));
    }
    for iy in 1..4 {
        let row: Vec<u32> = if iy % 2 == 1 {
            (1..4).rev().collect()
        } else {
            (1..4).collect()
        };
        c.extend(row.into_iter().map(|ix| (ix, iy)));
    }
    for iy in (1..4).rev() {
        c.push((0, iy));
    }
    c
}

/// Flies the 4×4 tour centre to centre at `speed` (cells per tick),
/// commanding each centre until it is reached; returns the worst age
/// after a warm-up of two tours.
fn cycle_worst_age(rule: SensingRule, speed: f64) -> Tick {
    let grid = Grid::new(4, 4, 1.0);
    let tour = cycle_4x4();
    let mut w = world_by(rule, grid, speed, 400);
    let mut k = 1;
    while !w.finished() {
        let (ix, iy) = tour[k % tour.len()];
        let target = grid.centre_of(ix, iy);
        if w.pose(0).pos == target {
            k += 1;
        }
        let (ix, iy) = tour[k % tour.len()];
        w.step(&[Command {
            t: w.now(),
            uav: 0,
            target: grid.centre_of(ix, iy),
            plan_hash: 0,
            land: false,
        }]);
    }
    w.series().summarise(100).worst_age
}

/// A perfect cycle of N = 16 cells at one cell per tick peaks at
/// exactly N (the bound) under every rule, and at half a cell per
/// tick at 2N under the dwell rule: each cell is credited the instant
/// the UAV leaves it, one tour apart, and the max age is read just
/// before the instant that credits it. Under the tick rule the half
/// speed tour sees most cells at two ticks in a row, and a cell seen
/// only at its centre waits a whole tour, 2N.
#[test]
fn perfect_cycle_peaks_at_exactly_the_bound() {
    assert_eq!(cycle_4x4().len(), 16);
    for rule in SensingRule::ALL {
        assert_eq!(cycle_worst_age(rule, 1.0), 16, "{rule}");
    }
    assert_eq!(cycle_worst_age(SensingRule::Dwell, 0.5), 32);
    assert_eq!(cycle_worst_age(SensingRule::Tick, 0.5), 32);
}

/// Sweeping a row of N cells back and forth: the far cells wait
/// 2(N-1) ticks between sightings, and that is what is recorded.
#[test]
fn back_and_forth_on_a_row_peaks_at_twice_the_length() {
    let n = 5;
    let mut w = world(n);
    let mut go_right = true;
    while !w.finished() {
        let x = w.pose(0).pos.x;
        if x >= n as f64 - 0.5 {
            go_right = false;
        } else if x <= 0.5 {
            go_right = true;
        }
        let target = w.grid().centre(if go_right { n - 1 } else { 0 });
        w.step(&[Command {
            t: w.now(),
            uav: 0,
            target,
            plan_hash: 0,
            land: false,
        }]);
    }
    let m = w.series().summarise(20);
    assert_eq!(m.worst_age, 2 * (n as Tick - 1));
}

#[test]
fn missing_command_holds_previous_target() {
    let mut w = world(5);
    let target = w.grid().centre(4);
    w.step(&[Command {
        t: 0,
        uav: 0,
        target,
        plan_hash: 0,
        land: false,
    }]);
    w.step(&[]);
    assert_eq!(w.pose(0).pos, w.grid().centre(2));
    // Cell 1 was left at 1.5 after a full crossing; cell 2, entered at
    // 1.5 and reached at its centre, is certain to be credited.
    assert_eq!(w.tick_message(0).seen, vec![2]);
    assert_eq!(w.tick_message(0).passed, vec![1]);
}
