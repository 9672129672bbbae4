//! When the in-rectangle policy forgets the ages an old plan left behind
//! ([`super::SdSpec::restart_ages`]).
//!
//! The in-rectangle target policy is reactive, and the cycle it settles
//! into depends on the ages it starts from: from the uniform ages of a
//! trial's start, four UAVs on `table1-5`'s 25×25 cells settle at a mean
//! worst age of 190.2 ticks (50 trials, ticks 2500–5000); from the
//! patchwork the old plan of five leaves in the same rectangles after
//! UAV 2 crashed at 1000, they lock into cycles of 260.4 for good. So
//! once a UAV has flown a *new* rectangle for [`WAIT_PARTS`]`⁻¹` of its
//! tour, it rates every cell by the ticks since it took that rectangle
//! over at most, as if the rectangle had been seen whole then.
//!
//! A restart costs up to a tour of age on the cells it stops chasing:
//! worth it once per real change, not for the rectangle of a few ticks
//! that a false suspicion and the rejoin right after it make (hence the
//! wait), nor when the rejoin gives back the rectangle held before (hence
//! the comparison with the rectangle of the last restart). The wait is
//! short, because the first ticks in the new rectangle already decide the
//! cycle: mean worst ages of that crash scenario over 50 trials with
//! waits of 0, 1/32, 1/16, 1/8, 1/4, 1/2 and 1 tour, and never
//! restarting, with perfect links: 187.7, 187.5, 190.2, 194.5, 204.2,
//! 220.0, 244.1, 260.4. Under 30 % iid loss (rare false suspicions):
//! 0 → 203.3, 1/32 → 199.6, 1/16 → 204.7, 1/4 → 215.2, never → 280.8.
//! Under 50 % iid loss, a false suspicion every ~135 ticks with the
//! default `suspect_after`, a wait of none is ruinous (580.2) and 1/16
//! no worse than 1/4 (406.4 against 406.7; never: 412.8); with
//! `suspect_after = 20` 1/16 gives 189.4. A sixteenth of a tour (ten
//! ticks for a quarter of 25×25 cells) is about as good as no wait with
//! perfect links and as safe as a long one under heavy loss; detection
//! tuned for the links is what `suspect_after` is for.
//!
//! Those figures were measured before the first pass of [`super::sweep`]:
//! where that pass is flown whole, it has seen every cell of the new
//! rectangle since the takeover, so the cap changes nothing after it (and
//! the pass chooses its entry by the true ages). The restart still rates
//! the rectangle while the pass waits, and where the next plan cuts a pass short.

use crate::partition::Rect;
use surveil_world::grid::CellId;
use surveil_world::{Grid, Tick};

/// A UAV restarts the ages of a new rectangle after flying it for
/// `tour / WAIT_PARTS` ticks: 16 (see the module documentation).
pub const WAIT_PARTS: Tick = 16;

/// Which rectangle is flown since when, and from when ages count.
#[derive(Clone, Debug, Default)]
pub struct Restart {
    /// The rectangle flown now (`None` inside: the whole area) and since
    /// when; `None` before the first plan.
    flown: Option<(Option<Rect>, Tick)>,
    /// The rectangle ages were last restarted for (or the first one).
    settled: Option<Option<Rect>>,
    /// Ages count from this tick at most.
    from: Option<Tick>,
    /// A rectangle and `from` for which the cap was found to change no
    /// age ([`Restart::moot_in`]).
    moot: Option<(Rect, Tick)>,
}

impl Restart {
    /// The UAV flies `rect` (tour `tour` ticks) at `now`.
    pub fn fly(&mut self, rect: Option<Rect>, tour: Tick, now: Tick) {
        let since = match self.flown {
            Some((r, t)) if r == rect => t,
            _ => now,
        };
        self.flown = Some((rect, since));
        match self.settled {
            None => self.settled = Some(rect),
            Some(s) if s != rect && now - since >= tour / WAIT_PARTS => {
                self.settled = Some(rect);
                self.from = Some(since);
            }
            _ => {}
        }
    }

    /// The UAV takes `rect` over at `now` in a hand-over (the plan's
    /// partition unchanged, its owner relieved): the ages there are the
    /// cycle the previous owner flew, so they are kept, not restarted.
    /// Nothing changes when `rect` is the one flown.
    pub fn inherit(&mut self, rect: Option<Rect>, now: Tick) {
        if self.flown.is_some_and(|(r, _)| r == rect) {
            return;
        }
        self.flown = Some((rect, now));
        self.settled = Some(rect);
        self.from = None;
    }

    /// Whether ages are capped now (else [`Restart::age`] is the identity).
    pub fn caps(&self) -> bool {
        self.from.is_some()
    }

    /// Whether the cap changes no age in `rect` at `now`: every cell's age
    /// (`age(c)`, on a map whose sightings only ever get newer) at most the
    /// ticks since ages count from, i.e. every cell seen since. Then the
    /// capped ages are the true ones and the pruned search may rate them.
    /// Once true it stays true for the same rectangle and restart (an age
    /// grows by one a tick at most, as the ticks since the restart do), so
    /// it is checked until it holds, then remembered.
    pub fn moot_in(&mut self, grid: &Grid, rect: &Rect, now: Tick, age: impl Fn(CellId) -> Tick) -> bool {
        let Some(from) = self.from else {
            return true;
        };
        if self.moot == Some((*rect, from)) {
            return true;
        }
        let cap = now - from;
        let moot = rect.cells(grid).all(|c| age(c) <= cap);
        if moot {
            self.moot = Some((*rect, from));
        }
        moot
    }

    /// The age a cell of true age `age` is rated at, at `now`.
    pub fn age(&self, age: Tick, now: Tick) -> Tick {
        self.from.map_or(age, |t| age.min(now - t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: u32) -> Option<Rect> {
        Some(Rect {
            x0,
            y0: 0,
            w: 4,
            h: 4,
        })
    }

    #[test]
    fn a_new_rectangle_held_past_the_wait_restarts_a_brief_or_old_one_does_not() {
        let tour = 4 * WAIT_PARTS; // a wait of 4 ticks
        let mut r = Restart::default();
        r.fly(rect(0), tour, 1);
        assert_eq!(r.age(90, 50), 90, "the first plan keeps the true ages");
        r.fly(rect(4), tour, 100);
        r.fly(rect(4), tour, 103);
        r.fly(rect(0), tour, 104); // back to the old one: nothing to forget
        r.fly(rect(0), tour, 200);
        assert_eq!(r.age(90, 200), 90);
        r.fly(rect(8), tour, 300);
        assert_eq!(r.age(90, 303), 90, "not past the wait yet");
        r.fly(rect(8), tour, 304);
        assert_eq!((r.age(90, 310), r.age(5, 310)), (10, 5), "restarted at 300");
    }

    /// A rectangle taken over in a hand-over keeps its true ages: no cap
    /// then, and flying it on past the wait does not restart it either;
    /// it also drops a cap the UAV's previous rectangle had.
    #[test]
    fn a_rectangle_inherited_in_a_hand_over_keeps_its_true_ages() {
        let tour = 4 * WAIT_PARTS;
        let mut r = Restart::default();
        r.fly(rect(0), tour, 1);
        r.fly(rect(8), tour, 300);
        r.fly(rect(8), tour, 304);
        assert!(r.caps(), "a re-plan's new rectangle restarts");
        r.inherit(rect(4), 400);
        assert!(!r.caps());
        for now in 401..420 {
            r.fly(rect(4), tour, now);
        }
        assert!(!r.caps(), "flown on past the wait");
        assert_eq!(r.age(90, 420), 90);
    }
}
