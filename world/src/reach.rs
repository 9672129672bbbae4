//! Whether a radio path existed: the referee's oracle that tells a false
//! suspicion from an unreachable peer. An agent that declares a live peer
//! has erred only if news of that peer could have reached it; when no
//! chain of working links joined them, the declaration is the topology's
//! doing (a range limit, a partition), not the detector's.
//!
//! **The rule.** A declaration by `to` of a live `from` at tick `now` is
//! judged on the updates `to` could have just heard, those sent at
//! `s = now − 1 − delay`: a path existed when a chain `from → … → to`
//! of UAVs that sent an update at `s` is joined by links each of which
//! carries an update of `s` ([`Links::heard`]: partitions, loss draws, and
//! for the range model the sender's pose at `s` against the receiver's at
//! `now`). One tick's links stand for every hop of the chain: the snapshot
//! of the radio graph at the moment the agent decided, which is what "a
//! path existed" means on a range channel (the UAVs' positions then), and
//! for random loss a chain of links that worked at that tick.
//!
//! Everything it reads is the world's (poses, who answered) and the link
//! models' pure functions of `(seed, trial, from, to, tick)`, so the
//! answer is the same in every run mode.

use crate::age_map::Tick;
use crate::comms::CommsSpec;
use crate::geometry::Point;
use crate::link::Links;
use crate::messages::UavId;
use std::collections::VecDeque;

/// One tick as the oracle keeps it: every UAV's position as its
/// `Tick(t)` gave it, and the UAVs that sent an update of `t`.
#[derive(Clone, Debug)]
struct Snapshot {
    t: Tick,
    poses: Vec<Point>,
    senders: Vec<UavId>,
}

/// The referee's record of the radio graph, the last `2 + delay` ticks.
#[derive(Clone, Debug)]
pub struct Reach {
    links: Links,
    delay: Tick,
    ticks: VecDeque<Snapshot>,
}

impl Reach {
    pub fn new(spec: &CommsSpec, seed: u64, trial: u64) -> Self {
        Self {
            links: Links::new(spec, seed, trial),
            delay: spec.delay as Tick,
            ticks: VecDeque::new(),
        }
    }

    /// Tick `now`: every UAV's position in `Tick(now)`, and the UAVs
    /// whose update of `now` was sent (their answers were accepted).
    pub fn record(&mut self, now: Tick, poses: Vec<Point>, mut senders: Vec<UavId>) {
        senders.sort_unstable();
        self.ticks.push_back(Snapshot {
            t: now,
            poses,
            senders,
        });
        while self.ticks.len() as Tick > 2 + self.delay {
            self.ticks.pop_front();
        }
    }

    fn at(&self, t: Tick) -> Option<&Snapshot> {
        self.ticks.iter().find(|s| s.t == t)
    }

    /// Whether a path of links carried updates sent at `now − 1 − delay`
    /// from `from` to `to` (see the module notes); both ticks must have
    /// been recorded, else there was none.
    pub fn path(&mut self, from: UavId, to: UavId, now: Tick) -> bool {
        let s = now - 1 - self.delay;
        let (Some(sent), Some(heard)) = (self.at(s), self.at(now)) else {
            return false;
        };
        let (sent, heard) = (sent.clone(), heard.poses.clone());
        if !sent.senders.contains(&from) {
            return false;
        }
        let pos = |v: &[Point], u: UavId| v.get(u as usize).copied().unwrap_or_default();
        let mut reached = vec![from];
        let mut next = 0;
        while next < reached.len() {
            let u = reached[next];
            next += 1;
            let candidates = sent.senders.iter().copied().chain(std::iter::once(to));
            for v in candidates {
                if v == u || reached.contains(&v) {
                    continue;
                }
                let heard = self
                    .links
                    .heard(u, v, s, pos(&sent.poses, u), pos(&heard, v));
                if heard {
                    if v == to {
                        return true;
                    }
                    reached.push(v);
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::comms::{LossModel, Partition};

    fn line(xs: &[f64]) -> Vec<Point> {
        xs.iter().map(|&x| Point::new(x, 0.0)).collect()
    }

    fn range(r: f64, delay: u32) -> CommsSpec {
        CommsSpec {
            loss: LossModel::Range { range: r },
            delay,
            ..CommsSpec::default()
        }
    }

    /// UAVs on a line 0.25 apart with a range of 0.3: a path from one end
    /// to the other over every UAV between; none when the UAV between
    /// sent nothing, or once a gap opens.
    #[test]
    fn a_chain_in_range_is_a_path_and_a_gap_or_a_silent_relay_breaks_it() {
        for delay in [0, 2] {
            let mut r = Reach::new(&range(0.3, delay), 1, 0);
            let d = delay as Tick;
            let chain = line(&[0.0, 0.25, 0.5, 0.75]);
            let gap = line(&[0.0, 0.25, 0.9, 1.15]);
            let mut paths = vec![];
            for now in 0..=20 {
                let s = now - 1 - d;
                let senders = if now == 5 {
                    vec![0, 2, 3]
                } else {
                    vec![0, 1, 2, 3]
                };
                let poses = if now < 10 { &chain } else { &gap };
                r.record(now, poses.clone(), senders);
                let ends = (r.path(0, 3, now), r.path(3, 0, now));
                paths.push((ends, r.path(2, 3, now), now, s));
            }
            for (ends, near, now, s) in paths {
                let what = format!("delay {delay}, sent at {s}, heard at {now}");
                if s < 10 && now >= 10 {
                    // Sent from the chain, heard on the gapped line: 3 at
                    // 0.75 reaches 2 at 0.9, but 2 at 0.5 not 3 at 1.15.
                    assert_eq!((ends.1, near), (true, false), "{what}");
                    continue;
                }
                let whole = s >= 0 && now < 10 && s != 5;
                assert_eq!(ends, (whole, whole), "{what}");
                assert_eq!(near, s >= 0, "{what}");
            }
        }
    }

    /// The range model reads the sender where it sent and the receiver
    /// where it hears: a receiver that came within range at `now` hears
    /// an update sent from afar at `now − 1`.
    #[test]
    fn the_receiver_is_where_it_hears() {
        let mut r = Reach::new(&range(0.3, 0), 1, 0);
        r.record(0, line(&[0.0, 1.0]), vec![0, 1]);
        r.record(1, line(&[0.0, 0.2]), vec![0, 1]);
        assert!(r.path(0, 1, 1));
        assert!(!r.path(1, 0, 1), "1 sent from 1.0 at 0");
    }

    /// A partition cuts every path between its groups; perfect links join
    /// everyone who sent; an unrecorded tick has no path.
    #[test]
    fn partitions_cut_paths_and_perfect_links_join_every_sender() {
        let cut = CommsSpec {
            partitions: vec![Partition {
                from: 0,
                to: 100,
                groups: vec![vec![0, 1], vec![2]],
            }],
            ..CommsSpec::default()
        };
        let mut r = Reach::new(&cut, 1, 0);
        let far = line(&[0.0, 5.0, 9.0]);
        r.record(3, far.clone(), vec![0, 1, 2]);
        r.record(4, far.clone(), vec![0, 1, 2]);
        assert!(r.path(0, 1, 4) && !r.path(0, 2, 4) && !r.path(2, 1, 4));
        let mut p = Reach::new(&CommsSpec::default(), 1, 0);
        p.record(3, far.clone(), vec![0, 1, 2]);
        p.record(4, far, vec![0, 1, 2]);
        assert!(p.path(2, 0, 4) && !p.path(2, 0, 9));
    }
}
