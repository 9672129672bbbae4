//! Retiring a worn UAV ([`surveil_world::health`]): once its wear shows,
//! a UAV knows how many ticks of flight it has left before its worn part
//! fails, and every agent hears the same of every worn UAV in the air
//! from the ground stations' roll call. The swarm treats that count as a
//! second tank: a worn member is relieved like one low on energy (paired
//! with a launch, [`super::Endurance::exchanges`], so that the swap is
//! one hand-over), and a worn UAV leaves on its own, relief or not, when
//! after one more step it could not reach its base before the part
//! fails, with one tick in hand. A worn UAV that lands is retired by the
//! world and never launches again, so a spare flies in its place.

use super::ticks_to;

/// Ticks in hand when a worn UAV lands.
const MARGIN: f64 = 1.0;

/// Whether a UAV whose part fails in `fails_in` ticks of flight, at
/// distance `d` from its base, must leave now: after one more step it
/// could not land with [`MARGIN`] ticks left.
pub fn must_retire(fails_in: i64, d: f64, speed: f64) -> bool {
    ticks_until_retire(fails_in, d, speed) < 0.0
}

/// Ticks from now until such a UAV must leave, staying at distance `d`
/// (negative: it is late).
pub fn ticks_until_retire(fails_in: i64, d: f64, speed: f64) -> f64 {
    fails_in as f64 - 1.0 - ticks_to(d + speed, speed) - MARGIN
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At 10 cells from the base, one cell a tick: one step and 11 ticks
    /// home with a tick in hand need 13 ticks left.
    #[test]
    fn a_worn_uav_leaves_when_one_more_step_would_cut_into_its_margin() {
        assert!(!must_retire(13, 10.0, 1.0));
        assert!(must_retire(12, 10.0, 1.0));
        assert_eq!(ticks_until_retire(20, 10.0, 1.0), 7.0);
    }
}
