//! The ground truth of a run as a sans-IO state machine.
//!
//! One tick: [`World::tick_messages`] gives every live UAV its `Tick(t)`;
//! the runtime collects their `Command(t)`s and hands them to
//! [`World::step`], which flies every vehicle one tick, marks the swept
//! cells in the true map at `t + 1`, records the metrics and advances.
//! The world never reads a clock and does no I/O.

use crate::age_map::{AgeMap, Tick};
use crate::geometry::{Point, Pose};
use crate::grid::Grid;
use crate::messages::{Command, TickMsg, UavId};
use crate::metrics::Series;
use crate::motion::{Motion, MotionSpec};
use crate::sensor::Sweep;
use serde::{Deserialize, Serialize};

/// The physical setting of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldConfig {
    pub grid: Grid,
    /// Radius of the sensor footprint disc.
    pub r_sensor: f64,
    /// Speed in length units per tick.
    pub speed: f64,
    pub motion: MotionSpec,
    /// Number of ticks to run.
    pub ticks: Tick,
}

struct Vehicle {
    motion: Box<dyn Motion>,
    alive: bool,
    /// Last commanded target; held when a command is missing.
    target: Point,
    /// Cells swept during the last integration (sent in the next Tick).
    sweep: Sweep,
}

pub struct World {
    cfg: WorldConfig,
    truth: AgeMap,
    now: Tick,
    vehicles: Vec<Vehicle>,
    series: Series,
    /// End-of-tick positions per UAV, when recording.
    paths: Option<Vec<Vec<Point>>>,
    scratch: Vec<Point>,
}

impl World {
    /// A world at tick 0 with the UAVs at `starts`; the cells under each
    /// start position are seen at tick 0.
    pub fn new(cfg: WorldConfig, starts: &[Pose], initial: AgeMap) -> Self {
        assert_eq!(
            initial.len(),
            cfg.grid.len(),
            "initial map does not fit the grid"
        );
        let mut truth = initial;
        let vehicles = starts
            .iter()
            .map(|&p| {
                let sweep = Sweep::of_path(&cfg.grid, &[p.pos], cfg.r_sensor);
                for &c in &sweep.end {
                    truth.see(c, 0);
                }
                Vehicle {
                    motion: cfg.motion.build(p, cfg.speed),
                    alive: true,
                    target: p.pos,
                    sweep,
                }
            })
            .collect();
        Self {
            cfg,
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

    /// `Tick(now)` for one live UAV.
    pub fn tick_message(&self, uav: UavId) -> TickMsg {
        let v = &self.vehicles[uav as usize];
        TickMsg {
            t: self.now,
            uav,
            pose: v.motion.pose(),
            seen: v.sweep.end.clone(),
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
    /// flying toward its previous target. Commands for other ticks or from
    /// dead UAVs are ignored.
    pub fn step(&mut self, commands: &[Command]) {
        for c in commands {
            if c.t == self.now
                && let Some(v) = self.vehicles.get_mut(c.uav as usize)
                && v.alive
            {
                v.target = self.cfg.grid.clamp(c.target);
            }
        }
        let next = self.now + 1;
        // Ages seen by this tick's sightings are measured before they reset.
        self.series
            .push(self.truth.max_age(next), self.truth.mean_age(next));
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            if !v.alive {
                v.sweep = Sweep::default();
                continue;
            }
            self.scratch.clear();
            v.motion.advance(v.target, &mut self.scratch);
            v.sweep
                .fill(&self.cfg.grid, &self.scratch, self.cfg.r_sensor);
            if let Some(paths) = &mut self.paths {
                paths[i].push(v.motion.pose().pos);
            }
        }
        for v in &self.vehicles {
            for &c in &v.sweep.passed {
                self.truth.see(c, self.now);
            }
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
        let grid = Grid::new(n, 1, 1.0);
        let cfg = WorldConfig {
            grid,
            r_sensor: 0.5,
            speed: 1.0,
            motion: MotionSpec::Kinematic,
            ticks: 100,
        };
        let start = Pose {
            pos: grid.centre(0),
            heading: 0.0,
        };
        World::new(cfg, &[start], AgeMap::for_grid(&grid))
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
        assert_eq!(w.tick_message(0).seen, vec![2]);
        assert_eq!(w.tick_message(0).passed, vec![1]);
    }
}
