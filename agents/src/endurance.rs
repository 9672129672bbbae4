//! Planning around energy: when a UAV leaves for a base, and when a UAV
//! on the ground launches. Every rule is a pure function of what the
//! agent knows (its own tank from its `Tick`, the bases' roll call, its
//! peers' updates), so that every agent that heard the same computes the
//! same, as with failures: no leader.
//!
//! - **Leave.** An airborne UAV leaves for the nearest base with a free
//!   slot (nearest base at all when none is free; ties to the lower
//!   index) when, after one more step (which may take it up to one tick
//!   of flight further away), its energy would not fly it there with the
//!   reserve left: `e − p − ⌈(d + V)/V⌉·p < reserve`.
//! - **Silence is leaving.** A UAV that is leaving, or on the ground,
//!   sends no peer update: its peers' failure detector takes it out of
//!   their membership exactly as it does a failed UAV, so SD re-plans over
//!   the airborne members, cyclic re-spaces and MRP counts only airborne
//!   peers, each by the agreement it already has. A UAV that takes off
//!   speaks again and is taken back as a rejoining member.
//! - **Peers' tanks.** A UAV launches only full, and uses `per_tick`
//!   every airborne tick, so a peer that was first heard (again) in its
//!   update of tick `t0` has `capacity − (t − t0)·per_tick` at `t`: every
//!   agent knows every airborne peer's energy without a word about it.
//!   (Starting airborne counts as a launch at tick 0.)
//! - **Launch and hand-over.** Every agent computes who launches and
//!   who leaves at each tick alike, from the bases' roll call and the
//!   members heard at the latest tick ([`Endurance::exchanges`]): the
//!   full UAVs on the ground, by id, launch for the members missing
//!   (holes) and for the members that will have to leave (by the rule
//!   above, from their last heard pose) before a relief could reach
//!   them. Each launch for such a member is paired with it, and it
//!   leaves at the tick its relief launches, earlier than its tank needs:
//!   the leaver goes silent at the tick the relief takes off, and the
//!   relief stays silent for `hush` ticks, flying toward it, so that its
//!   peers declare the leaver at the tick they first hear the relief, a
//!   change that takes one member out and brings one in, which SD and
//!   cyclic make a hand-over (the relief inherits the leaver's rectangle
//!   or slot, `crate::policy::agree`), not a re-plan. Two spares never
//!   launch for one hole: a UAV just taken off counts as on its way
//!   until it can have been heard.
//! - **Rotation.** UAVs that all start full would all have to leave at
//!   once, more than the bases hold. So the swarm rotates: every `Δ`
//!   ticks after the latest launch, when no launch is needed, the lowest
//!   full UAV on the ground launches although nobody is missing, paired
//!   with the member with the least energy (ties: the lower id), which
//!   leaves.
//!   `Δ = ⌊(capacity − reserve) / per_tick − transit⌋ / (count − spares)`
//!   with the longest transit from a base to a corner of the area: each
//!   UAV then flies about `Δ · (count − spares)` ticks a sortie, within
//!   its tank.

use surveil_world::energy::{EnergyObs, EnergySpec};
use surveil_world::messages::UavId;
use surveil_world::{Point, Pose, Tick};

/// What an agent is told of endurance at birth.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnduranceConfig {
    /// Every UAV's tank, by id.
    pub tanks: Vec<EnergySpec>,
    /// Every UAV's speed, by id.
    pub speeds: Vec<f64>,
    /// Base positions, by base.
    pub bases: Vec<Point>,
    /// UAVs meant to be in the air at once: `count − spares`.
    pub airborne: usize,
    /// Ticks of the longest flight from a base to a corner of the area,
    /// at the slowest speed.
    pub transit: f64,
    /// Ticks a UAV stays silent after its launch: `suspect_after − 1`, so
    /// that its peers hear it first at the tick they declare the UAV it
    /// relieves (which went silent at the launch tick), and re-plan once.
    pub hush: Tick,
    /// `[comms] delay`: an update of tick `t` is heard at `t + 1 + delay`.
    pub delay: Tick,
}

/// Where the agent is in its cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Flying its policy.
    Patrol,
    /// On its way to land at this base.
    Leaving(u32),
    /// On the ground.
    Landed,
}

/// What endurance makes of one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision {
    /// Fly here and land, in place of the policy's target.
    pub land_at: Option<Point>,
    /// Fly here (on the way to relieve a peer), in place of the policy's
    /// target.
    pub fly_to: Option<Point>,
    /// Send a peer update this tick (flying its policy).
    pub speak: bool,
}

/// One agent's endurance state.
#[derive(Clone, Debug)]
pub struct Endurance {
    cfg: EnduranceConfig,
    me: UavId,
    phase: Phase,
    /// Per UAV, the tick of the update it was last first heard in (its
    /// launch; its own take-off for itself); `None` while believed on the
    /// ground or gone.
    launched: Vec<Option<Tick>>,
    /// The latest launch heard of.
    last_launch: Tick,
    /// Ticks between rotations.
    spacing: Tick,
    /// After a launch, silent until this tick.
    quiet_until: Tick,
    /// Where the peer it relieves was, while on its silent way there.
    relieving: Option<Point>,
    /// The bases' roll call at the last tick.
    ground: Vec<UavId>,
    /// UAVs that took off and cannot have been heard yet, with the tick
    /// they were first missing from the roll call.
    rising: Vec<(UavId, Tick)>,
    /// Its own last ticks: the pose it told its peers, if it spoke.
    said: std::collections::VecDeque<(Tick, Option<Pose>)>,
}

/// Ticks to fly `d` at `speed`, arriving within one tick's reach.
fn ticks_to(d: f64, speed: f64) -> f64 {
    (d / speed).ceil()
}

/// Whether a UAV with `energy` at distance `d` from its base must leave
/// now: after one more step it could not get there with the reserve.
pub fn must_leave(tank: &EnergySpec, energy: f64, d: f64, speed: f64) -> bool {
    energy - tank.per_tick - ticks_to(d + speed, speed) * tank.per_tick < tank.reserve
}

/// Ticks from now until such a UAV must leave, staying at distance `d`.
fn ticks_until_leave(tank: &EnergySpec, energy: f64, d: f64, speed: f64) -> f64 {
    let spare = energy - tank.per_tick - ticks_to(d + speed, speed) * tank.per_tick - tank.reserve;
    (spare / tank.per_tick).floor().max(0.0)
}

impl Endurance {
    /// UAV `me`, in the air at the start unless it is a spare.
    pub fn new(cfg: EnduranceConfig, me: UavId) -> Self {
        let n = cfg.tanks.len();
        let launched = (0..n).map(|u| (u < cfg.airborne).then_some(0)).collect();
        let phase = if (me as usize) < cfg.airborne {
            Phase::Patrol
        } else {
            Phase::Landed
        };
        let tank = cfg
            .tanks
            .iter()
            .map(|t| (t.capacity - t.reserve) / t.per_tick);
        let tank = tank.fold(f64::INFINITY, f64::min);
        let spacing = ((tank - cfg.transit).max(1.0) / cfg.airborne.max(1) as f64).floor() as Tick;
        Self {
            cfg,
            me,
            phase,
            launched,
            last_launch: 0,
            spacing: spacing.max(1),
            quiet_until: 0,
            relieving: None,
            ground: vec![],
            rising: vec![],
            said: Default::default(),
        }
    }

    /// Ticks between rotations.
    pub fn spacing(&self) -> Tick {
        self.spacing
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The spares: every agent knows them from the scenario, and believes
    /// them on the ground until it hears them.
    pub fn spares(&self) -> impl Iterator<Item = UavId> + '_ {
        (self.cfg.airborne..self.cfg.tanks.len()).map(|u| u as UavId)
    }

    /// A member was declared (left, landed or failed): no launch known.
    pub fn gone(&mut self, uav: UavId) {
        if let Some(l) = self.launched.get_mut(uav as usize) {
            *l = None;
        }
    }

    /// A member was heard again (or first) in its update of tick `sent`:
    /// it launched `hush` ticks before.
    pub fn launched(&mut self, uav: UavId, sent: Tick) {
        let t0 = sent - self.cfg.hush;
        if let Some(l) = self.launched.get_mut(uav as usize) {
            *l = Some(t0);
        }
        self.last_launch = self.last_launch.max(t0);
    }

    /// Energy of `uav` at `now` as every agent can know it: launched full.
    fn estimate(&self, uav: UavId, now: Tick) -> Option<f64> {
        let t0 = self.launched.get(uav as usize).copied().flatten()?;
        let tank = self.cfg.tanks[uav as usize];
        Some(tank.capacity - (now - t0) as f64 * tank.per_tick)
    }

    /// The base to land at from `pos`: the nearest with a free slot, else
    /// the nearest.
    fn base_for(&self, pos: Point, free: &[u32]) -> u32 {
        let by = |only_free: bool| {
            (0..self.cfg.bases.len())
                .filter(|&b| !only_free || free.get(b).copied().unwrap_or(0) > 0)
                .min_by(|&a, &b| {
                    let (da, db) = (pos.dist(self.cfg.bases[a]), pos.dist(self.cfg.bases[b]));
                    da.total_cmp(&db).then(a.cmp(&b))
                })
        };
        by(true).or_else(|| by(false)).unwrap_or(0) as u32
    }

    /// Decides tick `now` from the own tank `obs` and pose, and the peers
    /// that spoke at the latest tick it can have heard, with their poses
    /// then (`speaking`, sorted).
    pub fn decide(
        &mut self,
        now: Tick,
        obs: &EnergyObs,
        pose: Pose,
        speaking: &[(UavId, Pose)],
    ) -> Decision {
        let me = self.me as usize;
        let tank = self.cfg.tanks[me];
        let speed = self.cfg.speeds[me];
        // Who took off since the last tick: silent for `hush` ticks, so
        // counted as on their way until they can have been heard.
        let heard_by = self.cfg.hush + 2 + self.cfg.delay;
        self.rising.retain(|&(_, t)| now < t + heard_by);
        for &u in &self.ground {
            if u != self.me && !obs.ground.iter().any(|g| g.0 == u) {
                self.rising.push((u, now));
            }
        }
        self.ground = obs.ground.iter().map(|g| g.0).collect();
        // The members as every agent heard them: the peers, and this UAV
        // if it spoke at that tick.
        let latest = now - 1 - self.cfg.delay;
        let mut members = speaking.to_vec();
        if let Some(&(_, Some(p))) = self.said.iter().find(|s| s.0 == latest) {
            members.push((self.me, p));
            members.sort_by_key(|m| m.0);
        }
        let (launch, leave) = self.exchanges(now, obs, &members);
        if !launch.is_empty() {
            self.last_launch = now;
        }
        let d = self.choose(now, obs, pose, &tank, speed, &launch, &leave, &members);
        self.said.push_back((now, d.speak.then_some(pose)));
        while self.said.len() > 2 + self.cfg.delay as usize {
            self.said.pop_front();
        }
        d
    }

    /// [`Endurance::decide`] once the tick's launches and leaves are
    /// known.
    #[allow(clippy::too_many_arguments)]
    fn choose(
        &mut self,
        now: Tick,
        obs: &EnergyObs,
        pose: Pose,
        tank: &EnergySpec,
        speed: f64,
        launch: &[UavId],
        leave: &[UavId],
        members: &[(UavId, Pose)],
    ) -> Decision {
        if let Some(b) = obs.landed {
            self.phase = Phase::Landed;
            if let Some(k) = launch.iter().position(|&u| u == self.me) {
                self.phase = Phase::Patrol;
                self.launched[self.me as usize] = Some(now);
                self.quiet_until = now + self.cfg.hush;
                // Toward the UAV it relieves, the one that leaves now (a
                // launch into a hole has none: toward its rectangle or
                // slot, as the policy says, once heard).
                self.relieving = leave
                    .get(k)
                    .and_then(|u| members.iter().find(|m| m.0 == *u))
                    .map(|m| m.1.pos);
                return self.flying(now);
            }
            return Decision {
                land_at: Some(self.cfg.bases[b as usize]),
                fly_to: None,
                speak: false,
            };
        }
        match self.phase {
            Phase::Leaving(b) if obs.free.get(b as usize).copied().unwrap_or(0) == 0 => {
                // The base filled on the way: the nearest one free now.
                let b = self.base_for(pose.pos, &obs.free);
                self.phase = Phase::Leaving(b);
            }
            Phase::Leaving(_) => {}
            Phase::Landed | Phase::Patrol => {
                self.phase = Phase::Patrol;
                let b = self.base_for(pose.pos, &obs.free);
                let d = pose.pos.dist(self.cfg.bases[b as usize]);
                if must_leave(tank, obs.energy, d, speed) || leave.contains(&self.me) {
                    self.phase = Phase::Leaving(b);
                }
            }
        }
        if now >= self.quiet_until {
            self.relieving = None;
        }
        match self.phase {
            Phase::Leaving(b) => Decision {
                land_at: Some(self.cfg.bases[b as usize]),
                fly_to: None,
                speak: false,
            },
            _ => self.flying(now),
        }
    }

    /// Flying its policy, or on its silent way to relieve a peer.
    fn flying(&self, now: Tick) -> Decision {
        let quiet = now < self.quiet_until;
        Decision {
            land_at: None,
            fly_to: self.relieving.filter(|_| quiet),
            speak: !quiet,
        }
    }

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
    ///   launches paired with one of them, which leaves at that tick, so
    ///   that its peers lose it at the tick they first hear its relief: a
    ///   hand-over (`crate::policy::agree`), not a leave and a join;
    /// - with neither, a rotation when it is due: the lowest full UAV on
    ///   the ground launches and the member with the least energy leaves.
    ///
    /// The `i`-th launcher relieves the `i`-th leaver; launchers beyond
    /// the leavers fill holes.
    fn exchanges(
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
        let mut soon: Vec<(f64, UavId)> = airborne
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
                let lead = ticks_to(d, first_speed);
                let left = ticks_until_leave(&tank, energy, d, speed);
                (left <= lead).then_some((left, q))
            })
            .collect();
        soon.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let rising = self
            .rising
            .iter()
            .filter(|r| !members.iter().any(|m| m.0 == r.0))
            .count();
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
            && let Some(u) = self.lowest(now, &airborne)
        {
            return (vec![first], vec![u]);
        }
        (vec![], vec![])
    }

    /// The member a rotation relieves: the one with the least energy
    /// (ties: the lower id).
    fn lowest(&self, now: Tick, members: &[&(UavId, Pose)]) -> Option<UavId> {
        let key = |u: UavId| (self.estimate(u, now).unwrap_or(f64::INFINITY), u);
        members.iter().map(|m| m.0).min_by(|&a, &b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.total_cmp(&kb.0).then(ka.1.cmp(&kb.1))
        })
    }
}

#[cfg(test)]
#[path = "endurance_tests.rs"]
mod tests;
