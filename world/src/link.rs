//! How a link between two agents decides, per message, whether it is
//! heard: the models a scenario's `[comms]` names ([`crate::comms`]).
//!
//! Every decision is a pure function of the scenario seed, the trial, the
//! sender, the receiver and the tick the message was sent (plus, for the
//! range model, where the two UAVs are), so the receiving side of every
//! transport drops exactly the same messages in every run mode:
//! - a scheduled **partition** cuts every message between UAVs of
//!   different groups sent during its window ([`cut`]);
//! - **iid**: lost with probability `rate`, one draw per message;
//! - **burst**: a Gilbert–Elliott chain per directed link, one step per
//!   tick, lost with `rate_bad` in the bad state and `rate_good` in the
//!   good one ([`burst_bad`] is the chain as a pure function of the tick;
//!   [`Links`] caches each link's state so that the usual in-order
//!   questions cost one step each);
//! - **range**: heard when the sender (at the pose its update gives) and
//!   the receiver (where it is at the tick it hears) are at most `range`
//!   apart.
//!
//! [`Silence`] says how likely each model is to keep a receiver from
//! hearing anyone for a run of ticks: the evidence an agent that hears
//! nobody weighs before it blames its peers rather than its radio.
//!
//! Draws come from a keyed hash of `(seed, trial, Purpose::Link, what,
//! from, to, tick)` rather than a `ChaCha8Rng` stream: a link is asked
//! about arbitrary ticks by whichever side evaluates it, and a hash gives
//! random access at the cost of one mix per key word.

use crate::age_map::Tick;
use crate::comms::{CommsSpec, LossModel, Partition};
use crate::geometry::Point;
use crate::messages::UavId;
use crate::rng::{Purpose, hash_key};
use std::collections::BTreeMap;

/// What a draw decides; part of its key so that the draws of one message
/// never coincide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Draw {
    /// Whether the message is lost (iid, or burst in its current state).
    Loss = 1,
    /// The burst chain's step into this tick.
    Step = 2,
    /// The burst chain's state at tick 0.
    Start = 3,
}

/// Uniform in `[0, 1)` (53 bits), keyed by everything that identifies one
/// decision of one directed link.
pub fn draw(seed: u64, trial: u64, from: UavId, to: UavId, t: Tick, what: Draw) -> f64 {
    let key = [
        trial,
        Purpose::Link as u64,
        what as u64,
        from as u64,
        to as u64,
        t as u64,
    ];
    (hash_key(seed, &key) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Whether a scheduled partition cuts `from → to` for a message sent at
/// `t`: some window `from..to` holds `t` and the two UAVs are not in one
/// group (a UAV in no group is cut off from everyone).
pub fn cut(partitions: &[Partition], from: UavId, to: UavId, t: Tick) -> bool {
    partitions.iter().any(|p| {
        (p.from..p.to).contains(&t)
            && !p
                .groups
                .iter()
                .any(|g| g.contains(&from) && g.contains(&to))
    })
}

/// Parameters of one Gilbert–Elliott chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burst {
    pub p_enter: f64,
    pub p_exit: f64,
}

impl Burst {
    /// The state at tick 0: bad with the stationary probability
    /// `p_enter / (p_enter + p_exit)`, so a link is no likelier to start
    /// good than to be good later (good when both are 0: nothing moves).
    fn start(&self, seed: u64, trial: u64, from: UavId, to: UavId) -> bool {
        let sum = self.p_enter + self.p_exit;
        sum > 0.0 && draw(seed, trial, from, to, 0, Draw::Start) < self.p_enter / sum
    }

    /// The state at `t` from the state at `t - 1`.
    fn step(&self, bad: bool, seed: u64, trial: u64, from: UavId, to: UavId, t: Tick) -> bool {
        let u = draw(seed, trial, from, to, t, Draw::Step);
        if bad {
            u >= self.p_exit
        } else {
            u < self.p_enter
        }
    }
}

/// Whether the burst chain of `from → to` is in its bad state at tick
/// `t` (`t < 0` as at 0): the chain iterated from tick 0, `O(t)`. The
/// definition [`Links`] caches.
pub fn burst_bad(seed: u64, trial: u64, from: UavId, to: UavId, t: Tick, b: Burst) -> bool {
    let mut bad = b.start(seed, trial, from, to);
    for k in 1..=t {
        bad = b.step(bad, seed, trial, from, to, k);
    }
    bad
}

/// The links into or out of one agent, as the scenario's `[comms]` makes
/// them: [`Links::heard`] answers per message, caching each directed
/// link's burst state at the last tick asked.
#[derive(Clone, Debug)]
pub struct Links {
    seed: u64,
    trial: u64,
    spec: CommsSpec,
    /// Per directed link: the last tick asked and the chain state there.
    chains: BTreeMap<(UavId, UavId), (Tick, bool)>,
}

impl Links {
    pub fn new(spec: &CommsSpec, seed: u64, trial: u64) -> Self {
        Self {
            seed,
            trial,
            spec: spec.clone(),
            chains: BTreeMap::new(),
        }
    }

    /// Ticks a delivered message is late.
    pub fn delay(&self) -> u32 {
        self.spec.delay
    }

    /// Whether `to` hears the message `from` sent at `t`, `from` being at
    /// `sender` (as its message says) and `to` at `receiver` when it
    /// hears it.
    pub fn heard(
        &mut self,
        from: UavId,
        to: UavId,
        t: Tick,
        sender: Point,
        receiver: Point,
    ) -> bool {
        if cut(&self.spec.partitions, from, to, t) {
            return false;
        }
        let (seed, trial) = (self.seed, self.trial);
        match self.spec.loss {
            LossModel::None {} => true,
            LossModel::Iid { rate } => draw(seed, trial, from, to, t, Draw::Loss) >= rate,
            LossModel::Burst {
                p_enter,
                p_exit,
                rate_bad,
                rate_good,
            } => {
                let bad = self.burst_state(from, to, t, Burst { p_enter, p_exit });
                let rate = if bad { rate_bad } else { rate_good };
                draw(seed, trial, from, to, t, Draw::Loss) >= rate
            }
            LossModel::Range { range } => sender.dist(receiver) <= range,
        }
    }

    /// Whether the topology lets `from` reach `to` with the message sent
    /// at `t` (positions as in [`Links::heard`]): no partition cuts it and,
    /// under a range limit, the two are within range. The iid and burst
    /// models' draws are left aside: they are noise on a link that exists,
    /// which a detector is there to ride out, not a missing link (the
    /// referee's notion of a radio path, [`crate::reach`]).
    pub fn joins(&self, from: UavId, to: UavId, t: Tick, sender: Point, receiver: Point) -> bool {
        if cut(&self.spec.partitions, from, to, t) {
            return false;
        }
        match self.spec.loss {
            LossModel::Range { range } => sender.dist(receiver) <= range,
            _ => true,
        }
    }

    /// [`burst_bad`] with the chain advanced from its cached tick (from
    /// tick 0 again if asked about an earlier tick), so that the answer
    /// never depends on what was asked before.
    fn burst_state(&mut self, from: UavId, to: UavId, t: Tick, b: Burst) -> bool {
        let (seed, trial) = (self.seed, self.trial);
        let t = t.max(0);
        let (mut at, mut bad) = match self.chains.get(&(from, to)) {
            Some(&(k, s)) if k <= t => (k, s),
            _ => (0, b.start(seed, trial, from, to)),
        };
        while at < t {
            at += 1;
            bad = b.step(bad, seed, trial, from, to, at);
        }
        self.chains.insert((from, to), (t, bad));
        bad
    }
}

/// How likely the channel alone is to keep a receiver from hearing any
/// of its live peers for a run of ticks: the evidence an agent that hears
/// nobody has about its own radio (`surveil_agents::membership`). It is
/// the agent's knowledge of *what its channel can do*, as a radio's data
/// sheet gives it (the scenario's loss model), never of what the channel
/// did: a lossy link is bounded in probability, a cut is not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Silence {
    /// Nothing is ever lost: a silence is never the channel's.
    Never,
    /// Each message lost independently with this probability.
    Iid(f64),
    /// Gilbert–Elliott chains, one per link (`rate_good`, `rate_bad`).
    Burst {
        chain: Burst,
        rate_good: f64,
        rate_bad: f64,
    },
    /// A range limit or scheduled partitions: the channel can cut a
    /// receiver off from everyone for any length of time.
    Unbounded,
}

impl Silence {
    /// What the channel of `spec` can do. A scenario with partitions is
    /// [`Silence::Unbounded`] whatever its loss model (the agent knows cuts
    /// happen, not when or whom they cut).
    pub fn of(spec: &CommsSpec) -> Self {
        if !spec.partitions.is_empty() {
            return Silence::Unbounded;
        }
        match spec.loss {
            LossModel::None {} => Silence::Never,
            LossModel::Iid { rate } => Silence::Iid(rate),
            LossModel::Burst {
                p_enter,
                p_exit,
                rate_bad,
                rate_good,
            } => Silence::Burst {
                chain: Burst { p_enter, p_exit },
                rate_good,
                rate_bad,
            },
            LossModel::Range { .. } => Silence::Unbounded,
        }
    }

    /// The chance that every message of `ticks` consecutive ticks is lost
    /// on each of `links` independent links (1 for no ticks): `rate^(links ·
    /// ticks)` for independent loss; for bursts, each link's chance from
    /// its stationary state (the forward recursion of its two-state
    /// chain), to the power `links`.
    pub fn chance(&self, links: usize, ticks: Tick) -> f64 {
        if ticks <= 0 || links == 0 {
            return 1.0;
        }
        let per_link = match *self {
            Silence::Never => 0.0,
            Silence::Unbounded => 1.0,
            Silence::Iid(rate) => rate.powi(ticks.min(i32::MAX as Tick) as i32),
            Silence::Burst {
                chain,
                rate_good,
                rate_bad,
            } => {
                let Burst { p_enter, p_exit } = chain;
                let sum = p_enter + p_exit;
                let bad = if sum > 0.0 { p_enter / sum } else { 0.0 };
                let (mut g, mut b) = ((1.0 - bad) * rate_good, bad * rate_bad);
                for _ in 1..ticks {
                    (g, b) = (
                        (g * (1.0 - p_enter) + b * p_exit) * rate_good,
                        (g * p_enter + b * (1.0 - p_exit)) * rate_bad,
                    );
                    if g + b == 0.0 {
                        break;
                    }
                }
                g + b
            }
        };
        per_link.powi(links.min(i32::MAX as usize) as i32)
    }
}

#[cfg(test)]
#[path = "link_tests.rs"]
mod tests;
