//! The poses an agent has heard of every member, by tick: what a
//! replicated planner builds a new view from, so that agents who heard
//! the same updates (directly or relayed) plan from the same poses.
//! Kept for the last [`PoseLog::span`] ticks, and the start poses (tick
//! 0) for good, which the first plan is made from.

use std::collections::VecDeque;
use surveil_world::messages::UavId;
use surveil_world::{Pose, Tick};

/// Per member, the start pose and the recent poses heard.
#[derive(Clone, Debug)]
pub struct PoseLog {
    start: Vec<Option<Pose>>,
    /// Sorted by tick, one entry a tick.
    recent: Vec<VecDeque<(Tick, Pose)>>,
    span: Tick,
}

impl PoseLog {
    /// A log of `roster` members keeping `span` ticks.
    pub fn new(roster: usize, span: Tick) -> Self {
        Self {
            start: vec![None; roster],
            recent: vec![VecDeque::new(); roster],
            span,
        }
    }

    /// Ticks kept behind the latest pose of each member.
    pub fn span(&self) -> Tick {
        self.span
    }

    /// `uav` was at `pose` at tick `t` (heard in any order).
    pub fn insert(&mut self, uav: UavId, t: Tick, pose: Pose) {
        let i = uav as usize;
        if i >= self.recent.len() || t < 0 {
            return;
        }
        if t == 0 {
            self.start[i] = Some(pose);
        }
        let r = &mut self.recent[i];
        if r.back().is_none_or(|&(k, _)| k < t) {
            r.push_back((t, pose));
        } else {
            let at = r.partition_point(|&(k, _)| k < t);
            if r.get(at).is_some_and(|&(k, _)| k == t) {
                return;
            }
            r.insert(at, (t, pose));
        }
        let latest = r.back().map_or(t, |&(k, _)| k);
        while r.front().is_some_and(|&(k, _)| k < latest - self.span) {
            r.pop_front();
        }
    }

    /// Where `uav` started (its update of tick 0), if heard.
    pub fn start(&self, uav: UavId) -> Option<Pose> {
        self.start.get(uav as usize).copied().flatten()
    }

    /// The pose of `uav` at `t` if heard; else the latest heard before
    /// `t`, else the earliest after; `None` if none is kept.
    pub fn at(&self, uav: UavId, t: Tick) -> Option<Pose> {
        if t <= 0
            && let Some(p) = self.start(uav)
        {
            return Some(p);
        }
        let r = self.recent.get(uav as usize)?;
        let after = r.partition_point(|&(k, _)| k <= t);
        let i = if after > 0 { after - 1 } else { 0 };
        r.get(i).map(|&(_, p)| p)
    }

    /// The latest pose of `uav` heard for a tick at or before `t`, with
    /// its tick.
    pub fn last_by(&self, uav: UavId, t: Tick) -> Option<(Tick, Pose)> {
        let r = self.recent.get(uav as usize)?;
        let after = r.partition_point(|&(k, _)| k <= t);
        r.get(after.checked_sub(1)?).copied()
    }

    /// Whether the pose of `uav` at exactly `t` is held.
    pub fn has(&self, uav: UavId, t: Tick) -> bool {
        if t == 0 {
            return self.start(uav).is_some();
        }
        self.recent
            .get(uav as usize)
            .is_some_and(|r| r.binary_search_by_key(&t, |&(k, _)| k).is_ok())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_world::Point;

    fn at(x: f64) -> Pose {
        Pose {
            pos: Point::new(x, 0.0),
            heading: 0.0,
        }
    }

    #[test]
    fn poses_are_found_by_tick_nearest_before_then_after_and_pruned() {
        let mut log = PoseLog::new(2, 4);
        for t in [0, 3, 1, 5] {
            log.insert(1, t, at(t as f64));
        }
        assert_eq!(log.at(1, 3), Some(at(3.0)));
        assert_eq!(log.at(1, 4), Some(at(3.0)), "latest before");
        assert!(log.has(1, 5) && !log.has(1, 4));
        log.insert(1, 9, at(9.0));
        assert!(!log.has(1, 3), "pruned past the span");
        assert_eq!(log.at(1, 2), Some(at(5.0)), "earliest after");
        assert_eq!(log.at(1, 0), Some(at(0.0)), "the start is kept");
        assert_eq!(log.at(0, 4), None);
    }
}
