//! When the in-rectangle policy forgets the ages an old plan left behind
//! ([`super::SdSettings::restart_ages`]).
//!
//! The in-rectangle target policy is reactive, and the cycle it settles
//! into depends on the ages it starts from: from the uniform ages of a
//! trial's start it sweeps the 12×13 to 13×13 rectangles of four UAVs on
//! 25×25 cells with worst ages of 178–189 ticks; from the patchwork an old
//! plan leaves it locked into cycles of 210–230 for the very same
//! rectangles, for good (table1-5 with UAV 2 crashed at 1000, six
//! trials). So once a UAV has flown a *new* rectangle for a quarter of
//! its tour, it rates every cell by the ticks since it took that
//! rectangle over at most, as if the rectangle had been seen whole then.
//!
//! A restart costs up to a tour of age on the cells it stops chasing:
//! worth it once per real change, not for the rectangle of a few ticks
//! that a false suspicion and the rejoin right after it make (hence the
//! wait), nor when the rejoin gives back the rectangle held before (hence
//! the comparison with the rectangle of the last restart). Mean worst
//! ages over ten trials of that crash scenario, restarting this way /
//! never / at every re-plan: perfect links 184.7 / 221.9 / 184.0; 30 %
//! iid loss 199.9 / 219.3 / 192.2; 50 % iid loss, a false suspicion every
//! ~135 ticks with the default `suspect_after`, 400.6 / 296.5 / 631.9
//! (189.2 restarting this way with `suspect_after = 20`). Restarts pay
//! where detection is tuned for the links, and that is what
//! `suspect_after` is for.

use crate::partition::Rect;
use surveil_world::Tick;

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
            Some(s) if s != rect && now - since >= tour / 4 => {
                self.settled = Some(rect);
                self.from = Some(since);
            }
            _ => {}
        }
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
    fn a_new_rectangle_held_a_quarter_tour_restarts_a_brief_or_old_one_does_not() {
        let mut r = Restart::default();
        r.fly(rect(0), 16, 1);
        assert_eq!(r.age(90, 50), 90, "the first plan keeps the true ages");
        r.fly(rect(4), 16, 100);
        r.fly(rect(4), 16, 103);
        r.fly(rect(0), 16, 104); // back to the old one: nothing to forget
        r.fly(rect(0), 16, 200);
        assert_eq!(r.age(90, 200), 90);
        r.fly(rect(8), 16, 300);
        assert_eq!(r.age(90, 303), 90, "not a quarter tour yet");
        r.fly(rect(8), 16, 304);
        assert_eq!((r.age(90, 310), r.age(5, 310)), (10, 5), "restarted at 300");
    }
}
