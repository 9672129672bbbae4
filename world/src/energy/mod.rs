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
use crate::geometry::Point;
use crate::grid::Grid;
use crate::health::Wear;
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
    /// `wear[i]`: UAV `i`'s wear in this trial ([`crate::health`]), drawn
    /// per trial; empty or `None`: it never wears.
    #[serde(default)]
    pub wear: Vec<Option<Wear>>,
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
        if self.spares == 0 && u64::from(n) > self.slots() {
            return Err(FieldError::new(
                "uav.count",
                n,
                format!(
                    "must be at most the bases' {} slots without spares (all start full and \
                     come home together): give uav.spares or more slots",
                    self.slots()
                ),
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
    /// Once its wear shows ([`crate::health`]): ticks of flight left
    /// before it fails (its health monitor's prognosis).
    pub fails_in: Option<Tick>,
    /// The worn UAVs in the air with their ticks of flight left, by id
    /// (the ground stations' health roll call, which every UAV hears as
    /// it hears the bases' roll call).
    pub worn: Vec<(UavId, Tick)>,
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
    /// `(uav, tick)` of each worn failure in the air ([`crate::health`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub worn_outs: Vec<(UavId, Tick)>,
    /// `(uav, tick)` of each worn UAV retired: the tick it landed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub retired: Vec<(UavId, Tick)>,
    /// Each departure for a base (the tick an airborne UAV first commands
    /// a landing) with the worst max age from then until the next
    /// departure (or the run's end): `(uav, tick, worst age)`. A
    /// departure opens a hand-over (a relief takes its place) or a
    /// re-plan; the ages until the next one are its doing, so the largest
    /// of these is the run's worst age after the first departure.
    /// Written as one line, `"uav@tick:age uav@tick:age ..."` (a run has
    /// hundreds, and a summary would spend five lines on each).
    #[serde(default, skip_serializing_if = "Vec::is_empty", with = "one_line")]
    pub handovers: Vec<(UavId, Tick, Tick)>,
}

/// `(uav, tick, age)` triples as one string, `"uav@tick:age ..."`.
mod one_line {
    use super::{Tick, UavId};
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<S: Serializer>(v: &[(UavId, Tick, Tick)], s: S) -> Result<S::Ok, S::Error> {
        let parts: Vec<String> = v.iter().map(|(u, t, a)| format!("{u}@{t}:{a}")).collect();
        s.serialize_str(&parts.join(" "))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<(UavId, Tick, Tick)>, D::Error> {
        let text = String::deserialize(d)?;
        text.split_whitespace()
            .map(|p| {
                let bad = || D::Error::custom(format!("hand-over `{p}`: expected uav@tick:age"));
                let (u, rest) = p.split_once('@').ok_or_else(bad)?;
                let (t, a) = rest.split_once(':').ok_or_else(bad)?;
                Ok((
                    u.parse().map_err(|_| bad())?,
                    t.parse().map_err(|_| bad())?,
                    a.parse().map_err(|_| bad())?,
                ))
            })
            .collect()
    }
}

mod power;
pub use power::{Flight, Power};

#[cfg(test)]
mod tests;
