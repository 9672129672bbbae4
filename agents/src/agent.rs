//! The mind of one UAV as a sans-IO state machine: `Tick(t)` and the
//! peers' updates in, `PeerUpdate(t)` and `Answer(t)` out. The agent holds
//! its own copy of the age map, built only from its own sightings and
//! what its peers tell it (their own, and those they relay); its
//! [`Radio`] decides which of their updates it hears and when, its
//! [`Gossip`] what it knows of everyone beyond its own links and what it
//! passes on, and its [`Membership`] whom it believes alive.

use crate::decide::{BuildArgs, Context, Heard, Policy};
use crate::endurance::{Endurance, EnduranceConfig};
use crate::gossip::Gossip;
use crate::membership::Membership;
use crate::policy::agree::SETTLE;
use crate::policy::spec::PolicySpec;
use crate::pose_log::PoseLog;
use crate::radio::Radio;
use std::collections::{BTreeMap, VecDeque};
use std::sync::Arc;
use surveil_world::comms::CommsSpec;
use surveil_world::messages::codec::encoded_len;
use surveil_world::messages::{Answer, Command, PeerUpdate, Record, Report, TickMsg, UavId};
use surveil_world::rng::{Purpose, stream};
use surveil_world::{AgeMap, Grid, Pose, Tick};

/// Everything an agent is told at birth.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct AgentConfig {
    pub uav: UavId,
    /// UAVs in the scenario (ids `0..roster`): the peers it expects.
    pub roster: usize,
    pub grid: Grid,
    pub r_sensor: f64,
    /// The scenario's sensing rule (the world senses by it; the agent
    /// hands it to its policy).
    #[serde(default)]
    pub sensing: surveil_world::sensor::SensingRule,
    pub speed: f64,
    pub policy: PolicySpec,
    /// The map the agent starts with (the scenario's initial ages).
    pub initial: AgeMap,
    /// Scenario seed and trial, for the agent's own random streams.
    pub seed: u64,
    pub trial: u64,
    /// Its links and when to give up on a silent peer.
    pub comms: CommsSpec,
    /// Every UAV's speed by id, in a heterogeneous fleet (`speed` is the
    /// own one); `None` when all fly `speed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fleet: Option<crate::decide::Fleet>,
    /// The scenario's weighted areas, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub priorities: Option<surveil_world::priority::PrioritySpec>,
    /// Tanks, bases and the swarm's airborne size, with an energy model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub endurance: Option<EnduranceConfig>,
}

pub struct Agent {
    uav: UavId,
    roster: usize,
    grid: Grid,
    r_sensor: f64,
    sensing: surveil_world::sensor::SensingRule,
    speed: f64,
    map: AgeMap,
    /// Last pose heard from each peer, with the tick it was sent.
    peers: BTreeMap<UavId, (Tick, Pose)>,
    radio: Radio,
    gossip: Gossip,
    membership: Membership,
    /// Every member's poses by tick, for a replicated planner.
    poses: Option<PoseLog>,
    /// `[comms] suspect_after`.
    suspect_after: Tick,
    /// Own poses of the last `1 + delay` ticks, oldest first.
    sent: VecDeque<(Tick, Pose)>,
    policy: Box<dyn Policy>,
    peer_buf: Vec<(UavId, Pose)>,
    alive_buf: Vec<UavId>,
    due: Vec<Arc<PeerUpdate>>,
    /// When to leave for a base and when to launch.
    endurance: Option<Endurance>,
    /// Whether its peers counted it at the last tick (always, without an
    /// energy model), and the members it plans with.
    visible: bool,
    heard_buf: Vec<UavId>,
}

impl Agent {
    pub fn new(cfg: AgentConfig) -> Self {
        let rng = stream(cfg.seed, cfg.trial, cfg.uav as u64, Purpose::Policy);
        let speeds = match &cfg.fleet {
            Some(f) => f.speeds.clone(),
            None => vec![cfg.speed; cfg.roster],
        };
        let policy = cfg.policy.build(BuildArgs {
            uav: cfg.uav,
            speed: cfg.speed,
            rng,
            seed: cfg.seed,
            trial: cfg.trial,
            fleet: cfg.fleet.clone(),
            priorities: cfg
                .priorities
                .as_ref()
                .filter(|p| !p.is_empty())
                .map(|p| p.weights(&cfg.grid).into()),
            scale: crate::scale::SwarmScale::of(&cfg.grid, cfg.sensing, &speeds),
        });
        // The basis of a view is at most `SETTLE + 1 + delay` ticks back.
        let span = SETTLE + 2 * (1 + cfg.comms.delay as Tick);
        let poses = policy.replicated().then(|| PoseLog::new(cfg.roster, span));
        let endurance = cfg.endurance.map(|e| Endurance::new(e, cfg.uav));
        let mut membership = Membership::new(cfg.uav, cfg.roster, &cfg.comms);
        if let Some(e) = &endurance {
            membership.start_down(e.spares());
        }
        Self {
            uav: cfg.uav,
            roster: cfg.roster,
            grid: cfg.grid,
            r_sensor: cfg.r_sensor,
            sensing: cfg.sensing,
            speed: cfg.speed,
            map: cfg.initial,
            peers: BTreeMap::new(),
            radio: Radio::new(cfg.uav, &cfg.comms, cfg.seed, cfg.trial),
            gossip: Gossip::new(cfg.uav, cfg.roster, &cfg.comms),
            membership,
            poses,
            suspect_after: cfg.comms.suspect_after as Tick,
            sent: VecDeque::new(),
            policy,
            peer_buf: vec![],
            alive_buf: vec![],
            due: vec![],
            visible: endurance.as_ref().is_none_or(|e| e.visible(0)),
            endurance,
            heard_buf: vec![],
        }
    }

    pub fn id(&self) -> UavId {
        self.uav
    }

    pub fn map(&self) -> &AgeMap {
        &self.map
    }

    /// From now on, keeps every raise of a cell in the agent's map, for a
    /// trace of its belief ([`Agent::take_learned`]).
    pub fn keep_learned(&mut self) {
        self.map.keep_journal();
    }

    /// Moves the cells its map raised since the last call into `out`, as
    /// `(cell, last-seen tick)` in the order learned.
    pub fn take_learned(&mut self, out: &mut Vec<(surveil_world::CellId, Tick)>) {
        self.map.take_journal(out);
    }

    /// Whom the agent believes alive.
    pub fn membership(&self) -> &Membership {
        &self.membership
    }

    /// Takes a peer's update off the transport, at any time before the
    /// tick it is due; the radio decides at that tick whether it is heard.
    /// (An `Arc` so that one update can be handed to every peer.)
    pub fn receive(&mut self, u: impl Into<Arc<PeerUpdate>>) {
        self.radio.receive(u.into());
    }

    /// Merges a peer's own news; stale updates (older than what was
    /// heard) still add their sightings but do not move the peer back.
    fn hear(&mut self, u: &PeerUpdate, now: Tick) {
        for &c in &u.passed {
            self.map.see(c, u.t - 1);
        }
        for &c in &u.seen {
            self.map.see(c, u.t);
        }
        let e = self.peers.entry(u.from).or_insert((u.t, u.pose));
        if u.t >= e.0 {
            *e = (u.t, u.pose);
        }
        if let Some(log) = &mut self.poses {
            log.insert(u.from, u.t, u.pose);
        }
        self.membership.heard(u.from, now);
        self.policy.hear(u);
    }

    /// Handles `Tick(t)`: merges the own sightings and the peer updates
    /// due now, updates who is believed alive, decides, and returns what
    /// to tell the peers (nothing while leaving or on the ground, see
    /// [`crate::endurance`]) and the world, in that order of sending.
    pub fn on_tick(&mut self, tick: &TickMsg) -> (Option<PeerUpdate>, Answer) {
        let now = tick.t;
        for &c in &tick.passed {
            self.map.see(c, now - 1);
        }
        for &c in &tick.seen {
            self.map.see(c, now);
        }
        if let Some(log) = &mut self.poses {
            log.insert(self.uav, now, tick.pose);
        }
        self.membership.begin();
        let mut due = std::mem::take(&mut self.due);
        let judged = self.radio.due(now, tick.pose.pos, &mut due);
        for u in &due {
            self.hear(u, now);
        }
        let (map, peers, poses) = (&mut self.map, &mut self.peers, &mut self.poses);
        self.gossip.hear(&due, |origin, t, r: &Record| {
            for &c in &r.passed {
                map.see(c, t - 1);
            }
            for &c in &r.seen {
                map.see(c, t);
            }
            let e = peers.entry(origin).or_insert((t, r.pose));
            if t >= e.0 {
                *e = (t, r.pose);
            }
            if let Some(log) = poses {
                log.insert(origin, t, r.pose);
            }
        });
        due.clear();
        self.due = due;
        let changes = self
            .membership
            .settle(now, self.gossip.fresh(), self.gossip.hops());
        let changed = changes.any();
        let joined = !(changes.rejoined.is_empty() && changes.first_heard.is_empty());
        if let Some(e) = &mut self.endurance {
            // A member heard again launched from a base: its silence was
            // its stay on the ground, no sign of a bad link.
            let sent = now - 1 - self.radio.delay() as Tick;
            changes.declared.iter().for_each(|&u| e.gone(u));
            let rejoined = changes.rejoined.clone();
            for u in rejoined {
                e.launched(u, sent);
                self.membership.excuse(u);
            }
        }
        self.peers.remove(&self.uav);
        self.peer_buf.clear();
        let m = &self.membership;
        self.peer_buf.extend(
            self.peers
                .iter()
                .filter(|&(&id, _)| m.is_alive(id))
                .map(|(&id, &(_, pose))| (id, pose)),
        );
        self.alive_buf.clear();
        self.alive_buf
            .extend((0..self.roster as UavId).filter(|&u| m.is_alive(u)));
        let heard_tick = now - 1 - self.radio.delay() as Tick;
        let pose_as_heard = self
            .sent
            .iter()
            .find(|(t, _)| *t == heard_tick)
            .map(|&(_, p)| p);
        let latest = now - 1 - self.radio.delay() as Tick;
        let first = 1 + self.radio.delay() as Tick;
        // A UAV its peers do not count (on the ground, or on its silent
        // way to relieve one of them) plans as they do: without itself.
        let visible = self.endurance.as_ref().is_none_or(|e| e.visible(now));
        let flipped = visible != self.visible;
        self.visible = visible;
        let changed = changed || flipped;
        let joined = joined || (flipped && visible);
        self.heard_buf.clear();
        let me = self.uav;
        self.heard_buf
            .extend(self.alive_buf.iter().filter(|&&u| u != me || visible));
        let pairs = self.endurance.as_ref().map_or(vec![], |e| e.pairs());
        let heard = self.poses.as_ref().map(|poses| Heard {
            poses,
            alive: &self.heard_buf,
            joined,
            latest,
            settled: latest - SETTLE,
            first,
            patience: first + self.suspect_after,
            hand_over: self.endurance.is_some(),
            pairs: &pairs,
        });
        let ctx = Context {
            grid: &self.grid,
            map: &self.map,
            now,
            me: self.uav,
            pose: tick.pose,
            peers: &self.peer_buf,
            speed: self.speed,
            r_sensor: self.r_sensor,
            sensing: self.sensing,
            membership_changed: changed,
            pose_as_heard,
            heard: heard.as_ref(),
        };
        let mut target = self.policy.decide(&ctx);
        let (mut speak, mut land) = (true, false);
        if let (Some(e), Some(obs)) = (&mut self.endurance, &tick.energy) {
            let m = &self.membership;
            let speaking: Vec<(UavId, Pose)> = self
                .peers
                .iter()
                .filter(|&(&id, &(t, _))| m.is_alive(id) && t == latest)
                .map(|(&id, &(_, pose))| (id, pose))
                .collect();
            let policy = &self.policy;
            let reach = |leaver, from, speed| policy.relief(&ctx, leaver, from, speed).map(|r| r.0);
            let d = e.decide(now, obs, tick.pose, &speaking, &reach);
            let place = d.relieve.and_then(|l| {
                let speed = self.speed;
                policy.relief(&ctx, l, tick.pose.pos, speed).map(|r| r.1)
            });
            target = d.land_at.or(place).or(d.fly_to).unwrap_or(target);
            land = d.land_at.is_some();
            speak = d.speak;
        }
        let plan_hash = self.policy.plan_hash();
        let (view, full_view) = self.policy.gossip();
        self.sent.push_back((now, tick.pose));
        while self.sent.len() > 1 + self.radio.delay() as usize {
            self.sent.pop_front();
        }
        let update = PeerUpdate {
            t: now,
            from: self.uav,
            pose: tick.pose,
            seen: tick.seen.clone(),
            passed: tick.passed.clone(),
            plan_hash,
            view,
            full_view,
            gossip: self.gossip.outgoing(now, self.alive_buf.len() - 1),
        };
        if speak {
            self.gossip
                .keep_own(now, tick.pose, &tick.seen, &tick.passed);
        }
        let changes = self.membership.changes();
        let answer = Answer {
            command: Command {
                t: now,
                uav: self.uav,
                target,
                plan_hash,
                land,
            },
            report: Report {
                sent: if speak {
                    self.roster.saturating_sub(1) as u32
                } else {
                    0
                },
                delivered: judged.delivered,
                lost: judged.lost,
                declared: changes.declared.clone(),
                rejoined: changes.rejoined.clone(),
                bytes: if speak {
                    encoded_len(&update) as u32
                } else {
                    0
                },
            },
        };
        (speak.then_some(update), answer)
    }
}
