//! Endurance in a scenario: `[uav.energy]` (or a fleet group's `energy`),
//! `[uav] spares` and `[[bases]]`, checked and turned into the world's
//! [`EnergyConfig`]. A scenario without any of them is exactly the
//! paper's: UAVs fly for ever.

use super::Scenario;
use surveil_world::check::{Checked, FieldError, each};
use surveil_world::energy::{EnergyConfig, EnergySpec};
use surveil_world::health::HealthSpec;

impl Scenario {
    /// Whether any UAV has a tank.
    pub fn has_energy(&self) -> bool {
        self.uav.energy.is_some() || self.uav.fleet.iter().any(|g| g.energy.is_some())
    }

    /// Every UAV's tank by id: its fleet group's, else `[uav.energy]`.
    fn tanks(&self) -> Vec<Option<EnergySpec>> {
        if self.uav.fleet.is_empty() {
            return vec![self.uav.energy; self.uav.count as usize];
        }
        self.uav
            .fleet
            .iter()
            .flat_map(|g| std::iter::repeat_n(g.energy.or(self.uav.energy), g.count as usize))
            .collect()
    }

    /// Whether any UAV wears.
    pub fn has_health(&self) -> bool {
        self.uav.health.is_some() || self.uav.fleet.iter().any(|g| g.health.is_some())
    }

    /// How every UAV wears by id: its fleet group's, else `[uav.health]`.
    fn healths(&self) -> Vec<Option<&HealthSpec>> {
        let all = self.uav.health.as_ref();
        if self.uav.fleet.is_empty() {
            return vec![all; self.uav.count as usize];
        }
        self.uav
            .fleet
            .iter()
            .flat_map(|g| std::iter::repeat_n(g.health.as_ref().or(all), g.count as usize))
            .collect()
    }

    /// The world's endurance config; `None` without an energy model. No
    /// UAV wears in it: the wear is drawn per trial ([`Self::energy_of`]).
    pub fn energy(&self) -> Option<EnergyConfig> {
        if !self.has_energy() {
            return None;
        }
        Some(EnergyConfig {
            uavs: self.tanks().into_iter().flatten().collect(),
            bases: self.bases.clone(),
            spares: self.uav.spares,
            wear: vec![],
        })
    }

    /// The world's endurance config of trial `trial` of seed `seed`: with
    /// each wearing UAV's wear drawn ([`HealthSpec::draw`]).
    pub fn energy_of(&self, seed: u64, trial: u64) -> Option<EnergyConfig> {
        let mut e = self.energy()?;
        if self.has_health() {
            e.wear = (self.healths().into_iter().enumerate())
                .map(|(i, h)| h.map(|h| h.draw(seed, trial, i as u64)))
                .collect();
        }
        Some(e)
    }

    /// The long-run bound with recharging: a UAV is airborne at most
    /// `f = E / (E + R)` of the time (`E` its tank in ticks of flight,
    /// `R` the fastest base's time to fill an empty tank: on the ground it
    /// gains at most `capacity / R` a tick, and each tick in the air costs
    /// `per_tick`), so the swarm's airborne speed sum is at most
    /// `Σ V_i f_i` and the usual bound grows by `Σ V_i / Σ V_i f_i` (by
    /// `m / Σ f_i` under the tick rule, whose bound ignores speed). The
    /// transit to and from a base is left out (a UAV in transit still
    /// sees), so this is a bound, not an estimate; the tanks every UAV
    /// starts with add at most one tank's flight per UAV over a run.
    pub fn recharge_bound(&self) -> Option<f64> {
        let e = self.energy()?;
        let r = e.bases.iter().map(|b| b.recharge).min()? as f64;
        let rule = self.sensing();
        let speeds = self.speeds();
        let w = |i: usize| match rule {
            surveil_world::sensor::SensingRule::Tick => 1.0,
            _ => speeds[i],
        };
        let (mut all, mut air) = (0.0, 0.0);
        for (i, t) in e.uavs.iter().enumerate() {
            let f = t.endurance() / (t.endurance() + r);
            all += w(i);
            air += w(i) * f;
        }
        Some(self.lower_bound() * all / air)
    }

    /// Every health table given, with its path.
    fn health_specs(&self) -> impl Iterator<Item = (String, &HealthSpec)> {
        let all = self.uav.health.iter().map(|h| ("uav.health".to_owned(), h));
        let groups = self.uav.fleet.iter().enumerate();
        all.chain(
            groups
                .filter_map(|(i, g)| Some((format!("uav.fleet[{i}].health"), g.health.as_ref()?))),
        )
    }

    /// Tanks, bases, spares and health: each checks itself; bases and spares need
    /// an energy model, and with one every UAV needs a tank.
    pub(super) fn check_energy(&self) -> Checked {
        if !self.has_energy() {
            if let Some(b) = self.bases.first() {
                return Err(FieldError::new(
                    "bases[0]",
                    format!("{:?}", b.at),
                    "bases need an energy model: give [uav.energy]",
                ));
            }
            if self.uav.spares > 0 {
                return Err(FieldError::new(
                    "uav.spares",
                    self.uav.spares,
                    "spares need an energy model: give [uav.energy]",
                ));
            }
            if let Some((at, h)) = self.health_specs().next() {
                return Err(FieldError::new(
                    format!("{at}.wear"),
                    format!("{:?}", h.wear),
                    "health needs an energy model (a base to retire to): give [uav.energy]",
                ));
            }
            return Ok(());
        }
        for (at, h) in self.health_specs() {
            h.check().map_err(|e| e.within(&at))?;
        }
        if let Some(e) = &self.uav.energy {
            e.check().map_err(|e| e.within("uav.energy"))?;
        }
        for (i, g) in self.uav.fleet.iter().enumerate() {
            let at = format!("uav.fleet[{i}].energy");
            match &g.energy {
                Some(e) => e.check().map_err(|e| e.within(&at))?,
                None if self.uav.energy.is_none() => {
                    return Err(FieldError::new(
                        at,
                        "missing",
                        "every group needs a tank when one has: give it energy or give [uav.energy]",
                    ));
                }
                None => {}
            }
        }
        let grid = self.grid();
        each("bases", &self.bases, |b| b.check(&grid))?;
        self.energy().expect("has energy").check()
    }
}
