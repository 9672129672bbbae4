//! Endurance: each UAV's energy (fuel or battery), the bases it lands at
//! to recharge, and the spares that start on the ground.
//!
//! The model, in ticks and energy units of the scenario's choosing:
//! - an airborne UAV uses `per_tick` each tick it flies, whatever it does
//!   (a hover costs what a cruise does: the paper's vehicles fly at one
//!   speed, and turns are not charged extra, so that every motion model
//!   gets the same budget);
//! - when its energy reaches zero in the air it is lost: an *energy-out*,
//!   recorded as a crash of kind `energy-out` (a good policy never causes
//!   one);
//! - a UAV lands when it commands a base's position with `land` set and
//!   its flight during a tick passes within half a cell (`r_sensor`) of
//!   it, if the base has a free slot (a kinematic UAV arrives exactly; a
//!   fixed-wing one that must overfly its target lands on the pass); a
//!   full base leaves it flying (and using energy);
//! - a landed UAV sees nothing and charges linearly, `capacity / recharge`
//!   a tick, so an empty one is full after the base's `recharge` ticks (a
//!   refuel or a battery swap of fixed length is the same model with the
//!   UAV arriving near empty); it takes off when it commands anything but
//!   landing, at any charge, from the base's position;
//! - spares: the last `spares` ids start landed and full, filling the
//!   bases' slots in base order.
//!
//! Every step is a pure function of the commands, so every run mode gets
//! the same energies. The reserve is the policies' business (what they
//! keep in hand for the way home); the world only records it.

use crate::age_map::Tick;
use crate::check::{Checked, FieldError, in_range, int_in, num, positive};
use crate::geometry::{Point, TimedPoint, dist_point_segment};
use crate::grid::Grid;
use crate::messages::UavId;
use serde::{Deserialize, Serialize};

/// Largest capacity or consumption accepted (energy units are the
/// scenario's own; this only keeps sums finite).
pub const MAX_ENERGY: f64 = 1e12;
/// Largest recharge time, ticks.
pub const MAX_RECHARGE: Tick = 100_000_000;
/// Most landing slots of one base.
pub const MAX_SLOTS: u32 = 100_000;

/// `[uav.energy]` (or a `[[uav.fleet]]` group's `energy`): one airframe's
/// tank or battery.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergySpec {
    /// Energy of a full tank.
    pub capacity: f64,
    /// Energy used per airborne tick.
    pub per_tick: f64,
    /// Energy a policy keeps for the way to a base: it leaves when what it
    /// has would not get it there with this much left after one more step.
    #[serde(default)]
    pub reserve: f64,
}

impl EnergySpec {
    /// Ticks a full tank lasts in the air.
    pub fn endurance(&self) -> f64 {
        self.capacity / self.per_tick
    }

    /// Positive capacity and consumption (a full tank lasting at least one
    /// tick), a reserve from 0 to less than the capacity.
    pub fn check(&self) -> Checked {
        positive("capacity", self.capacity, MAX_ENERGY, "")?;
        positive("per_tick", self.per_tick, MAX_ENERGY, "")?;
        if self.per_tick > self.capacity {
            return Err(FieldError::new(
                "per_tick",
                num(self.per_tick),
                format!(
                    "must be at most capacity = {} (a full tank must last a tick)",
                    num(self.capacity)
                ),
            ));
        }
        if !(self.reserve.is_finite() && self.reserve >= 0.0 && self.reserve < self.capacity) {
            return Err(FieldError::new(
                "reserve",
                num(self.reserve),
                format!(
                    "must be a number from 0 to less than capacity = {}",
                    num(self.capacity)
                ),
            ));
        }
        Ok(())
    }
}

/// `[[bases]]`: where UAVs land and recharge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// `[x, y]`, inside the area (its boundary included).
    pub at: Vec<f64>,
    /// UAVs it holds on the ground at once.
    pub slots: u32,
    /// Ticks to fill an empty tank.
    pub recharge: Tick,
}

impl BaseSpec {
    pub fn pos(&self) -> Point {
        Point::new(self.at[0], self.at[1])
    }

    /// One `[x, y]` inside the grid's area, at least one slot, a recharge
    /// of at least one tick.
    pub fn check(&self, grid: &Grid) -> Checked {
        if self.at.len() != 2 {
            return Err(FieldError::new(
                "at",
                format!("{:?}", self.at),
                "must be one [x, y] pair",
            ));
        }
        in_range("at", self.at[0], 0.0, grid.width(), "(x inside the area)")?;
        in_range("at", self.at[1], 0.0, grid.height(), "(y inside the area)")?;
        int_in("slots", self.slots, 1, MAX_SLOTS)?;
        int_in("recharge", self.recharge, 1, MAX_RECHARGE)
    }
}

/// The world's part of endurance: every UAV's tank by id, the bases and
/// how many UAVs start on the ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergyConfig {
    /// `uavs[i]`: UAV `i`'s tank.
    pub uavs: Vec<EnergySpec>,
    pub bases: Vec<BaseSpec>,
    /// The last `spares` ids start landed, full.
    pub spares: u32,
}

impl EnergyConfig {
    /// Slots of all bases.
    pub fn slots(&self) -> u64 {
        self.bases.iter().map(|b| u64::from(b.slots)).sum()
    }

    /// The first id of a spare.
    pub fn first_spare(&self) -> UavId {
        (self.uavs.len() as u32).saturating_sub(self.spares)
    }

    /// The base each spare starts at, in id order: slots filled in base
    /// order.
    pub fn spare_bases(&self) -> Vec<u32> {
        let mut out = vec![];
        for (b, base) in self.bases.iter().enumerate() {
            for _ in 0..base.slots {
                if out.len() < self.spares as usize {
                    out.push(b as u32);
                }
            }
        }
        out
    }

    /// The rules spanning fields (each spec checks itself first): at least
    /// one base; at least one UAV in the air at the start; spares fitting
    /// the slots. Field paths are the scenario's.
    pub fn check(&self) -> Checked {
        if self.bases.is_empty() {
            return Err(FieldError::new(
                "bases",
                "none",
                "an energy model needs at least one [[bases]] to land at",
            ));
        }
        let n = self.uavs.len() as u32;
        if self.spares >= n {
            return Err(FieldError::new(
                "uav.spares",
                self.spares,
                format!("must be less than uav.count = {n} (at least one UAV starts in the air)"),
            ));
        }
        if u64::from(self.spares) > self.slots() {
            return Err(FieldError::new(
                "uav.spares",
                self.spares,
                format!(
                    "must fit the bases' {} slots (spares start on the ground)",
                    self.slots()
                ),
            ));
        }
        Ok(())
    }
}

/// What a UAV knows of its own tank, in its `Tick`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergyObs {
    /// Energy left.
    pub energy: f64,
    /// The base it is landed at, if on the ground.
    pub landed: Option<u32>,
    /// Free slots per base, by base (the bases' ground stations tell
    /// every UAV, as a tower would).
    pub free: Vec<u32>,
    /// The UAVs on the ground at any base with their energy, by id (the
    /// bases' roll call, which a launch decision needs).
    pub ground: Vec<(UavId, f64)>,
}

/// One UAV's tank as the world integrates it.
#[derive(Clone, Debug)]
struct Tank {
    spec: EnergySpec,
    energy: f64,
    landed: Option<u32>,
    /// Ticks flown.
    airborne: Tick,
    landings: u32,
}

/// What the world records of endurance over a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnduranceRecord {
    /// Ticks in the air, per UAV by id (to the end of the run or its loss).
    pub airborne: Vec<Tick>,
    /// Landings at a base, per UAV by id.
    pub landings: Vec<u32>,
    /// `(uav, tick)` of each energy-out: the tick its tank ran dry.
    pub energy_outs: Vec<(UavId, Tick)>,
}

/// How one airborne tick ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flight {
    /// Still in the air.
    Flying,
    /// Landed at this base.
    Landed(u32),
    /// The tank ran dry in the air.
    EnergyOut,
}

/// The tanks and bases of a run.
#[derive(Clone, Debug)]
pub struct Power {
    tanks: Vec<Tank>,
    bases: Vec<BaseSpec>,
    /// UAVs on the ground per base.
    occupied: Vec<u32>,
    energy_outs: Vec<(UavId, Tick)>,
    /// Energy-outs not yet handed to the referee.
    fresh_outs: Vec<UavId>,
}

impl Power {
    /// Full tanks; the spares landed at their bases.
    pub fn new(cfg: &EnergyConfig) -> Self {
        let mut tanks: Vec<Tank> = cfg
            .uavs
            .iter()
            .map(|&spec| Tank {
                spec,
                energy: spec.capacity,
                landed: None,
                airborne: 0,
                landings: 0,
            })
            .collect();
        let mut occupied = vec![0; cfg.bases.len()];
        let first = cfg.first_spare() as usize;
        for (k, b) in cfg.spare_bases().into_iter().enumerate() {
            tanks[first + k].landed = Some(b);
            occupied[b as usize] += 1;
        }
        Self {
            tanks,
            bases: cfg.bases.clone(),
            occupied,
            energy_outs: vec![],
            fresh_outs: vec![],
        }
    }

    pub fn landed(&self, uav: UavId) -> Option<u32> {
        self.tanks[uav as usize].landed
    }

    pub fn energy(&self, uav: UavId) -> f64 {
        self.tanks[uav as usize].energy
    }

    pub fn base_pos(&self, b: u32) -> Point {
        self.bases[b as usize].pos()
    }

    pub fn observe(&self, uav: UavId) -> EnergyObs {
        let t = &self.tanks[uav as usize];
        EnergyObs {
            energy: t.energy,
            landed: t.landed,
            free: self
                .bases
                .iter()
                .zip(&self.occupied)
                .map(|(b, &o)| b.slots - o)
                .collect(),
            ground: self
                .tanks
                .iter()
                .enumerate()
                .filter(|(_, t)| t.landed.is_some())
                .map(|(u, t)| (u as UavId, t.energy))
                .collect(),
        }
    }

    /// A landed UAV leaves its slot (its command asked for no landing).
    pub fn take_off(&mut self, uav: UavId) {
        if let Some(b) = self.tanks[uav as usize].landed.take() {
            self.occupied[b as usize] -= 1;
        }
    }

    /// Charges a landed UAV for one tick.
    pub fn charge(&mut self, uav: UavId) {
        let t = &mut self.tanks[uav as usize];
        if let Some(b) = t.landed {
            let rate = t.spec.capacity / self.bases[b as usize].recharge as f64;
            t.energy = (t.energy + rate).min(t.spec.capacity);
        }
    }

    /// One airborne tick of `uav` along `path` (tick `next` begins): uses
    /// its energy, and lands it when `land_at` (the commanded target, with
    /// `land` set) is a base with a free slot that the path passes within
    /// `reach` of.
    pub fn fly(
        &mut self,
        uav: UavId,
        path: &[TimedPoint],
        land_at: Option<Point>,
        reach: f64,
        next: Tick,
    ) -> Flight {
        let t = &mut self.tanks[uav as usize];
        t.energy -= t.spec.per_tick;
        t.airborne += 1;
        let base = land_at.and_then(|p| {
            (0..self.bases.len()).find(|&b| {
                let at = self.bases[b].pos();
                at.dist(p) <= 1e-9
                    && passes(path, at, reach)
                    && self.occupied[b] < self.bases[b].slots
            })
        });
        if let Some(b) = base {
            // Reaching the base on the last drop still counts as landed.
            t.energy = t.energy.max(0.0);
            t.landed = Some(b as u32);
            t.landings += 1;
            self.occupied[b] += 1;
            return Flight::Landed(b as u32);
        }
        if t.energy <= 0.0 {
            t.energy = 0.0;
            self.energy_outs.push((uav, next));
            self.fresh_outs.push(uav);
            return Flight::EnergyOut;
        }
        Flight::Flying
    }

    /// The energy-outs since the last call, by id.
    pub fn take_energy_outs(&mut self) -> Vec<UavId> {
        let mut v = std::mem::take(&mut self.fresh_outs);
        v.sort_unstable();
        v
    }

    pub fn record(&self) -> EnduranceRecord {
        EnduranceRecord {
            airborne: self.tanks.iter().map(|t| t.airborne).collect(),
            landings: self.tanks.iter().map(|t| t.landings).collect(),
            energy_outs: self.energy_outs.clone(),
        }
    }
}

/// Whether a tick's flight passes within `reach` of `at`.
fn passes(path: &[TimedPoint], at: Point, reach: f64) -> bool {
    match path {
        [] => false,
        [p] => p.pos.dist(at) <= reach,
        _ => path
            .windows(2)
            .any(|w| dist_point_segment(at, w[0].pos, w[1].pos) <= reach),
    }
}

#[cfg(test)]
#[path = "energy_tests.rs"]
mod tests;
