//! Failure detection by the agent itself: who it believes alive, from
//! nothing but the peer updates it heard. Two detectors
//! (`[comms] detector`):
//!
//! **`timeout`**, one agent's own silence. Every peer starts alive, as if
//! heard at tick 0. Handling `Tick(now)`, after hearing that tick's
//! updates, the agent declares a live peer failed when it last heard it
//! directly at `h` with `now − h ≥ suspect_after`, and takes it back when
//! it hears it again. A lossy link alone makes a live peer look dead.
//!
//! **`gossip`**, the swarm's evidence. The agent reads the freshness of
//! [`crate::gossip`]: `age(x) = now − 1 − delay − fresh(x)`, ticks since
//! the latest update of `x` that *any* path it hears has heard, 0 while
//! `x` is heard every tick. A live peer is declared when
//! - `age(x) ≥ window(x)` and the agent is *in touch*: some other peer it
//!   believes alive has `age ≤ ⌈suspect_after / 2⌉`, so the silence is
//!   the connected swarm's, not the agent's own (SWIM's suspicion that
//!   others can refute: a peer that hears `x` says so in its digest and
//!   the freshness moves on), or it believes no other peer alive (nobody
//!   could confirm, as memberlist expects no confirmation then); or
//! - `age(x) ≥ suspect_max`, in touch or not (Lifeguard's local health:
//!   an agent that hears nobody waits longer before it declares anyone).
//!
//! `window(x)` is `suspect_after`, or with `adapt > 0` the larger of it
//! and `adapt ×` the longest silence of `x` that ended (was refuted) in
//! the last `ADAPT_MEMORY_FACTOR × suspect_max` ticks, at most
//! `suspect_max`: a link that went silent for a while and came back is
//! given that long again (the phi-accrual idea, that a threshold should
//! follow the observed inter-arrival times, in its simplest form). A
//! declared peer rejoins once its age is back within the in-touch bound.
//!
//! With perfect links a live peer is heard at every tick from `1 + delay`
//! on, and a UAV whose last update was sent at `T − 1` (a crash at `T`)
//! is declared by every agent at exactly `T + delay + suspect_after`
//! under both detectors; `delay < suspect_after` (checked with the spec)
//! keeps a live peer from being declared before its first update can
//! arrive.
//!
//! The belief is a pure function of what the agent heard, so it is the
//! same in every run mode; the world's ground truth stays separate.

use surveil_world::Tick;
use surveil_world::comms::{CommsSpec, Detector};
use surveil_world::messages::UavId;

/// The adaptive window remembers a refuted silence for this many times
/// `suspect_max` ticks: 8, so that under a range channel whose silences
/// recur every few hundred ticks the window stays open between them, and
/// a partition that healed long ago no longer slows a crash's detection.
pub const ADAPT_MEMORY_FACTOR: Tick = 8;

/// One agent's belief about its peers.
#[derive(Clone, Debug)]
pub struct Membership {
    me: UavId,
    detector: Detector,
    suspect_after: Tick,
    suspect_max: Tick,
    adapt: f64,
    delay: Tick,
    /// Tick each roster member was last heard directly (0 before ever):
    /// the `timeout` detector's evidence.
    heard_at: Vec<Tick>,
    alive: Vec<bool>,
    ever_heard: Vec<bool>,
    /// Per member, its age at the last settle (the gossip detector).
    age: Vec<Tick>,
    /// Per member, silences of it that ended lately: `(end, length)`.
    refuted: Vec<Vec<(Tick, Tick)>>,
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
    pub fn new(me: UavId, roster: usize, comms: &CommsSpec) -> Self {
        let mut ever_heard = vec![false; roster];
        if let Some(h) = ever_heard.get_mut(me as usize) {
            *h = true;
        }
        Self {
            me,
            detector: comms.detector,
            suspect_after: comms.suspect_after as Tick,
            suspect_max: comms.suspect_max() as Tick,
            adapt: comms.adapt,
            delay: comms.delay as Tick,
            heard_at: vec![0; roster],
            alive: vec![true; roster],
            ever_heard,
            age: vec![0; roster],
            refuted: vec![vec![]; roster],
            changes: Changes::default(),
        }
    }

    /// Believes `uavs` down from the start (spares on the ground, which
    /// say nothing until they launch): each joins, as a rejoining member,
    /// when it is first heard.
    pub fn start_down(&mut self, uavs: impl IntoIterator<Item = UavId>) {
        for u in uavs {
            if u != self.me
                && let Some(a) = self.alive.get_mut(u as usize)
            {
                *a = false;
            }
        }
    }

    /// Takes `uav`'s ended silences as no evidence about its link (it was
    /// on the ground, [`crate::endurance`]): they widen no window.
    pub fn excuse(&mut self, uav: UavId) {
        if let Some(r) = self.refuted.get_mut(uav as usize) {
            r.clear();
        }
    }

    /// Starts handling tick `now`: forgets the last tick's changes.
    pub fn begin(&mut self) {
        self.changes.declared.clear();
        self.changes.rejoined.clear();
        self.changes.first_heard.clear();
    }

    /// `from`'s own update was heard at `now`.
    pub fn heard(&mut self, from: UavId, now: Tick) {
        let i = from as usize;
        if from == self.me || i >= self.alive.len() {
            return;
        }
        self.heard_at[i] = self.heard_at[i].max(now);
        if self.detector == Detector::Timeout {
            if !std::mem::replace(&mut self.ever_heard[i], true) {
                self.changes.first_heard.push(from);
            }
            if !std::mem::replace(&mut self.alive[i], true) {
                self.changes.rejoined.push(from);
            }
        }
    }

    /// The in-touch bound: a peer this fresh shows the agent is connected.
    pub fn in_touch_age(&self) -> Tick {
        (self.suspect_after + 1) / 2
    }

    /// Ends hearing at `now`, `fresh` being the gossip's freshness
    /// ([`crate::gossip::Gossip::fresh`]; the `timeout` detector ignores
    /// it): declares and takes back peers, and returns what changed
    /// during this tick.
    pub fn settle(&mut self, now: Tick, fresh: &[Tick]) -> &Changes {
        match self.detector {
            Detector::Timeout => self.settle_timeout(now),
            Detector::Gossip => self.settle_gossip(now, fresh),
        }
        self.changes.rejoined.sort_unstable();
        self.changes.first_heard.sort_unstable();
        &self.changes
    }

    fn settle_timeout(&mut self, now: Tick) {
        for i in 0..self.alive.len() {
            if i != self.me as usize
                && self.alive[i]
                && now - self.heard_at[i] >= self.suspect_after
            {
                self.alive[i] = false;
                self.changes.declared.push(i as UavId);
            }
        }
    }

    fn settle_gossip(&mut self, now: Tick, fresh: &[Tick]) {
        let me = self.me as usize;
        let due = now - 1 - self.delay;
        let touch = self.in_touch_age();
        let memory = ADAPT_MEMORY_FACTOR * self.suspect_max;
        for (i, &f) in fresh.iter().enumerate().take(self.alive.len()) {
            if i == me {
                continue;
            }
            let age = (due - f).max(0);
            let before = std::mem::replace(&mut self.age[i], age);
            let r = &mut self.refuted[i];
            if age < before && before >= touch {
                r.push((now, before));
            }
            if r.first().is_some_and(|&(end, _)| now - end >= memory) {
                r.retain(|&(end, _)| now - end < memory);
            }
            if f >= 0 && !std::mem::replace(&mut self.ever_heard[i], true) {
                self.changes.first_heard.push(i as UavId);
            }
        }
        // Counted once, before this tick's changes: peers believed alive,
        // and of those the ones in touch.
        let live = |j: usize| j != me && self.alive[j];
        let alive = (0..self.alive.len()).filter(|&j| live(j)).count();
        let near = (0..self.alive.len())
            .filter(|&j| live(j) && self.age[j] <= touch)
            .count();
        for i in (0..self.alive.len()).filter(|&i| i != me) {
            let age = self.age[i];
            if self.alive[i] {
                let near_others = near - (age <= touch) as usize;
                let in_touch = alive == 1 || near_others > 0;
                if (in_touch && age >= self.window(i)) || age >= self.suspect_max {
                    self.alive[i] = false;
                    self.changes.declared.push(i as UavId);
                }
            } else if age <= touch && self.ever_heard[i] {
                // (A peer declared after it was heard, or believed down
                // from the start and heard now: never on no news at all.)
                self.alive[i] = true;
                self.changes.rejoined.push(i as UavId);
            }
        }
    }

    /// The gossip detector's window for member `i` (see the module notes).
    fn window(&self, i: usize) -> Tick {
        let longest = self.refuted[i].iter().map(|&(_, s)| s).max().unwrap_or(0);
        let adaptive = (self.adapt * longest as f64).ceil() as Tick;
        adaptive.clamp(self.suspect_after, self.suspect_max)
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
#[path = "membership_tests.rs"]
mod tests;
