//! The ground truth of a run as a sans-IO state machine.
//!
//! One tick: [`World::tick_messages`] gives every live UAV its `Tick(t)`;
//! the runtime collects their `Command(t)`s and hands them to
//! [`World::step`], which flies every vehicle one tick, senses its flight
//! by the scenario's rule of [`crate::sensor`] (one sensing state per
//! vehicle, since a dwell visit spans ticks), marks the credits in the
//! true map, records the metrics and advances. The world never reads a clock and does no I/O.

use crate::age_map::{AgeMap, Tick};
use crate::geometry::{Point, Pose, TimedPoint};
use crate::grid::Grid;
use crate::messages::{Command, TickMsg, UavId};
use crate::metrics::Series;
use crate::motion::{Motion, MotionSpec};
use crate::priority::PrioritySpec;
use crate::sensor::{SensingRule, Sensor, Sweep};
use serde::{Deserialize, Serialize};

/// The physical setting of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldConfig {
    pub grid: Grid,
    /// Radius of the paper's sensor footprint, `c/2`: the swept rule's
    /// radius; the tick and dwell rules do not use it (their footprint is
    /// the cell, see [`crate::sensor`]).
    pub r_sensor: f64,
    /// Speed in length units per tick; under the dwell rule, with the cell
    /// side, it sets the dwell a sighting needs, `cell / speed` ticks.
    pub speed: f64,
    /// Which passes count as seeing a cell.
    #[serde(default)]
    pub sensing: SensingRule,
    pub motion: MotionSpec,
    /// Number of ticks to run.
    pub ticks: Tick,
    /// Per-UAV vehicles of a heterogeneous fleet, by UAV id; empty when
    /// every UAV flies `speed` with `motion` (see [`WorldConfig::vehicle`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fleet: Vec<VehicleSpec>,
    /// Weighted areas ([`crate::priority`]); the series then also holds
    /// the max weighted age.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub priorities: Option<PrioritySpec>,
}

/// One UAV's own vehicle in a heterogeneous fleet.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleSpec {
    /// Length units per tick; its sensing dwell is `cell / speed`.
    pub speed: f64,
    pub motion: MotionSpec,
}

impl WorldConfig {
    /// Speed and motion model of UAV `i`: its fleet entry, else the
    /// config's own.
    pub fn vehicle(&self, i: usize) -> (f64, &MotionSpec) {
        match self.fleet.get(i) {
            Some(v) => (v.speed, &v.motion),
            None => (self.speed, &self.motion),
        }
    }
}

struct Vehicle {
    motion: Box<dyn Motion>,
    alive: bool,
    /// Last commanded target; held when a command is missing.
    target: Point,
    /// Sensing state (under the dwell rule: of the current visit).
    sensor: Sensor,
    /// Credits of the last integration (sent in the next Tick).
    sweep: Sweep,
}

impl Vehicle {
    /// What `Tick(t)` reports as seen at `t`: the credits falling on `t`
    /// and, under the dwell rule, the square whose credit is already
    /// certain ([`Sensor::committed`]). Without the latter an agent would
    /// learn of the cell it has just reached only after leaving it, and a
    /// policy ranking cells by age would pick the cell it is in and hover.
    /// It only informs the agents; the true map takes the credit when it
    /// is earned.
    fn seen(&self, grid: &Grid) -> Vec<crate::grid::CellId> {
        let mut seen = self.sweep.end.clone();
        if self.alive
            && let Some(c) = self.sensor.committed(grid, self.motion.pose().pos)
            && !seen.contains(&c)
        {
            seen.push(c);
            seen.sort_unstable();
        }
        seen
    }
}

pub struct World {
    cfg: WorldConfig,
    truth: AgeMap,
    now: Tick,
    vehicles: Vec<Vehicle>,
    series: Series,
    /// End-of-tick positions per UAV, when recording.
    paths: Option<Vec<Vec<Point>>>,
    scratch: Vec<TimedPoint>,
    /// Per-cell weights, with priorities.
    weights: Option<Vec<f64>>,
}

impl World {
    /// A world at tick 0 with the UAVs at `starts`; the cells each start
    /// position sees are seen at tick 0, and the dwell of that first visit
    /// starts from zero (see [`crate::sensor`]).
    pub fn new(cfg: WorldConfig, starts: &[Pose], initial: AgeMap) -> Self {
        assert_eq!(
            initial.len(),
            cfg.grid.len(),
            "initial map does not fit the grid"
        );
        let mut truth = initial;
        let vehicles = starts
            .iter()
            .enumerate()
            .map(|(i, &p)| {
                let (speed, motion) = cfg.vehicle(i);
                let sensor = Sensor::new(cfg.sensing, &cfg.grid, speed, cfg.r_sensor, p.pos);
                let sweep = Sweep {
                    end: sensor.start_cells(&cfg.grid),
                    passed: vec![],
                };
                for &c in &sweep.end {
                    truth.see(c, 0);
                }
                Vehicle {
                    motion: motion.build(p, speed),
                    alive: true,
                    target: p.pos,
                    sensor,
                    sweep,
                }
            })
            .collect();
        let weights = cfg.priorities.as_ref().map(|p| p.weights(&cfg.grid));
        Self {
            cfg,
            weights,
            truth,
            now: 0,
            vehicles,
            series: Series::default(),
            paths: None,
            scratch: vec![],
        }
    }

    /// Keeps every UAV's end-of-tick positions (for path pictures).
    pub fn record_paths(&mut self) {
        self.paths = Some(
            self.vehicles
                .iter()
                .map(|v| vec![v.motion.pose().pos])
                .collect(),
        );
    }

    pub fn config(&self) -> &WorldConfig {
        &self.cfg
    }

    pub fn grid(&self) -> &Grid {
        &self.cfg.grid
    }

    pub fn now(&self) -> Tick {
        self.now
    }

    pub fn finished(&self) -> bool {
        self.now >= self.cfg.ticks
    }

    pub fn truth(&self) -> &AgeMap {
        &self.truth
    }

    pub fn series(&self) -> &Series {
        &self.series
    }

    pub fn paths(&self) -> Option<&[Vec<Point>]> {
        self.paths.as_deref()
    }

    pub fn uav_count(&self) -> usize {
        self.vehicles.len()
    }

    pub fn pose(&self, uav: UavId) -> Pose {
        self.vehicles[uav as usize].motion.pose()
    }

    /// The point UAV `uav` flies toward: its last accepted command's.
    pub fn target(&self, uav: UavId) -> Point {
        self.vehicles[uav as usize].target
    }

    pub fn is_alive(&self, uav: UavId) -> bool {
        self.vehicles[uav as usize].alive
    }

    /// Sorted ids of the live UAVs.
    pub fn live(&self) -> Vec<UavId> {
        (0..self.vehicles.len() as UavId)
            .filter(|&u| self.is_alive(u))
            .collect()
    }

    /// Takes a UAV out of the run: it no longer flies or sees.
    pub fn fail(&mut self, uav: UavId) {
        self.vehicles[uav as usize].alive = false;
    }

    /// The credits of one UAV's last integration, as the true map took
    /// them (`Tick(now)` reports them too, with the certain one ahead).
    pub fn sweep(&self, uav: UavId) -> &Sweep {
        &self.vehicles[uav as usize].sweep
    }

    /// `Tick(now)` for one live UAV.
    pub fn tick_message(&self, uav: UavId) -> TickMsg {
        let v = &self.vehicles[uav as usize];
        TickMsg {
            t: self.now,
            uav,
            pose: v.motion.pose(),
            seen: v.seen(&self.cfg.grid),
            passed: v.sweep.passed.clone(),
            last: self.now + 1 >= self.cfg.ticks,
        }
    }

    /// `Tick(now)` for every live UAV, in id order.
    pub fn tick_messages(&self) -> Vec<TickMsg> {
        self.live()
            .into_iter()
            .map(|u| self.tick_message(u))
            .collect()
    }

    /// Integrates tick `now → now + 1`. `commands` holds the commands that
    /// arrived for this tick, in any order; a live UAV without one keeps
    /// flying toward its previous target. Commands for other ticks, from
    /// dead UAVs or toward a point that is not a number (NaN: no agent
    /// sends one, but bytes from elsewhere may decode so) are ignored.
    pub fn step(&mut self, commands: &[Command]) {
        for c in commands {
            if c.t == self.now
                && !(c.target.x.is_nan() || c.target.y.is_nan())
                && let Some(v) = self.vehicles.get_mut(c.uav as usize)
                && v.alive
            {
                v.target = self.cfg.grid.clamp(c.target);
            }
        }
        let next = self.now + 1;
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            if !v.alive {
                v.sweep.clear();
                continue;
            }
            self.scratch.clear();
            v.motion.advance(v.target, &mut self.scratch);
            v.sensor.sense(&self.cfg.grid, &self.scratch, &mut v.sweep);
            if let Some(paths) = &mut self.paths {
                paths[i].push(v.motion.pose().pos);
            }
        }
        for v in &self.vehicles {
            for &c in &v.sweep.passed {
                self.truth.see(c, self.now);
            }
        }
        // The max age of tick `next` is the age just before instant `next`
        // of everything seen strictly before it: after this tick's `passed`
        // credits (instants in [now, next)), before its `end` ones.
        self.series
            .push(self.truth.max_age(next), self.truth.mean_age(next));
        if let Some(w) = &self.weights {
            let m = crate::priority::max_weighted_age(&self.truth, w, next);
            self.series.max_weighted_age.push(m);
        }
        for v in &self.vehicles {
            for &c in &v.sweep.end {
                self.truth.see(c, next);
            }
        }
        self.now = next;
    }
}

#[cfg(test)]
mod tests {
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
        }]);
        w.step(&[]);
        assert_eq!(w.pose(0).pos, w.grid().centre(2));
        // Cell 1 was left at 1.5 after a full crossing; cell 2, entered at
        // 1.5 and reached at its centre, is certain to be credited.
        assert_eq!(w.tick_message(0).seen, vec![2]);
        assert_eq!(w.tick_message(0).passed, vec![1]);
    }
}
