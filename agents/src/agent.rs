//! The mind of one UAV as a sans-IO state machine: `Tick(t)` and the
//! peers' `PeerUpdate(t-1)`s in, `PeerUpdate(t)` and `Command(t)` out.
//! The agent holds its own copy of the age map, built only from its own
//! sightings and what its peers tell it.

use crate::decide::{BuildArgs, Context, Policy};
use crate::spec::PolicySpec;
use std::collections::BTreeMap;
use surveil_world::messages::{Command, PeerUpdate, TickMsg, UavId};
use surveil_world::rng::{Purpose, stream};
use surveil_world::{AgeMap, Grid, Pose, Tick};

/// Everything an agent is told at birth.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct AgentConfig {
    pub uav: UavId,
    pub grid: Grid,
    pub r_sensor: f64,
    pub speed: f64,
    pub policy: PolicySpec,
    /// The map the agent starts with (the scenario's initial ages).
    pub initial: AgeMap,
    /// Scenario seed and trial, for the agent's own random streams.
    pub seed: u64,
    pub trial: u64,
}

pub struct Agent {
    uav: UavId,
    grid: Grid,
    r_sensor: f64,
    speed: f64,
    map: AgeMap,
    /// Last pose heard from each peer, with the tick it was sent.
    peers: BTreeMap<UavId, (Tick, Pose)>,
    policy: Box<dyn Policy>,
    peer_buf: Vec<(UavId, Pose)>,
}

impl Agent {
    pub fn new(cfg: AgentConfig) -> Self {
        let rng = stream(cfg.seed, cfg.trial, cfg.uav as u64, Purpose::Policy);
        let policy = cfg.policy.build(BuildArgs {
            uav: cfg.uav,
            speed: cfg.speed,
            rng,
            seed: cfg.seed,
            trial: cfg.trial,
        });
        Self {
            uav: cfg.uav,
            grid: cfg.grid,
            r_sensor: cfg.r_sensor,
            speed: cfg.speed,
            map: cfg.initial,
            peers: BTreeMap::new(),
            policy,
            peer_buf: vec![],
        }
    }

    pub fn id(&self) -> UavId {
        self.uav
    }

    pub fn map(&self) -> &AgeMap {
        &self.map
    }

    /// Merges a peer's news; stale updates (older than what was heard)
    /// still add their sightings but do not move the peer back.
    pub fn hear(&mut self, u: &PeerUpdate) {
        if u.from == self.uav {
            return;
        }
        self.policy.heard(u.from, u.t);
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
    }

    /// Handles `Tick(t)` after the peers' updates of `t - 1` were heard:
    /// merges the own sightings, decides, and returns what to tell the
    /// peers and the world, in that order of sending.
    pub fn on_tick(&mut self, tick: &TickMsg) -> (PeerUpdate, Command) {
        for &c in &tick.passed {
            self.map.see(c, tick.t - 1);
        }
        for &c in &tick.seen {
            self.map.see(c, tick.t);
        }
        self.peer_buf.clear();
        self.peer_buf
            .extend(self.peers.iter().map(|(&id, &(_, pose))| (id, pose)));
        let ctx = Context {
            grid: &self.grid,
            map: &self.map,
            now: tick.t,
            me: self.uav,
            pose: tick.pose,
            peers: &self.peer_buf,
            speed: self.speed,
            r_sensor: self.r_sensor,
        };
        let target = self.policy.decide(&ctx);
        let plan_hash = self.policy.plan_hash();
        let update = PeerUpdate {
            t: tick.t,
            from: self.uav,
            pose: tick.pose,
            seen: tick.seen.clone(),
            passed: tick.passed.clone(),
            plan_hash,
        };
        let command = Command {
            t: tick.t,
            uav: self.uav,
            target,
            plan_hash,
        };
        (update, command)
    }

    /// Forgets a peer (declared failed).
    pub fn forget(&mut self, peer: UavId) {
        self.peers.remove(&peer);
    }
}
