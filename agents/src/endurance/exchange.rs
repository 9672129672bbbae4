//! Who launches and who leaves at a tick: a pure function of the
//! bases' roll call and the members every agent heard, so that all
//! compute it alike ([`Endurance::exchanges`]).

use super::{Endurance, ticks_to, ticks_until_leave};
use surveil_world::Pose;
use surveil_world::Tick;
use surveil_world::energy::EnergyObs;
use surveil_world::messages::UavId;

impl Endurance {
    /// Who launches at `now` and who leaves with them, by id, as every
    /// agent computes it from the bases' roll call and the `members`
    /// heard at the latest tick (sorted, with their poses then):
    ///
    /// - `holes`: members missing from the airborne size (not counting
    ///   UAVs just taken off); `soon`: members that will have to leave
    ///   before the first full UAV on the ground could reach them from
    ///   their base, soonest
    ///   first (then the lower id);
    /// - the full UAVs on the ground, lowest id first, launch for the
    ///   holes and then for those soon to leave; each of the latter
    ///   launches paired with one of them, which leaves at the pair's
    ///   `leave_at` (when its relief can be in its place), so that its
    ///   peers lose it at the tick they first hear its relief: a
    ///   hand-over (`crate::policy::agree`), not a leave and a join;
    /// - with neither, a rotation when it is due: the lowest full UAV on
    ///   the ground launches and the member with the least energy leaves.
    ///
    /// The `i`-th launcher relieves the `i`-th leaver; launchers beyond
    /// the leavers fill holes.
    pub(super) fn exchanges(
        &self,
        now: Tick,
        obs: &EnergyObs,
        members: &[(UavId, Pose)],
    ) -> (Vec<UavId>, Vec<UavId>) {
        // Before the first updates can arrive nobody is known missing.
        if now < 1 + self.cfg.delay {
            return (vec![], vec![]);
        }
        let mut full: Vec<UavId> = obs
            .ground
            .iter()
            .filter(|&&(u, e)| e >= self.cfg.tanks[u as usize].capacity)
            .map(|g| g.0)
            .collect();
        full.sort_unstable();
        let Some(&first) = full.first() else {
            return (vec![], vec![]);
        };
        let first_speed = self.cfg.speeds[first as usize];
        let airborne: Vec<&(UavId, Pose)> = members
            .iter()
            .filter(|m| !obs.ground.iter().any(|g| g.0 == m.0))
            .collect();
        // A member whose relief is on its way is not relieved twice.
        let free: Vec<&(UavId, Pose)> = airborne
            .iter()
            .copied()
            .filter(|m| !self.pairs.iter().any(|p| p.leaver == m.0))
            .collect();
        let mut soon: Vec<(f64, UavId)> = free
            .iter()
            .filter_map(|&&(q, pose)| {
                let energy = self.estimate(q, now)?;
                let qi = q as usize;
                let (tank, speed) = (self.cfg.tanks[qi], self.cfg.speeds[qi]);
                let qb = self.base_for(pose.pos, &obs.free);
                let d = pose.pos.dist(self.cfg.bases[qb as usize]);
                // The relief is taken to fly from the base the member
                // would land at (the roll call does not say which base
                // each UAV on the ground is at; with one base, exact).
                // It stays until its relief is in its place, which may
                // take the relief longer than flying to it (a cyclic slot
                // moves on): ask for the relief twice the longest transit
                // (base to the farthest corner) earlier.
                let lead = ticks_to(d, first_speed) + 2.0 * self.cfg.transit.ceil();
                let mut left = ticks_until_leave(&tank, energy, d, speed);
                // A worn member is relieved before its part fails too.
                if let Some(&(_, f)) = obs.worn.iter().find(|w| w.0 == q) {
                    left = left.min(super::health::ticks_until_retire(f, d, speed).max(0.0));
                }
                (left <= lead).then_some((left, q))
            })
            .collect();
        soon.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        // Itself too, when in the air and not yet heard: as its peers
        // count it, from its take-off on.
        let hushed = self.phase == super::Phase::Patrol && !members.iter().any(|m| m.0 == self.me);
        let rising = self
            .rising
            .iter()
            .filter(|r| !members.iter().any(|m| m.0 == r.0))
            .count()
            + usize::from(hushed);
        let holes = self.cfg.airborne.saturating_sub(airborne.len() + rising);
        let launches = (holes + soon.len()).min(full.len());
        if launches > 0 {
            let paired = launches.saturating_sub(holes).min(soon.len());
            let leave: Vec<UavId> = soon[..paired].iter().map(|s| s.1).collect();
            // Launchers paired with a leaver first, in the leavers' order.
            let mut launch: Vec<UavId> = full[..launches].to_vec();
            launch.rotate_left(launches - paired);
            return (launch, leave);
        }
        if now >= self.last_launch + self.spacing
            && let Some(u) = self.lowest(now, &free)
        {
            return (vec![first], vec![u]);
        }
        (vec![], vec![])
    }

    /// The member a rotation relieves: the one with the least energy
    /// (ties: the lower id).
    pub(super) fn lowest(&self, now: Tick, members: &[&(UavId, Pose)]) -> Option<UavId> {
        let key = |u: UavId| (self.estimate(u, now).unwrap_or(f64::INFINITY), u);
        members.iter().map(|m| m.0).min_by(|&a, &b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.total_cmp(&kb.0).then(ka.1.cmp(&kb.1))
        })
    }
}
