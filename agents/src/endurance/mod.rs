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
//!   (holes) and for the
//!   members that will have to leave (by the rule above, or before a
//!   worn part fails, `health`) before a relief could reach them. Each
//!   launch for such a member is a [`Pair`]: the leaver flies on until
//!   `leave_at`, the launch plus the ticks the relief needs to be in its
//!   place (`crate::decide::Policy::relief`; at the launch for a policy
//!   without places), and the relief stays silent until `leave_at +
//!   hush`, flying there, so that its peers declare the leaver at the
//!   tick they first hear the relief: a change that takes one member
//!   out and brings one in, which SD and cyclic make a hand-over (the
//!   relief inherits the leaver's rectangle or slot,
//!   `crate::policy::agree`), not a re-plan. Two spares never launch for
//!   one hole: a UAV just taken off counts as on its way until it can
//!   have been heard.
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
    /// Ticks a relief stays silent after its leaver's `leave_at` (when
    /// the leaver goes silent): `suspect_after − 1`, so that its peers
    /// hear it first at the tick they declare the leaver, and make one
    /// change of it.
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

mod decision;
pub use decision::{Decision, Pair, Reach};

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
    /// The peer it relieves, while on its silent way to its place.
    relieves: Option<UavId>,
    /// The bases' roll call at the last tick.
    ground: Vec<UavId>,
    /// UAVs that took off and cannot have been heard yet, with the tick
    /// they were first missing from the roll call.
    rising: Vec<(UavId, Tick)>,
    /// Its own last ticks: the pose it told its peers, if it spoke.
    said: std::collections::VecDeque<(Tick, Option<Pose>)>,
    /// Its current run of updates sent: first and last tick.
    run: Option<(Tick, Tick)>,
    /// Launches paired with the member they relieve, until the relief
    /// can have been heard.
    pairs: Vec<Pair>,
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
            relieves: None,
            ground: vec![],
            rising: vec![],
            said: Default::default(),
            run: None,
            pairs: vec![],
        }
    }

    /// The launches paired with the member they relieve, `(relief,
    /// leaver)`, until the relief can have been heard.
    pub fn pairs(&self) -> Vec<(UavId, UavId)> {
        self.pairs.iter().map(|p| (p.relief, p.leaver)).collect()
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
    /// it launched at its pair's launch, or `hush` ticks before.
    pub fn launched(&mut self, uav: UavId, sent: Tick) {
        let paired = self.pairs.iter().find(|p| p.relief == uav);
        let t0 = paired.map_or(sent - self.cfg.hush, |p| p.launch);
        if let Some(l) = self.launched.get_mut(uav as usize) {
            *l = Some(t0);
        }
        self.last_launch = self.last_launch.max(t0);
    }

    /// Whether its peers believe it alive at `now`, as their detectors
    /// see it with perfect links: heard from its first update of the
    /// current run on, declared `suspect_after` ticks after its last.
    /// (The spares start believed down; the others alive.) A replicated
    /// planner of a UAV its peers do not count plans as they do, without
    /// it ([`crate::decide::Heard`]).
    pub fn visible(&self, now: Tick) -> bool {
        let d = self.cfg.delay;
        if now < 1 + d {
            return (self.me as usize) < self.cfg.airborne;
        }
        self.run
            .is_some_and(|(first, last)| first < now - d && now < last + 1 + d + self.cfg.hush + 1)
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

    /// Decides tick `now` from the own tank `obs` and pose, the peers
    /// that spoke at the latest tick it can have heard, with their poses
    /// then (`speaking`, sorted), and how a relief reaches a leaver's
    /// place in the plan.
    pub fn decide(
        &mut self,
        now: Tick,
        obs: &EnergyObs,
        pose: Pose,
        speaking: &[(UavId, Pose)],
        reach: Reach,
    ) -> Decision {
        let me = self.me as usize;
        let tank = self.cfg.tanks[me];
        let speed = self.cfg.speeds[me];
        // Who took off since the last tick: silent until its pair's
        // leaver leaves and `hush` ticks more, so counted as on its way
        // until it can have been heard.
        let heard_by = self.cfg.hush + 2 + self.cfg.delay;
        self.pairs.retain(|p| now < p.leave_at + heard_by + 1);
        let pairs = &self.pairs;
        self.rising.retain(|&(u, t)| {
            let end = pairs
                .iter()
                .find(|p| p.relief == u)
                .map_or(t, |p| p.leave_at);
            now < end.max(t) + heard_by
        });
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
        for (&relief, &leaver) in launch.iter().zip(&leave) {
            // The relief flies from the base the leaver would land at
            // (exact with one base: the roll call does not say where each
            // UAV on the ground is).
            let at = members.iter().find(|m| m.0 == leaver).map(|m| m.1.pos);
            let at = at.unwrap_or(pose.pos);
            let from = self.cfg.bases[self.base_for(at, &obs.free) as usize];
            let v = self.cfg.speeds[relief as usize];
            let k = reach(leaver, from, v).unwrap_or(0);
            self.pairs.push(Pair {
                relief,
                leaver,
                launch: now,
                leave_at: now + k,
            });
        }
        let d = self.choose(now, obs, pose, &tank, speed, &launch, &members);
        self.said.push_back((now, d.speak.then_some(pose)));
        while self.said.len() > 2 + self.cfg.delay as usize {
            self.said.pop_front();
        }
        if d.speak {
            let first = self
                .run
                .map_or(now, |r| if r.1 + 1 == now { r.0 } else { now });
            self.run = Some((first, now));
        }
        d
    }

    /// [`Endurance::decide`] once the tick's launches and pairs are known.
    #[allow(clippy::too_many_arguments)]
    fn choose(
        &mut self,
        now: Tick,
        obs: &EnergyObs,
        pose: Pose,
        tank: &EnergySpec,
        speed: f64,
        launch: &[UavId],
        members: &[(UavId, Pose)],
    ) -> Decision {
        let mine = self.pairs.iter().rev().find(|p| p.relief == self.me);
        let mine = mine.copied().filter(|p| p.launch == now);
        if let Some(b) = obs.landed {
            self.phase = Phase::Landed;
            if launch.contains(&self.me) {
                self.phase = Phase::Patrol;
                self.launched[self.me as usize] = Some(now);
                // Silent until its peers declare the UAV it relieves
                // (which goes silent when the relief can be in its place),
                // flying toward that place; a launch into a hole has none.
                let until = mine.map_or(now, |p| p.leave_at);
                self.quiet_until = until + self.cfg.hush;
                self.relieves = mine.map(|p| p.leaver);
                self.relieving = mine
                    .and_then(|p| members.iter().find(|m| m.0 == p.leaver))
                    .map(|m| m.1.pos);
                return self.flying(now);
            }
            return Decision::land(self.cfg.bases[b as usize]);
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
                let relieved = self
                    .pairs
                    .iter()
                    .any(|p| p.leaver == self.me && p.leave_at <= now);
                let worn = obs
                    .fails_in
                    .is_some_and(|f| health::must_retire(f, d, speed));
                if must_leave(tank, obs.energy, d, speed) || relieved || worn {
                    self.phase = Phase::Leaving(b);
                }
            }
        }
        if now >= self.quiet_until {
            self.relieving = None;
        }
        // Its peers make the hand-over when they first hear it, `1 +
        // delay` ticks after it spoke: until then its plan still has the
        // leaver's place, not its own.
        if now >= self.quiet_until + 1 + self.cfg.delay {
            self.relieves = None;
        }
        match self.phase {
            Phase::Leaving(b) => Decision::land(self.cfg.bases[b as usize]),
            _ => self.flying(now),
        }
    }

    /// Flying its policy, or on its (silent) way to relieve a peer.
    fn flying(&self, now: Tick) -> Decision {
        let quiet = now < self.quiet_until;
        Decision {
            land_at: None,
            fly_to: self.relieving.filter(|_| quiet),
            relieve: self.relieves,
            speak: !quiet,
        }
    }
}

mod exchange;
mod health;

#[cfg(test)]
mod tests;
