//! Failure detection by the agent itself: who it believes alive, from
//! nothing but the peer updates it heard.
//!
//! **Rule.** Every peer of the roster starts alive, as if heard at tick 0.
//! Handling `Tick(now)`, after hearing that tick's updates, the agent
//! declares a live peer failed when it last heard it at `h` with
//! `now − h ≥ suspect_after`. A declared peer that is heard again rejoins
//! at the tick it is heard. With perfect links a live peer is heard at
//! every tick from `1 + delay` on, so a UAV whose last update was sent at
//! `T − 1` (a crash at `T`) is declared by every agent at exactly
//! `T + delay + suspect_after`; `delay < suspect_after` (checked with the
//! spec) keeps a live peer from being declared before its first update
//! can arrive.
//!
//! The belief is a pure function of what the agent heard, so it is the
//! same in every run mode; the world's ground truth stays separate.

use surveil_world::Tick;
use surveil_world::messages::UavId;

/// One agent's belief about its peers.
#[derive(Clone, Debug)]
pub struct Membership {
    me: UavId,
    suspect_after: Tick,
    /// Tick each roster member was last heard (0 before ever).
    heard_at: Vec<Tick>,
    alive: Vec<bool>,
    ever_heard: Vec<bool>,
    /// What changed at the tick being handled.
    changes: Changes,
}

/// What changed in one tick.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Changes {
    /// Declared failed now, sorted.
    pub declared: Vec<UavId>,
    /// Heard again after being declared, sorted.
    pub rejoined: Vec<UavId>,
    /// Heard for the first time, sorted.
    pub first_heard: Vec<UavId>,
}

impl Changes {
    /// Whether anything changed.
    pub fn any(&self) -> bool {
        !(self.declared.is_empty() && self.rejoined.is_empty() && self.first_heard.is_empty())
    }
}

impl Membership {
    /// UAV `me` in a roster of `roster` UAVs (ids `0..roster`).
    pub fn new(me: UavId, roster: usize, suspect_after: u32) -> Self {
        let mut ever_heard = vec![false; roster];
        if let Some(h) = ever_heard.get_mut(me as usize) {
            *h = true;
        }
        Self {
            me,
            suspect_after: suspect_after as Tick,
            heard_at: vec![0; roster],
            alive: vec![true; roster],
            ever_heard,
            changes: Changes::default(),
        }
    }

    /// Starts handling tick `now`: forgets the last tick's changes.
    pub fn begin(&mut self) {
        self.changes.declared.clear();
        self.changes.rejoined.clear();
        self.changes.first_heard.clear();
    }

    /// `from` was heard at `now`.
    pub fn heard(&mut self, from: UavId, now: Tick) {
        let i = from as usize;
        if from == self.me || i >= self.alive.len() {
            return;
        }
        self.heard_at[i] = self.heard_at[i].max(now);
        if !std::mem::replace(&mut self.ever_heard[i], true) {
            self.changes.first_heard.push(from);
        }
        if !std::mem::replace(&mut self.alive[i], true) {
            self.changes.rejoined.push(from);
        }
    }

    /// Ends hearing at `now`: declares the peers silent for too long and
    /// returns what changed during this tick.
    pub fn settle(&mut self, now: Tick) -> &Changes {
        for i in 0..self.alive.len() {
            if i != self.me as usize
                && self.alive[i]
                && now - self.heard_at[i] >= self.suspect_after
            {
                self.alive[i] = false;
                self.changes.declared.push(i as UavId);
            }
        }
        self.changes.rejoined.sort_unstable();
        self.changes.first_heard.sort_unstable();
        &self.changes
    }

    /// Whether `uav` is believed alive (the agent itself always is).
    pub fn is_alive(&self, uav: UavId) -> bool {
        uav == self.me || self.alive.get(uav as usize).copied().unwrap_or(false)
    }

    /// The last tick's changes.
    pub fn changes(&self) -> &Changes {
        &self.changes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// UAV 0 of 3 hears 1 and 2 every tick until 2 falls silent after
    /// its update heard at 40; `suspect_after = 10`.
    #[test]
    fn a_silent_peer_is_declared_exactly_suspect_after_ticks_later_and_rejoins() {
        let mut m = Membership::new(0, 3, 10);
        let mut declared_at = None;
        for now in 1..=60 {
            m.begin();
            m.heard(1, now);
            if now <= 40 || now == 55 {
                m.heard(2, now);
            }
            let c = m.settle(now).clone();
            if now == 1 {
                assert_eq!(c.first_heard, vec![1, 2]);
            }
            if c.declared == vec![2] {
                declared_at = Some(now);
            }
            assert!(m.is_alive(1) && m.is_alive(0));
            match now {
                50..55 => assert!(!m.is_alive(2), "tick {now}"),
                55 => assert_eq!(c.rejoined, vec![2]),
                _ => {}
            }
        }
        assert_eq!(declared_at, Some(50), "last heard at 40, plus 10");
        // Heard at 55, silent again: declared at 65, past this run.
        assert!(m.is_alive(2));
    }

    #[test]
    fn a_never_heard_peer_is_declared_at_suspect_after() {
        let mut m = Membership::new(1, 2, 4);
        for now in 1..4 {
            m.begin();
            assert!(!m.settle(now).any());
        }
        m.begin();
        assert_eq!(m.settle(4).declared, vec![0]);
        assert!(!m.is_alive(0) && m.is_alive(1));
    }
}
