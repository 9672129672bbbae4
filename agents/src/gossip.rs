//! What an agent knows of everyone's updates beyond its own links, and
//! what it passes on: the digest and the records of a peer update's
//! [`Gossip`](surveil_world::messages::Gossip).
//!
//! **Freshness.** `fresh[x]` is the latest tick `x` is known to have sent
//! an update, by any path the agent heard: its own update heard directly,
//! a record of it relayed, or a peer's digest, which says the peer knew
//! `x` alive at `t − 1 − delay − age` (at `t − 1 − delay` when `x` is not
//! listed). Merging is a max, so news heard twice or late changes nothing
//! and the value never runs ahead of the truth: a crashed UAV's freshness
//! stops at its last update in every agent that hears any path to it.
//! This is the heartbeat table of gossip failure detectors (van Renesse
//! et al. 1998, Cassandra, Serf), the detector of [`crate::membership`]
//! reads it.
//!
//! **Digest.** An update lists only the exceptions: members whose
//! freshness is older than `t − 1 − delay` or whose records of the last
//! `window` ticks (up to their freshness) the sender lacks, with a bit
//! mask of those, and the hops their news took. On perfect links it is
//! empty but for failed members, and those leave it `2 · suspect_max +
//! (roster − 1)(1 + delay)` ticks after their last update (never where
//! the channel can cut the swarm apart: see [`Forget`]).
//!
//! **Relaying.** A peer that hears a digest sends, in its next update,
//! the records it holds that the digest says are missing: the masked
//! ticks, and the ticks after the sender's freshness up to the one after
//! the sender's latest due tick. Its own records always (a re-send);
//! another's (a relay) if it is one of about [`RELAYS`] peers the record
//! is due from at this tick, chosen by a hash of the record and the tick
//! among the peers it believes alive, so that in a large swarm a lost
//! record is not sent again by every peer that heard it (updates are
//! broadcast: one relay serves every peer that lacks it), and a record
//! still missing at the next digest is due from others. A record carries the origin's pose and sightings; the
//! receiver merges them by max (idempotent), keeps them for `window`
//! ticks and answers others with them in turn. So a sighting crosses a
//! working link one tick after the link hears a digest that lacks it:
//! along a path of links that work both ways it reaches every agent, one
//! hop a tick while the path holds (its records are asked for as long as
//! they are missing within the window). Records are kept only when the
//! links can lose something and relaying is on.

mod forget;
mod wanted;

use forget::Forget;
use surveil_world::comms::{CommsSpec, Detector};
use surveil_world::grid::CellId;
use surveil_world::messages::{Gossip as GossipMsg, PeerUpdate, Record, Stale, UavId};
use surveil_world::rng::hash_key;
use surveil_world::{Pose, Tick};
use wanted::Wanted;

/// About how many peers relay one missing record at a tick: 4, every
/// peer in a swarm of up to five (where every copy counts), a fraction
/// `4 / (m − 1)` of them in a larger one. With 30 % loss on every link
/// one of them reaches a given peer with probability `1 − 0.3⁴ ≈ 0.99`.
pub const RELAYS: usize = 4;

/// One update's own part, kept to re-send or relay.
#[derive(Clone, Debug, PartialEq)]
struct Held {
    t: Tick,
    pose: Pose,
    seen: Vec<CellId>,
    passed: Vec<CellId>,
    /// When this agent last sent it (`Tick::MIN`: never).
    sent: Tick,
}

/// One origin's records kept, slot `t mod len` for tick `t`. Slots are
/// allocated as ticks reach them, so memory follows the ticks a run has
/// had (its traffic), not the span a long `delay` asks for: a 100-tick run
/// with `delay = 999999` holds 100 slots an origin, not two million.
#[derive(Clone, Debug)]
struct Ring {
    len: usize,
    slots: Vec<Option<Held>>,
}

impl Ring {
    fn new(len: usize) -> Self {
        Self { len, slots: vec![] }
    }

    fn index(&self, t: Tick) -> usize {
        t.rem_euclid(self.len as Tick) as usize
    }

    #[cfg(test)]
    fn get(&self, t: Tick) -> Option<&Held> {
        let slot = self.slots.get(self.index(t))?;
        slot.as_ref().filter(|h| h.t == t)
    }

    fn get_mut(&mut self, t: Tick) -> Option<&mut Held> {
        let i = self.index(t);
        let slot = self.slots.get_mut(i)?;
        slot.as_mut().filter(|h| h.t == t)
    }

    /// The slot of tick `t`, allocated (empty) if no tick reached it yet.
    fn slot(&mut self, t: Tick) -> &mut Option<Held> {
        let i = self.index(t);
        if i >= self.slots.len() {
            self.slots.resize(i + 1, None);
        }
        &mut self.slots[i]
    }
}

/// One agent's gossip state.
#[derive(Clone, Debug)]
pub struct Gossip {
    me: UavId,
    delay: Tick,
    window: Tick,
    /// Digests are sent (and merged): with the gossip detector or relaying.
    digests: bool,
    /// Records are kept, asked for and answered.
    relay: bool,
    /// Where the channel cannot cut the swarm apart, the ages past which
    /// a member left out of a digest is no longer taken as vouched for,
    /// and past which the agent leaves it out of its own ([`Forget`]).
    forget: Option<Forget>,
    fresh: Vec<Tick>,
    /// `hops[x]`: radio hops the news of `fresh[x]` travelled, the fewest
    /// among equally fresh news (1: heard from `x` itself). Before any
    /// news, `roster − 1`: a member not heard yet may be at the far end of
    /// a chain through every other.
    hops: Vec<u8>,
    /// `held[x]`: the records of `x` kept, slot `t mod len` for tick `t`.
    held: Vec<Ring>,
    /// Records asked for by the digests heard now: per origin, bit `k`
    /// for tick `base + k` (`base`: 64 before the due tick of the first
    /// digest heard, so one tick's digests fit), and the asks outside
    /// those ticks (updates heard late), as `(origin, tick)`.
    wanted: Wanted,
    /// The asks of this tick listed, a buffer kept between ticks.
    asks: Vec<(UavId, Tick)>,
    /// Per member, for the digests of one tick of sending: how many heard
    /// updates listed it, and the best news they gave (tick, hops).
    listed: Vec<(u32, Tick, u8)>,
}

impl Gossip {
    /// UAV `me` in a roster of `roster` with links `comms`. Everyone
    /// starts as if heard at tick 0 (an update of tick `−1 − delay`), as
    /// far as a member can be (`roster − 1` hops), so that a live member
    /// at the end of a long chain is not declared before its first news
    /// can arrive, and one that never sends at all is declared
    /// `(roster − 2)(1 + delay)` ticks after one heard from the start.
    pub fn new(me: UavId, roster: usize, comms: &CommsSpec) -> Self {
        let relay = comms.relay && !comms.is_lossless();
        let delay = comms.delay as Tick;
        let window = comms.window as Tick;
        let ring = (Self::span(delay, window) + 1) as usize;
        Self {
            me,
            delay,
            window,
            digests: relay || comms.detector == Detector::Gossip,
            relay,
            forget: Forget::of(comms, roster),
            fresh: vec![-1 - delay; roster],
            hops: vec![roster.saturating_sub(1).clamp(1, u8::MAX as usize) as u8; roster],
            held: vec![Ring::new(ring); if relay { roster } else { 0 }],
            wanted: Wanted::new(if relay { roster } else { 0 }),
            asks: vec![],
            listed: vec![(0, Tick::MIN, u8::MAX); roster],
        }
    }

    /// Ticks of records kept behind the latest due one: a digest heard at
    /// `now + 1` is of `now − delay` at the latest and asks for ticks down
    /// to `now − 1 − 2·delay − (window − 1)`.
    fn span(delay: Tick, window: Tick) -> Tick {
        2 * (1 + delay) + window
    }

    /// The freshest tick each roster member is known to have sent.
    pub fn fresh(&self) -> &[Tick] {
        &self.fresh
    }

    /// The hops the news of each member's freshest tick travelled.
    pub fn hops(&self) -> &[u8] {
        &self.hops
    }

    /// News that `x` sent at `t`, over `hops` hops: fresher news wins, and
    /// of equally fresh news the shorter path. Nothing is sent before tick
    /// 0: a digest's vouching for the start (`t < 0`) is no news.
    fn news(&mut self, x: usize, t: Tick, hops: u8) {
        let (Some(f), Some(h)) = (self.fresh.get_mut(x), self.hops.get_mut(x)) else {
            return;
        };
        if t < 0 {
            return;
        }
        if t > *f {
            (*f, *h) = (t, hops);
        } else if t == *f {
            *h = (*h).min(hops);
        }
    }

    /// Merges the updates heard at `now` (in `(t, sender)` order, as the
    /// radio hands them out) and calls `record(origin, tick, record)` for
    /// every relayed record they carry, for the agent to merge.
    pub fn hear(
        &mut self,
        updates: &[std::sync::Arc<PeerUpdate>],
        mut record: impl FnMut(UavId, Tick, &Record),
    ) {
        let mut rest = updates;
        while let Some(first) = rest.first() {
            let n = rest.iter().take_while(|u| u.t == first.t).count();
            let (batch, tail) = rest.split_at(n);
            self.hear_batch(batch);
            rest = tail;
        }
        for u in updates {
            for r in &u.gossip.records {
                let t = u.t - r.back as Tick;
                // The carrier's digest, merged above, vouched at least
                // this fresh (it holds the record) and over the hops the
                // news really took; a record is never fresher, and does
                // not shorten the path (it travelled behind the news).
                let o = r.origin as usize;
                if self.fresh.get(o).is_some_and(|&f| t > f) {
                    self.news(o, t, 2);
                }
                self.keep(r.origin, t, r.pose, &r.seen, &r.passed);
                record(r.origin, t, r);
            }
        }
    }

    /// Updates all sent at one tick `s`: each sender is fresh at `s`, and
    /// vouches for every member it does not list at `s − 1 − delay`.
    fn hear_batch(&mut self, batch: &[std::sync::Arc<PeerUpdate>]) {
        let s = batch[0].t;
        let vouched = s - 1 - self.delay;
        let m = self.fresh.len();
        for u in batch {
            self.news(u.from as usize, u.t, 1);
            self.keep(u.from, u.t, u.pose, &u.seen, &u.passed);
            if !self.digests {
                continue;
            }
            // A sender does not vouch for itself (it is fresh at `s`).
            if let Some(l) = self.listed.get_mut(u.from as usize) {
                l.0 += 1;
            }
            for e in &u.gossip.stale {
                let Some(l) = self.listed.get_mut(e.uav as usize) else {
                    continue;
                };
                let known = (vouched - e.age as Tick, e.hops.saturating_add(1));
                *l = (l.0 + 1, l.1, l.2);
                if known.0 > l.1 || (known.0 == l.1 && known.1 < l.2) {
                    (l.1, l.2) = known;
                }
                if self.relay && e.uav != u.from {
                    self.ask(e, u.t);
                }
            }
        }
        if !self.digests {
            return;
        }
        for x in 0..m {
            let (count, best, hops) =
                std::mem::replace(&mut self.listed[x], (0, Tick::MIN, u8::MAX));
            if x == self.me as usize {
                continue;
            }
            // A voucher heard `x` itself: two hops from here; a member
            // long forgotten here is left out for that reason too.
            let vouchers = batch.len() as u32 - count;
            let trusted = self
                .forget
                .is_none_or(|f| vouched - self.fresh[x] <= f.trust);
            if vouchers > 0 && trusted {
                self.news(x, vouched, 2);
            } else if best > Tick::MIN {
                self.news(x, best, hops);
            }
        }
    }

    /// The records a digest entry of an update sent at `s` asks for: the
    /// ticks its mask says are missing, and those after its freshness up
    /// to the one after its due tick.
    fn ask(&mut self, e: &Stale, s: Tick) {
        let due = s - 1 - self.delay;
        let known = due - e.age as Tick;
        let bits = self.window.min(64) as u32;
        let gaps = if bits == 64 {
            e.gaps
        } else {
            e.gaps & ((1u64 << bits) - 1)
        };
        let oldest = (due - self.window + 1).max(0);
        self.wanted
            .ask(e.uav, due, gaps, (known + 1).max(oldest), due + 1);
    }

    #[cfg(test)]
    fn held(&self, origin: usize, t: Tick) -> Option<&Held> {
        self.held.get(origin)?.get(t)
    }

    fn keep(&mut self, origin: UavId, t: Tick, pose: Pose, seen: &[CellId], passed: &[CellId]) {
        let Some(ring) = self.held.get_mut(origin as usize) else {
            return;
        };
        if t < 0 {
            return;
        }
        let slot = ring.slot(t);
        match slot {
            // An older tick's slot: its buffers are reused.
            Some(h) if h.t < t => {
                (h.t, h.pose, h.sent) = (t, pose, Tick::MIN);
                h.seen.clear();
                h.seen.extend_from_slice(seen);
                h.passed.clear();
                h.passed.extend_from_slice(passed);
            }
            Some(_) => {}
            None => {
                *slot = Some(Held {
                    t,
                    pose,
                    seen: seen.to_vec(),
                    passed: passed.to_vec(),
                    sent: Tick::MIN,
                })
            }
        }
    }

    /// Keeps the agent's own update of `t`, to re-send.
    pub fn keep_own(&mut self, t: Tick, pose: Pose, seen: &[CellId], passed: &[CellId]) {
        self.keep(self.me, t, pose, seen, passed);
        if let Some(f) = self.fresh.get_mut(self.me as usize) {
            *f = t;
        }
        if let Some(h) = self.hops.get_mut(self.me as usize) {
            *h = 0;
        }
    }

    /// The gossip of the update sent at `now` by an agent that believes
    /// `peers` peers alive: the digest, and the records asked for by the
    /// digests heard at `now` that are due from it ([`RELAYS`]; one sent
    /// lately to answer the same want is not sent again before the want
    /// could show it).
    pub fn outgoing(&mut self, now: Tick, peers: usize) -> GossipMsg {
        let mut out = GossipMsg::default();
        if !self.digests {
            return out;
        }
        out.stale.reserve(self.fresh.len());
        let due = now - 1 - self.delay;
        for (x, &f) in self.fresh.iter().enumerate() {
            if x == self.me as usize {
                continue;
            }
            let age = (due - f).max(0);
            if self.forget.is_some_and(|g| age > g.leave) {
                continue;
            }
            let gaps = self.gaps(x, due, f);
            if age > 0 || gaps != 0 {
                out.stale.push(Stale {
                    uav: x as UavId,
                    age: age.min(u32::MAX as Tick) as u32,
                    gaps,
                    hops: self.hops[x],
                });
            }
        }
        // A record sent at `k` shows in the digests heard from
        // `k + 2 + 2·delay` on; asked for before, it is not sent again.
        let round_trip = 1 + 2 * self.delay;
        let oldest = now - Self::span(self.delay, self.window);
        let share = RELAYS as f64 / peers.max(1) as f64;
        let me = self.me;
        let due_here = |o: UavId, t: Tick| {
            if o == me || share >= 1.0 {
                return true;
            }
            let key = [o as u64, t as u64, now as u64, me as u64];
            let draw = (hash_key(0x004E_1A75, &key) >> 11) as f64 / (1u64 << 53) as f64;
            draw < share
        };
        // Records kept are of the window and no fresher than the news of
        // their origin: other asks find nothing here.
        let fresh = &self.fresh;
        let mut asks = std::mem::take(&mut self.asks);
        self.wanted.asks_within(
            |o| (oldest, fresh.get(o as usize).map_or(Tick::MIN, |&f| f)),
            &mut asks,
        );
        for &(o, t) in &asks {
            let Some(ring) = self.held.get_mut(o as usize) else {
                continue;
            };
            let Some(h) = ring.get_mut(t) else {
                continue;
            };
            if (h.sent != Tick::MIN && now - h.sent <= round_trip) || !due_here(o, t) {
                continue;
            }
            h.sent = now;
            out.records.push(Record {
                origin: o,
                back: (now - t) as u32,
                pose: h.pose,
                seen: h.seen.clone(),
                passed: h.passed.clone(),
            });
        }
        self.wanted.clear();
        self.asks = asks;
        out
    }

    /// Bit `i`: the record of `x` at `due − i` is missing, `x` being known
    /// alive then (no later than `fresh`).
    fn gaps(&self, x: usize, due: Tick, fresh: Tick) -> u64 {
        let Some(ring) = self.held.get(x) else {
            return 0;
        };
        let mut gaps = 0;
        // Ticks after `fresh` are not missing (not known to exist).
        let first = (due - fresh).max(0);
        let last = self.window.min(64).min(due + 1);
        if first >= last {
            return 0;
        }
        // Slot of `due − i`, stepped down instead of divided for each tick.
        let mut slot = ring.index(due - first);
        for i in first..last {
            let t = due - i;
            let held = ring.slots.get(slot).and_then(Option::as_ref);
            if held.is_none_or(|h| h.t != t) {
                gaps |= 1 << i;
            }
            slot = slot.checked_sub(1).unwrap_or(ring.len - 1);
        }
        gaps
    }
}

#[cfg(test)]
#[path = "gossip_tests.rs"]
mod tests;
