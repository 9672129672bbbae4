//! The receiving side of an agent's links: every peer update that
//! reaches the agent, in whatever order and at whatever wall time the
//! transport brings it, is kept until the tick it is heard, and the link
//! models of [`surveil_world::link`] decide then whether it is heard at
//! all. A `PeerUpdate(t)` is due at `Tick(t + 1 + delay)`; due updates
//! are judged and handed out in `(t, sender)` order. Deciding by the tick
//! of hearing rather than of arrival is what makes threads and processes
//! mode drop and deliver exactly what inline mode does.

use std::sync::Arc;
use surveil_world::comms::CommsSpec;
use surveil_world::link::Links;
use surveil_world::messages::{PeerUpdate, UavId};
use surveil_world::{Point, Tick};

/// What the links did at one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Judged {
    pub delivered: u32,
    pub lost: u32,
}

/// One agent's incoming links.
#[derive(Clone, Debug)]
pub struct Radio {
    me: UavId,
    links: Links,
    /// Received, not yet due (shared: inline mode hands one update to
    /// every receiver).
    pending: Vec<Arc<PeerUpdate>>,
}

impl Radio {
    pub fn new(me: UavId, comms: &CommsSpec, seed: u64, trial: u64) -> Self {
        Self {
            me,
            links: Links::new(comms, seed, trial),
            pending: vec![],
        }
    }

    /// Ticks a delivered update is late.
    pub fn delay(&self) -> u32 {
        self.links.delay()
    }

    /// Keeps an update until it is due (the agent's own are dropped).
    pub fn receive(&mut self, u: Arc<PeerUpdate>) {
        if u.from != self.me {
            self.pending.push(u);
        }
    }

    /// Moves the updates due at `now` into `out`, in `(t, sender)` order,
    /// keeping those the links deliver to a receiver at `at`.
    pub fn due(&mut self, now: Tick, at: Point, out: &mut Vec<Arc<PeerUpdate>>) -> Judged {
        let late = self.links.delay() as Tick;
        self.pending.sort_by_key(|u| (u.t, u.from));
        let n = self.pending.partition_point(|u| u.t + 1 + late <= now);
        let mut judged = Judged::default();
        for u in self.pending.drain(..n) {
            if self.links.heard(u.from, self.me, u.t, u.pose.pos, at) {
                judged.delivered += 1;
                out.push(u);
            } else {
                judged.lost += 1;
            }
        }
        judged
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_world::Pose;
    use surveil_world::comms::{LossModel, Partition};
    use surveil_world::messages::ViewId;

    fn update(t: Tick, from: UavId) -> PeerUpdate {
        PeerUpdate {
            t,
            from,
            pose: Pose::default(),
            seen: vec![],
            passed: vec![],
            plan_hash: 0,
            view: ViewId::NONE,
            full_view: None,
            gossip: Default::default(),
        }
    }

    fn heard(r: &mut Radio, now: Tick) -> (Vec<(Tick, UavId)>, Judged) {
        let mut out = vec![];
        let j = r.due(now, Point::default(), &mut out);
        (out.iter().map(|u| (u.t, u.from)).collect(), j)
    }

    /// An update sent at `t` is heard at `t + 1 + delay`, in (tick,
    /// sender) order whatever the order of arrival; the agent's own are
    /// not heard at all.
    #[test]
    fn updates_are_heard_at_their_due_tick_in_order() {
        let comms = CommsSpec {
            delay: 2,
            ..CommsSpec::default()
        };
        let mut r = Radio::new(0, &comms, 1, 0);
        for (t, from) in [(5, 2), (4, 3), (4, 1), (5, 0), (6, 1)] {
            r.receive(update(t, from).into());
        }
        assert_eq!(heard(&mut r, 6).0, vec![]);
        assert_eq!(heard(&mut r, 7).0, vec![(4, 1), (4, 3)]);
        assert_eq!(heard(&mut r, 8).0, vec![(5, 2)]);
        assert_eq!(heard(&mut r, 9).0, vec![(6, 1)]);
        assert_eq!(heard(&mut r, 10).1, Judged::default());
    }

    #[test]
    fn lost_updates_are_counted_and_not_heard() {
        let comms = CommsSpec {
            loss: LossModel::Iid { rate: 1.0 },
            ..CommsSpec::default()
        };
        let mut r = Radio::new(1, &comms, 1, 0);
        r.receive(update(0, 0).into());
        r.receive(update(0, 2).into());
        let (got, j) = heard(&mut r, 1);
        assert!(got.is_empty());
        assert_eq!(
            j,
            Judged {
                delivered: 0,
                lost: 2
            }
        );
        let comms = CommsSpec {
            partitions: vec![Partition {
                from: 0,
                to: 1,
                groups: vec![vec![0, 1], vec![2]],
            }],
            ..CommsSpec::default()
        };
        let mut r = Radio::new(1, &comms, 1, 0);
        r.receive(update(0, 0).into());
        r.receive(update(0, 2).into());
        let (got, j) = heard(&mut r, 1);
        assert_eq!(got, vec![(0, 0)]);
        assert_eq!(
            j,
            Judged {
                delivered: 1,
                lost: 1
            }
        );
    }
}
