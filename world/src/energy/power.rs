//! The world's integration of energy (and health): tanks, landings,
//! recharging, energy-outs and worn failures, one tick at a time.

use super::{BaseSpec, EnduranceRecord, EnergyConfig, EnergyObs, EnergySpec};
use crate::age_map::Tick;
use crate::failure::FailureKind;
use crate::geometry::{Point, TimedPoint, dist_point_segment};
use crate::health::Wear;
use crate::messages::UavId;

/// One UAV's tank as the world integrates it.
#[derive(Clone, Debug)]
struct Tank {
    spec: EnergySpec,
    energy: f64,
    landed: Option<u32>,
    /// Ticks flown.
    airborne: Tick,
    landings: u32,
    /// Its wear in this trial, if it wears.
    wear: Option<Wear>,
    /// Worn and landed: on the ground for good.
    retired: bool,
    /// Lost in the air (energy-out or worn failure).
    lost: bool,
}

impl Tank {
    /// Ticks of flight left before its worn part fails, once the wear
    /// shows.
    fn fails_in(&self) -> Option<Tick> {
        let w = self.wear?;
        (self.airborne >= w.shows).then(|| w.shows + w.fails_after - self.airborne)
    }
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
    /// Its worn part failed in the air ([`crate::health`]).
    Worn,
}

/// The tanks and bases of a run.
#[derive(Clone, Debug)]
pub struct Power {
    tanks: Vec<Tank>,
    bases: Vec<BaseSpec>,
    /// UAVs on the ground per base.
    occupied: Vec<u32>,
    energy_outs: Vec<(UavId, Tick)>,
    worn_outs: Vec<(UavId, Tick)>,
    retired: Vec<(UavId, Tick)>,
    /// `(uav, tick)` of each departure for a base.
    departures: Vec<(UavId, Tick)>,
    /// Losses in the air not yet handed to the referee.
    fresh_outs: Vec<(UavId, FailureKind)>,
}

impl Power {
    /// Full tanks; the spares landed at their bases.
    pub fn new(cfg: &EnergyConfig) -> Self {
        let mut tanks: Vec<Tank> = cfg
            .uavs
            .iter()
            .enumerate()
            .map(|(i, &spec)| Tank {
                spec,
                energy: spec.capacity,
                landed: None,
                airborne: 0,
                landings: 0,
                wear: cfg.wear.get(i).copied().flatten(),
                retired: false,
                lost: false,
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
            worn_outs: vec![],
            retired: vec![],
            departures: vec![],
            fresh_outs: vec![],
        }
    }

    /// An airborne UAV commands a landing at tick `now`, having not at
    /// the tick before: it departs for a base.
    pub fn depart(&mut self, uav: UavId, now: Tick) {
        self.departures.push((uav, now));
    }

    /// Whether a worn UAV landed for good.
    pub fn retired(&self, uav: UavId) -> bool {
        self.tanks[uav as usize].retired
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
                .filter(|(_, t)| t.landed.is_some() && !t.retired)
                .map(|(u, t)| (u as UavId, t.energy))
                .collect(),
            fails_in: t.fails_in().filter(|_| !t.retired),
            worn: self
                .tanks
                .iter()
                .enumerate()
                .filter(|(_, t)| t.landed.is_none() && !t.lost)
                .filter_map(|(u, t)| Some((u as UavId, t.fails_in()?)))
                .collect(),
        }
    }

    /// A landed UAV leaves its slot (its command asked for no landing);
    /// a retired one stays.
    pub fn take_off(&mut self, uav: UavId) {
        if self.tanks[uav as usize].retired {
            return;
        }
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
    /// `reach` of. A worn UAV that lands is retired (and frees its slot:
    /// it is taken off the line); one whose worn part fails in the air is
    /// lost, as is one whose tank runs dry.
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
            if t.fails_in().is_some() {
                t.retired = true;
                self.retired.push((uav, next));
            } else {
                self.occupied[b] += 1;
            }
            return Flight::Landed(b as u32);
        }
        if t.energy <= 0.0 {
            t.energy = 0.0;
            t.lost = true;
            self.energy_outs.push((uav, next));
            self.fresh_outs.push((uav, FailureKind::EnergyOut));
            return Flight::EnergyOut;
        }
        if t.fails_in() == Some(0) {
            t.lost = true;
            self.worn_outs.push((uav, next));
            self.fresh_outs.push((uav, FailureKind::Worn));
            return Flight::Worn;
        }
        Flight::Flying
    }

    /// The losses in the air since the last call, by id, with their kind.
    pub fn take_losses(&mut self) -> Vec<(UavId, FailureKind)> {
        let mut v = std::mem::take(&mut self.fresh_outs);
        v.sort_unstable();
        v
    }

    /// What endurance recorded, with `max_age[k]` the max age of tick
    /// `k + 1` (the world's series) for each departure's worst age.
    pub fn record(&self, max_age: &[Tick]) -> EnduranceRecord {
        let ends = self.departures.iter().skip(1).map(|d| d.1);
        let ends = ends.chain(std::iter::once(max_age.len() as Tick + 1));
        let handovers = (self.departures.iter().zip(ends))
            .map(|(&(u, t), end)| {
                let (a, b) = ((t.max(1) - 1) as usize, (end - 1) as usize);
                let worst = max_age[a.min(max_age.len())..b.min(max_age.len())]
                    .iter()
                    .max();
                (u, t, worst.copied().unwrap_or(0))
            })
            .collect();
        EnduranceRecord {
            handovers,
            airborne: self.tanks.iter().map(|t| t.airborne).collect(),
            landings: self.tanks.iter().map(|t| t.landings).collect(),
            energy_outs: self.energy_outs.clone(),
            worn_outs: self.worn_outs.clone(),
            retired: self.retired.clone(),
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
