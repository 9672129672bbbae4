//! The ground truth of a run as a sans-IO state machine.
//!
//! One tick: [`World::tick_messages`] gives every live UAV its `Tick(t)`;
//! the runtime collects their `Command(t)`s and hands them to
//! [`World::step`], which flies every vehicle one tick, senses its flight
//! by the scenario's rule of [`crate::sensor`] (one sensing state per
//! vehicle, since a dwell visit spans ticks), marks the credits in the
//! true map, records the metrics and advances. The world never reads a clock and does no I/O.

use crate::age_map::{AgeMap, Tick};
use crate::energy::{EnduranceRecord, EnergyConfig, Flight, Power};
use crate::geometry::{Point, Pose, TimedPoint};
use crate::grid::Grid;
use crate::messages::{Command, TickMsg, UavId};
use crate::metrics::Series;
use crate::motion::{Motion, MotionSpec};
use crate::paths::{PathTail, Paths};
use crate::priority::PrioritySpec;
use crate::sensor::{Credits, SensingRule, Sensor};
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
    /// Tanks, bases and spares ([`crate::energy`]); `None`: every UAV
    /// flies for ever, as in the paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy: Option<EnergyConfig>,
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
    credits: Credits,
    /// The last accepted command asked to land at its target.
    land: bool,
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
        let mut seen = self.credits.end.clone();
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
    /// End-of-tick positions per UAV (their last few), when recording.
    paths: Option<Paths>,
    scratch: Vec<TimedPoint>,
    /// Per-cell weights, with priorities.
    weights: Option<Vec<f64>>,
    /// Tanks and bases, with an energy model.
    power: Option<Power>,
}

impl World {
    /// A world at tick 0 with the UAVs at `starts`; the cells each start
    /// position sees are seen at tick 0, and the dwell of that first visit
    /// starts from zero (see [`crate::sensor`]). With an energy model the
    /// spares start landed at their bases instead, seeing nothing.
    pub fn new(cfg: WorldConfig, starts: &[Pose], initial: AgeMap) -> Self {
        assert_eq!(
            initial.len(),
            cfg.grid.len(),
            "initial map does not fit the grid"
        );
        let mut truth = initial;
        let power = cfg.energy.as_ref().map(Power::new);
        let vehicles = starts
            .iter()
            .enumerate()
            .map(|(i, &p)| {
                let (speed, motion) = cfg.vehicle(i);
                let base = power.as_ref().and_then(|w| w.landed(i as UavId));
                let p = match (&power, base) {
                    (Some(w), Some(b)) => Pose {
                        pos: w.base_pos(b),
                        heading: p.heading,
                    },
                    _ => p,
                };
                let sensor = Sensor::new(cfg.sensing, &cfg.grid, speed, cfg.r_sensor, p.pos);
                let credits = Credits {
                    end: match base {
                        Some(_) => vec![],
                        None => sensor.start_cells(&cfg.grid),
                    },
                    passed: vec![],
                };
                for &c in &credits.end {
                    truth.see(c, 0);
                }
                Vehicle {
                    motion: motion.build(p, speed),
                    alive: true,
                    target: p.pos,
                    sensor,
                    credits,
                    land: base.is_some(),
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
            power,
        }
    }

    /// Tanks and bases, with an energy model.
    pub fn power(&self) -> Option<&Power> {
        self.power.as_ref()
    }

    /// The UAVs lost in the air since the last call (a tank run dry, a
    /// worn part failed), by id with their kind: the world has already
    /// taken them out (see [`crate::energy`], [`crate::health`]); the
    /// referee records them and the runtime stops their agents.
    pub fn take_losses(&mut self) -> Vec<(UavId, crate::failure::FailureKind)> {
        self.power
            .as_mut()
            .map(Power::take_losses)
            .unwrap_or_default()
    }

    /// What endurance recorded, with an energy model.
    pub fn endurance(&self) -> Option<EnduranceRecord> {
        let max_age = &self.series.max_age;
        self.power.as_ref().map(|p| p.record(max_age))
    }

    /// Keeps every UAV's end-of-tick positions, the last `keep` of each
    /// at least (`usize::MAX`: all), for path pictures.
    pub fn record_paths(&mut self, keep: usize) {
        self.paths = Some(Paths::new(
            self.vehicles.iter().map(|v| v.motion.pose().pos),
            keep,
        ));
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

    /// Each UAV's recorded positions: the last `keep` of
    /// [`Self::record_paths`].
    pub fn paths(&self) -> Option<Vec<PathTail>> {
        self.paths.as_ref().map(Paths::tails)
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
    pub fn credits(&self, uav: UavId) -> &Credits {
        &self.vehicles[uav as usize].credits
    }

    /// `Tick(now)` for one live UAV.
    pub fn tick_message(&self, uav: UavId) -> TickMsg {
        let v = &self.vehicles[uav as usize];
        TickMsg {
            t: self.now,
            uav,
            pose: v.motion.pose(),
            seen: v.seen(&self.cfg.grid),
            passed: v.credits.passed.clone(),
            last: self.now + 1 >= self.cfg.ticks,
            energy: self.power.as_ref().map(|p| p.observe(uav)),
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
                if let Some(w) = &mut self.power
                    && c.land
                    && !v.land
                    && w.landed(c.uav).is_none()
                {
                    w.depart(c.uav, self.now);
                }
                v.land = c.land;
            }
        }
        let next = self.now + 1;
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            if !v.alive {
                v.credits.clear();
                continue;
            }
            let (speed, motion) = self.cfg.vehicle(i);
            if let Some(w) = &mut self.power
                && let Some(b) = w.landed(i as UavId)
            {
                if v.land || w.retired(i as UavId) {
                    w.charge(i as UavId);
                    v.credits.clear();
                    if let Some(paths) = &mut self.paths {
                        paths.push(i, v.motion.pose().pos);
                    }
                    continue;
                }
                // Take-off: from the base, a new visit for the sensor.
                w.take_off(i as UavId);
                let pos = w.base_pos(b);
                let heading = v.motion.pose().heading;
                v.motion = motion.build(Pose { pos, heading }, speed);
                v.sensor = Sensor::new(
                    self.cfg.sensing,
                    &self.cfg.grid,
                    speed,
                    self.cfg.r_sensor,
                    pos,
                );
            }
            self.scratch.clear();
            v.motion.advance(v.target, &mut self.scratch);
            v.sensor
                .sense(&self.cfg.grid, &self.scratch, &mut v.credits);
            if let Some(w) = &mut self.power {
                let land_at = v.land.then_some(v.target);
                let reach = self.cfg.r_sensor;
                match w.fly(i as UavId, &self.scratch, land_at, reach, next) {
                    Flight::EnergyOut | Flight::Worn => v.alive = false,
                    Flight::Landed(b) => {
                        let pose = Pose {
                            pos: w.base_pos(b),
                            heading: v.motion.pose().heading,
                        };
                        v.motion = motion.build(pose, speed);
                    }
                    Flight::Flying => {}
                }
            }
            if let Some(paths) = &mut self.paths {
                paths.push(i, v.motion.pose().pos);
            }
        }
        for v in &self.vehicles {
            for &c in &v.credits.passed {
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
            for &c in &v.credits.end {
                self.truth.see(c, next);
            }
        }
        self.now = next;
    }
}

#[cfg(test)]
#[path = "world_tests.rs"]
mod tests;
