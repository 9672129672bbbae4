//! Health that degrades: a part of a UAV (a motor, a bearing, a cell of
//! its battery) wears out after some flight, and from the tick its wear
//! shows it fails after a fixed further flight.
//!
//! The model, chosen where the paper's follow-up only says that vehicles
//! degrade:
//! - `wear = [lo, hi]`: the ticks of flight after which the wear shows,
//!   drawn per UAV and trial uniformly from the whole ticks `lo..=hi` of
//!   the seeded stream [`crate::rng::Purpose::Health`] (so one scenario
//!   and seed always wear the same UAVs at the same flight ticks, in
//!   every run mode);
//! - `fails_after`: ticks of flight from then until the part fails; a
//!   UAV still in the air then is lost, a crash of kind `worn`;
//! - from the tick its wear shows, the UAV knows how many ticks of
//!   flight it has left (its own health monitor's prognosis,
//!   [`crate::energy::EnergyObs::fails_in`]) and so do the bases' ground
//!   stations, which list the worn UAVs in the air for every UAV
//!   ([`crate::energy::EnergyObs::worn`]) as they list the ones on the
//!   ground: the swarm can agree on who is retired without a message;
//! - a worn UAV that lands is retired: it stays on the ground for the
//!   rest of the run, taken off the line (it frees its slot and is no
//!   longer in the roll call), so a spare has to fly in its place.
//!
//! Time on the ground does not wear: flight does. Health needs an energy
//! model (a base to retire to).

use crate::age_map::Tick;
use crate::check::{Checked, FieldError, int_in};
use crate::rng::{Purpose, stream};
use serde::{Deserialize, Serialize};

/// Longest wear or failure time accepted, ticks.
pub const MAX_WEAR: Tick = 1_000_000_000;

/// `[uav.health]` (or a `[[uav.fleet]]` group's `health`): how one
/// airframe wears.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HealthSpec {
    /// `[lo, hi]`: ticks of flight before the wear shows, drawn
    /// uniformly from `lo..=hi` per UAV.
    pub wear: Vec<Tick>,
    /// Ticks of flight from the wear showing to the failure.
    pub fails_after: Tick,
}

/// One UAV's wear in a trial, as drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Wear {
    /// Ticks of flight after which the wear shows.
    pub shows: Tick,
    /// Ticks of flight from then to the failure.
    pub fails_after: Tick,
}

impl HealthSpec {
    /// One `[lo, hi]` pair of whole ticks with `1 ≤ lo ≤ hi`, and a
    /// failure at least one tick after the wear shows.
    pub fn check(&self) -> Checked {
        let [lo, hi] = self.wear[..] else {
            return Err(FieldError::new(
                "wear",
                format!("{:?}", self.wear),
                "must be one [lo, hi] pair of ticks of flight",
            ));
        };
        int_in("wear", lo, 1, MAX_WEAR)?;
        if hi < lo || hi > MAX_WEAR {
            return Err(FieldError::new(
                "wear",
                format!("{:?}", self.wear),
                format!("must have lo <= hi <= {MAX_WEAR}"),
            ));
        }
        int_in("fails_after", self.fails_after, 1, MAX_WEAR)
    }

    /// UAV `uav`'s wear in trial `trial` of seed `seed`.
    pub fn draw(&self, seed: u64, trial: u64, uav: u64) -> Wear {
        let (lo, hi) = (self.wear[0], self.wear[1]);
        let mut rng = stream(seed, trial, uav, Purpose::Health);
        let span = (hi - lo + 1) as u64;
        Wear {
            shows: lo + crate::rng::below(&mut rng, span) as Tick,
            fails_after: self.fails_after,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(wear: Vec<Tick>, fails_after: Tick) -> HealthSpec {
        HealthSpec { wear, fails_after }
    }

    #[test]
    fn every_bad_field_is_named_with_its_value() {
        let cases = [
            (
                spec(vec![5], 10),
                "field `wear` = [5]: must be one [lo, hi] pair",
            ),
            (
                spec(vec![0, 9], 10),
                "field `wear` = 0: must be a whole number",
            ),
            (
                spec(vec![9, 5], 10),
                "field `wear` = [9, 5]: must have lo <= hi",
            ),
            (
                spec(vec![5, 9], 0),
                "field `fails_after` = 0: must be a whole",
            ),
            (
                spec(vec![5, 9], -3),
                "field `fails_after` = -3: must be a whole",
            ),
        ];
        for (s, want) in cases {
            let got = s.check().unwrap_err().to_string();
            assert!(got.starts_with(want), "{got}");
        }
        assert_eq!(spec(vec![5, 5], 1).check(), Ok(()));
    }

    #[test]
    fn the_wear_is_drawn_from_the_seeded_stream_within_its_range() {
        let s = spec(vec![100, 110], 7);
        let draws: Vec<Tick> = (0..200).map(|u| s.draw(3, 1, u).shows).collect();
        assert!(draws.iter().all(|w| (100..=110).contains(w)));
        // Both ends are reached, and one (seed, trial, uav) draws alike.
        assert!(draws.contains(&100) && draws.contains(&110));
        assert_eq!(s.draw(3, 1, 5), s.draw(3, 1, 5));
        assert_ne!(
            (0..20).map(|u| s.draw(3, 1, u).shows).collect::<Vec<_>>(),
            (0..20).map(|u| s.draw(3, 2, u).shows).collect::<Vec<_>>()
        );
        assert_eq!(s.draw(3, 1, 5).fails_after, 7);
    }
}
