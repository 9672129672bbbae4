//! Whether a radio path existed: the referee's oracle that tells a false
//! suspicion from an unreachable peer. An agent that declares a live peer
//! has erred only if news of that peer could have reached it; when the
//! chain of working links that joined them broke, the declaration is the
//! topology's doing (a range limit, a partition, every path lost at
//! once), not the detector's.
//!
//! **A path at one tick.** Updates sent at tick `s` are heard at
//! `s + 1 + delay`; a path from `from` to `to` at `s` is a chain
//! `from → … → to` of UAVs that sent an update at `s`, each link of which
//! the topology lets carry an update of `s` ([`Links::joins`]: no
//! partition cuts it, and for the range model the sender's pose at `s`
//! against the receiver's where it hears). One tick's links stand for
//! every hop: the snapshot of the radio graph.
//!
//! **Loss is not a missing link.** The iid and burst models' draws do not
//! break a path: a link that exists but dropped a run of messages is the
//! noise a detector is built to ride out (and what relayed digests route
//! around), so a declaration it caused is the detector's error, *false*.
//! Counting the draws would call nearly every error on a lossy channel
//! unreachable (ten ticks of silence from one peer are ten ticks at which
//! its direct link, and most relays, dropped the update), and the false
//! suspicions the loss and burst studies measure would lose their meaning.
//!
//! **A declaration** by `to` of a live `from` at tick `now` is *false*
//! when a path joined them at every one of the last `suspect_after`
//! ticks of sending it could have heard (`now − 1 − delay` back to
//! `now − delay − suspect_after`): the silence that made it declare
//! (at least `suspect_after` ticks without news) passed while a path was
//! there all along, so a better detector could have known. Otherwise it
//! is *unreachable*: at some tick of that time no path joined them. A
//! path that formed just before the declaration (a range channel's
//! UAVs flying back into a chain) could not have carried the news the
//! agent lacked, and is not held against the detector. The limit: a
//! chain so long that news takes more than `suspect_after` ticks to
//! cross it counts as a path though news of its far end was older.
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
/// `Tick(t)` gave it, the UAVs that sent an update of `t`, and, once
/// asked, which links carried those updates.
#[derive(Clone, Debug)]
struct Snapshot {
    t: Tick,
    poses: Vec<Point>,
    /// `sent[u]`: `u`'s update of `t` was sent.
    sent: Vec<bool>,
    /// `heard[u * n + v]`: `v` heard `u`'s update of `t`.
    heard: Option<Vec<bool>>,
}

/// The referee's record of the radio graph over the ticks a declaration
/// is judged on.
#[derive(Clone, Debug)]
pub struct Reach {
    links: Links,
    delay: Tick,
    /// Ticks of sending a path must have held (`suspect_after`).
    span: Tick,
    ticks: VecDeque<Snapshot>,
}

impl Reach {
    pub fn new(spec: &CommsSpec, seed: u64, trial: u64) -> Self {
        Self {
            links: Links::new(spec, seed, trial),
            delay: spec.delay as Tick,
            span: spec.suspect_after.max(1) as Tick,
            ticks: VecDeque::new(),
        }
    }

    /// Tick `now`: every UAV's position in `Tick(now)`, and the UAVs
    /// whose update of `now` was sent (their answers were accepted).
    pub fn record(&mut self, now: Tick, poses: Vec<Point>, senders: &[UavId]) {
        let mut sent = vec![false; poses.len()];
        for &u in senders {
            if let Some(s) = sent.get_mut(u as usize) {
                *s = true;
            }
        }
        self.ticks.push_back(Snapshot {
            t: now,
            poses,
            sent,
            heard: None,
        });
        while self.ticks.len() as Tick > self.span + 1 + self.delay {
            self.ticks.pop_front();
        }
    }

    fn index(&self, t: Tick) -> Option<usize> {
        let first = self.ticks.front()?.t;
        let i = usize::try_from(t - first).ok()?;
        (self.ticks.get(i)?.t == t).then_some(i)
    }

    /// Which links could carry the updates of tick `s` (computed once).
    fn links_at(&mut self, s: Tick) -> Option<&[bool]> {
        let i = self.index(s)?;
        let j = self.index(s + 1 + self.delay)?;
        if self.ticks[i].heard.is_none() {
            let n = self.ticks[i].poses.len();
            let mut heard = vec![false; n * n];
            for u in (0..n).filter(|&u| self.ticks[i].sent[u]) {
                for v in (0..n).filter(|&v| v != u) {
                    let (from, to) = (self.ticks[i].poses[u], self.ticks[j].poses[v]);
                    heard[u * n + v] = self.links.joins(u as UavId, v as UavId, s, from, to);
                }
            }
            self.ticks[i].heard = Some(heard);
        }
        self.ticks[i].heard.as_deref()
    }

    /// Whether a path joined `from` to `to` at tick `s` of sending.
    fn path_at(&mut self, from: UavId, to: UavId, s: Tick) -> bool {
        let Some(i) = self.index(s) else {
            return false;
        };
        let sent = self.ticks[i].sent.clone();
        let Some(heard) = self.links_at(s) else {
            return false;
        };
        let n = sent.len();
        let (from, to) = (from as usize, to as usize);
        if from >= n || to >= n || !sent[from] {
            return false;
        }
        let mut reached = vec![false; n];
        reached[from] = true;
        let mut stack = vec![from];
        while let Some(u) = stack.pop() {
            for v in 0..n {
                if reached[v] || !heard[u * n + v] {
                    continue;
                }
                if v == to {
                    return true;
                }
                reached[v] = true;
                if sent[v] {
                    stack.push(v);
                }
            }
        }
        false
    }

    /// Whether a path joined `from` to `to` at every one of the
    /// `suspect_after` ticks of sending before a declaration at `now`
    /// (see the module notes).
    pub fn path(&mut self, from: UavId, to: UavId, now: Tick) -> bool {
        let last = now - 1 - self.delay;
        let first = last - self.span + 1;
        first >= 0 && (first..=last).all(|s| self.path_at(from, to, s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::comms::{LossModel, Partition};

    fn line(xs: &[f64]) -> Vec<Point> {
        xs.iter().map(|&x| Point::new(x, 0.0)).collect()
    }

    /// A range of 0.3, `suspect_after` 3.
    fn range(delay: u32) -> CommsSpec {
        CommsSpec {
            loss: LossModel::Range { range: 0.3 },
            delay,
            suspect_after: 3,
            ..CommsSpec::default()
        }
    }

    /// UAVs on a line 0.25 apart with a range of 0.3, at ticks 0..10 and
    /// 14..; at 10..14 UAV 2 is away (a gap), and at 20 UAV 1 sends
    /// nothing. A path joins the ends through the UAVs between while the
    /// chain holds, over the 3 ticks of sending a declaration is judged
    /// on; a gap, or a UAV between that did not send, breaks it for the
    /// declarations whose ticks include it, and a chain back for fewer
    /// than 3 ticks is no path yet. Neighbours need no relay.
    #[test]
    fn a_path_must_hold_over_the_ticks_a_declaration_is_judged_on() {
        for delay in [0, 2] {
            let mut r = Reach::new(&range(delay), 1, 0);
            let d = delay as Tick;
            let chain = line(&[0.0, 0.25, 0.5, 0.75]);
            let gap = line(&[0.0, 0.25, 1.5, 0.75]);
            let mut got = vec![];
            for now in 0..=30 {
                let senders: &[UavId] = if now == 20 { &[0, 2, 3] } else { &[0, 1, 2, 3] };
                let poses = if (10..14).contains(&now) {
                    &gap
                } else {
                    &chain
                };
                r.record(now, poses.clone(), senders);
                got.push((now, r.path(0, 3, now), r.path(3, 0, now), r.path(0, 1, now)));
            }
            for (now, ends, back, near) in got {
                let last = now - 1 - d;
                let ticks = last - 2..=last;
                // A tick of sending `s` has a chain when UAV 2 is on it
                // both at `s` (sending) and where it hears.
                let on =
                    |s: Tick| s >= 0 && !(10..14).contains(&s) && !(10..14).contains(&(s + 1 + d));
                let whole = ticks.clone().all(|s| on(s) && s != 20);
                let what = format!("delay {delay}, at {now}");
                assert_eq!((ends, back), (whole, whole), "{what}");
                assert_eq!(near, *ticks.start() >= 0, "{what}");
            }
        }
    }

    /// The range model reads the sender where it sent and the receiver
    /// where it hears: a receiver that came within range hears an update
    /// sent from afar before.
    #[test]
    fn the_receiver_is_where_it_hears() {
        let c = CommsSpec {
            suspect_after: 1,
            ..range(0)
        };
        let mut r = Reach::new(&c, 1, 0);
        r.record(0, line(&[0.0, 1.0]), &[0, 1]);
        r.record(1, line(&[0.0, 0.2]), &[0, 1]);
        assert!(r.path(0, 1, 1));
        assert!(!r.path(1, 0, 1), "1 sent from 1.0 at 0");
    }

    /// A partition cuts every path between its groups while it lasts;
    /// perfect links join everyone who sent; a declaration judged on
    /// ticks not recorded (or before tick 0) has no path.
    #[test]
    fn partitions_cut_paths_and_perfect_links_join_every_sender() {
        let cut = CommsSpec {
            suspect_after: 3,
            partitions: vec![Partition {
                from: 0,
                to: 5,
                groups: vec![vec![0, 1], vec![2]],
            }],
            ..CommsSpec::default()
        };
        let mut r = Reach::new(&cut, 1, 0);
        let far = line(&[0.0, 5.0, 9.0]);
        let mut got = vec![];
        for now in 0..12 {
            r.record(now, far.clone(), &[0, 1, 2]);
            got.push((r.path(0, 1, now), r.path(0, 2, now), r.path(2, 1, now)));
        }
        let cross = |now: Tick| now >= 8;
        for (now, (near, a, b)) in got.into_iter().enumerate() {
            let now = now as Tick;
            assert_eq!((near, a, b), (now >= 3, cross(now), cross(now)), "at {now}");
        }
        let mut p = Reach::new(&CommsSpec::default(), 1, 0);
        for now in 0..=11 {
            p.record(now, far.clone(), &[0, 1, 2]);
        }
        assert!(p.path(2, 0, 11) && !p.path(2, 0, 10) && !p.path(2, 0, 12));
    }

    /// Loss draws do not break a path: under iid loss of 0.99 (nearly
    /// every update of the ten ticks lost on every link) the two are
    /// still joined at every tick, as on perfect links, while a range of
    /// 0.3 at 5 apart is no path.
    #[test]
    fn loss_is_noise_on_a_path_not_a_missing_link() {
        let far = line(&[0.0, 5.0]);
        let lossy = CommsSpec {
            loss: LossModel::Iid { rate: 0.99 },
            ..CommsSpec::default()
        };
        let mut r = Reach::new(&lossy, 1, 0);
        let mut out = Reach::new(&range(0), 1, 0);
        for now in 0..=20 {
            r.record(now, far.clone(), &[0, 1]);
            out.record(now, far.clone(), &[0, 1]);
        }
        let mut links = Links::new(&lossy, 1, 0);
        let heard = (0..10)
            .filter(|&t| links.heard(0, 1, t, far[0], far[1]))
            .count();
        assert!(heard <= 1, "{heard} of 10 heard");
        assert!(r.path(0, 1, 20) && r.path(1, 0, 20));
        assert!(!out.path(0, 1, 5));
    }
}
