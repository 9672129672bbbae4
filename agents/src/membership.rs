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
//! **`gossip`**, the swarm's evidence: heartbeat gossip (van Renesse,
//! Minsky & Hayden, *A Gossip-Style Failure Detection Service*, 1998; as
//! in Cassandra and Serf's gossip layer). Every update is a heartbeat, and
//! its digest says, by omission, which members its sender heard lately;
//! [`crate::gossip`] merges those by max into a freshness table, with the
//! radio hops `hops(x)` the freshest news took. The agent reads
//! `age(x) = now − 1 − delay − fresh(x) − (hops(x) − 1)(1 + delay)`: the
//! ticks since the latest update of `x` that *any* path it hears has
//! heard, less the latency of that path (news over `h` hops is at best
//! `(h − 1)(1 + delay)` ticks staler than a neighbour's), so 0 while `x`
//! is heard every tick, however far down a chain. Distance is not
//! silence: a peer at the end of a long chain is neither declared nor
//! flapping, and one that crashed there is declared `suspect_after`
//! ticks after its last news could have crossed the chain. A live peer
//! is declared when
//! - `age(x) ≥ window(x)` and the agent is *in touch*: some other peer it
//!   believes alive has `age ≤ ⌈suspect_after / 2⌉`, so the silence is
//!   the connected swarm's, not the agent's own (a peer that still hears
//!   `x` says so in its digest and the freshness moves on, which is what
//!   makes a suspicion refutable here); or
//! - it hears nobody (no peer in touch) and its channel could hardly have
//!   silenced every live peer that long (below); or
//! - `age(x) ≥ suspect_max`, in touch or not.
//!
//! **Hearing nobody.** An agent whose remaining peers all fell silent at
//! once cannot tell from its radio whether they crashed or it was cut
//! off: both look like total silence from one tick on, and no message
//! can reach it to say which. It weighs what it knows of its channel
//! ([`Silence`]: the loss model it is configured with, a radio's data
//! sheet, not what the channel did): the chance that the channel alone
//! kept every one of its `k` live peers from it for `q` ticks, `q` the
//! age of the freshest of them. Below [`ISOLATION_CHANCE`] the silence is
//! theirs and the agent declares as if in touch, so on perfect links a
//! crash of all its peers is declared at `T + delay + suspect_after`;
//! under a range limit or scheduled partitions, which can cut one UAV off
//! for any time, it waits `suspect_max` (Lifeguard's local health: an
//! agent that hears nobody suspects itself first). The trade-off: on
//! such a channel a survivor of a mass crash waits `suspect_max` too, and
//! on a channel whose losses are bounded an agent really cut off (a
//! hardware fault the scenario's model does not describe) declares
//! everyone after `suspect_after`, re-plans alone and rejoins when it
//! hears them again.
//!
//! **Not SWIM.** SWIM (Das, Gupta & Motivala 2002) and Lifeguard (Dadgar
//! et al. 2018, memberlist) probe one member at a time, ask others for
//! indirect probes, and let a suspected member refute with a higher
//! incarnation number; Lifeguard scales timeouts by a local health score
//! raised by unanswered probes and missing nacks, and shortens a
//! suspicion with each independent confirmation. Here nothing is probed
//! (every agent broadcasts every tick anyway), there are no incarnation
//! numbers (a heartbeat's tick orders news of a member, and a crashed
//! UAV never comes back), a suspicion is refuted by any fresher news of
//! the member, and the local health is read from the silence itself and
//! the channel's model instead of from missed acknowledgements.
//! (Memberlist has the same blind spot: with fewer than `SuspicionMult`
//! members left it expects no confirmation and declares at the shortest
//! timeout, and an isolated member of a larger cluster waits the longest.)
//!
//! `window(x)` is `suspect_after`, or with `adapt > 0` the larger of it
//! and `adapt ×` the longest silence of `x` that ended (was refuted) in
//! the last `ADAPT_MEMORY_FACTOR × suspect_max` ticks, at most
//! `suspect_max`: a link that went silent for a while and came back is
//! given that long again (the phi-accrual detector's idea, Hayashibara et
//! al. 2004, that a threshold should follow the inter-arrival times
//! observed in a recent window, in its simplest form). A
//! declared peer rejoins once its age is back within the in-touch bound.
//!
//! With perfect links a live peer is heard at every tick from `1 + delay`
//! on, and a UAV whose last update was sent at `T − 1` (a crash at `T`)
//! is declared by every agent at exactly `T + delay + suspect_after`
//! under both detectors, by a survivor of a mass crash too;
//! `delay < suspect_after` (checked with the spec) keeps a live peer from
//! being declared before its first update can arrive (the gossip starts
//! a member not heard yet `roster − 1` hops away, for one at the end of a
//! chain).
//!
//! The belief is a pure function of what the agent heard, so it is the
//! same in every run mode; the world's ground truth stays separate.

use surveil_world::Tick;
use surveil_world::comms::{CommsSpec, Detector};
use surveil_world::link::Silence;
use surveil_world::messages::UavId;

/// The adaptive window remembers a refuted silence for this many times
/// `suspect_max` ticks: 8, so that under a range channel whose silences
/// recur every few hundred ticks the window stays open between them, and
/// a partition that healed long ago no longer slows a crash's detection.
pub const ADAPT_MEMORY_FACTOR: Tick = 8;

/// An agent that hears nobody blames its peers, not its radio, once the
/// channel's chance of keeping every live peer from it that long
/// ([`Silence::chance`]) is below this: 10⁻⁶. Under 30 % independent loss
/// with two peers that is 6 ticks of silence (0.3¹² ≈ 5·10⁻⁷), so such a
/// survivor declares at `suspect_after` as on perfect links; under the
/// bursts of `experiments/links/burst.toml` (bad a fifth of the time, 5
/// ticks a spell) 10 ticks with four peers, about 25 with two; never
/// under a range limit or partitions.
pub const ISOLATION_CHANCE: f64 = 1e-6;

/// One agent's belief about its peers.
#[derive(Clone, Debug)]
pub struct Membership {
    me: UavId,
    detector: Detector,
    suspect_after: Tick,
    suspect_max: Tick,
    adapt: f64,
    delay: Tick,
    /// What the channel can do to the agent's own reception.
    silence: Silence,
    /// Tick each roster member was last heard directly (0 before ever):
    /// the `timeout` detector's evidence.
    heard_at: Vec<Tick>,
    alive: Vec<bool>,
    ever_heard: Vec<bool>,
    /// Per member, its age at the last settle (the gossip detector).
    age: Vec<Tick>,
    /// Per member, silences of it that ended lately, `(end, length)`: of
    /// those ended in the last `ADAPT_MEMORY_FACTOR × suspect_max` ticks,
    /// each one no later one is as long as (a sliding maximum: the front is
    /// the longest, read in O(1) where the list can hold hundreds on a
    /// flapping chain).
    refuted: Vec<Refuted>,
    /// What changed at the tick being handled.
    changes: Changes,
}

/// Silences of one member that ended lately, `(end, length)`, as a
/// sliding maximum: only entries no later one is as long as are kept, so
/// the front is the longest of those not expired, read in O(1) (a peer
/// flapping on a chain ends hundreds of silences in the memory's span).
#[derive(Clone, Debug, Default)]
struct Refuted(std::collections::VecDeque<(Tick, Tick)>);

impl Refuted {
    /// A silence of `length` ended at `end` (ends come in order).
    fn push(&mut self, end: Tick, length: Tick) {
        while self.0.back().is_some_and(|&(_, s)| s <= length) {
            self.0.pop_back();
        }
        self.0.push_back((end, length));
    }

    /// Forgets the silences ended `memory` or more ticks before `now`.
    fn expire(&mut self, now: Tick, memory: Tick) {
        while self.0.front().is_some_and(|&(end, _)| now - end >= memory) {
            self.0.pop_front();
        }
    }

    /// The longest silence remembered (0: none).
    fn longest(&self) -> Tick {
        self.0.front().map_or(0, |&(_, s)| s)
    }

    fn clear(&mut self) {
        self.0.clear();
    }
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
            silence: Silence::of(comms),
            heard_at: vec![0; roster],
            alive: vec![true; roster],
            ever_heard,
            age: vec![0; roster],
            refuted: vec![Default::default(); roster],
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

    /// Ends hearing at `now`, `fresh` and `hops` being the gossip's
    /// freshness and the hops its news took ([`crate::gossip::Gossip::fresh`],
    /// [`crate::gossip::Gossip::hops`]; the `timeout` detector ignores
    /// them): declares and takes back peers, and returns what changed
    /// during this tick.
    pub fn settle(&mut self, now: Tick, fresh: &[Tick], hops: &[u8]) -> &Changes {
        match self.detector {
            Detector::Timeout => self.settle_timeout(now),
            Detector::Gossip => self.settle_gossip(now, fresh, hops),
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

    fn settle_gossip(&mut self, now: Tick, fresh: &[Tick], hops: &[u8]) {
        let me = self.me as usize;
        let due = now - 1 - self.delay;
        let hop = 1 + self.delay;
        let touch = self.in_touch_age();
        let memory = ADAPT_MEMORY_FACTOR * self.suspect_max;
        for (i, &f) in fresh.iter().enumerate().take(self.alive.len()) {
            if i == me {
                continue;
            }
            let far = (hops.get(i).copied().unwrap_or(1).max(1) as Tick - 1) * hop;
            let age = (due - f - far).max(0);
            let before = std::mem::replace(&mut self.age[i], age);
            let r = &mut self.refuted[i];
            if age < before && before >= touch {
                r.push(now, before);
            }
            r.expire(now, memory);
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
        // Nobody in touch: the silence of all is theirs only when the
        // channel could hardly have made it (see the module notes).
        let lone = near == 0 && alive > 0 && {
            let quiet = (0..self.alive.len())
                .filter(|&j| live(j))
                .map(|j| self.age[j])
                .min()
                .unwrap_or(0);
            self.silence.chance(alive, quiet) < ISOLATION_CHANCE
        };
        for i in (0..self.alive.len()).filter(|&i| i != me) {
            let age = self.age[i];
            if self.alive[i] {
                let near_others = near - (age <= touch) as usize;
                let in_touch = near_others > 0 || lone;
                // (The window is never below `suspect_after`: younger ages
                // skip reading it.)
                let due = in_touch && age >= self.suspect_after && age >= self.window(i);
                if due || age >= self.suspect_max {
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
        let longest = self.refuted[i].longest();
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
