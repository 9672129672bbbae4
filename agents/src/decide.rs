//! What every policy shares: the [`Context`] it decides from, the
//! [`Policy`] trait, the paper's tie-break among equally valued cells, and
//! the one default of the target weight `w0`.

use rand_chacha::ChaCha8Rng;
use surveil_world::messages::{PeerUpdate, UavId, View, ViewId};
use surveil_world::{AgeMap, Grid, Point, Pose, Tick};

/// What a policy knows when it decides: the agent's own map copy, its own
/// pose, and the poses of the peers it believes alive as last heard (one
/// tick old with perfect links), sorted by id.
pub struct Context<'a> {
    pub grid: &'a Grid,
    pub map: &'a AgeMap,
    pub now: Tick,
    pub me: UavId,
    pub pose: Pose,
    pub peers: &'a [(UavId, Pose)],
    /// Speed, length units per tick.
    pub speed: f64,
    pub r_sensor: f64,
    /// The scenario's sensing rule: what the world credits this UAV with
    /// (its own sightings reach the agent in `Tick(t)`; a policy that
    /// simulates flights, SD's partition estimate, senses by it too).
    pub sensing: surveil_world::sensor::SensingRule,
    /// Whether the agent's belief of who is alive changed at this tick:
    /// a peer declared failed, heard for the first time, or heard again
    /// (`crate::membership`).
    pub membership_changed: bool,
    /// The agent's own pose as its peers last heard it: from its update
    /// sent `1 + delay` ticks ago (`None` while no update of its could
    /// have arrived yet). A replicated planner plans itself from this,
    /// so that its inputs are the ones its peers hold.
    pub pose_as_heard: Option<Pose>,
    /// What an agent heard, for replicated planners to agree their inputs
    /// from (`None` outside an agent: they then plan from `peers` and
    /// `pose_as_heard`).
    pub heard: Option<&'a Heard<'a>>,
}

/// What an agent offers a replicated planner besides the peers' latest
/// poses: every member's poses by tick, whom it believes alive, and the
/// ticks a new view should be made from.
pub struct Heard<'a> {
    /// Poses heard by tick, the agent's own included.
    pub poses: &'a crate::pose_log::PoseLog,
    /// Members believed alive, sorted, this UAV included.
    pub alive: &'a [UavId],
    /// Whether a member joined the belief at this tick (heard again, or
    /// for the first time): a view for it is made from the latest poses.
    pub joined: bool,
    /// `now − 1 − delay`: the latest tick whose updates the agent can
    /// have heard.
    pub latest: Tick,
    /// [`crate::policy::agree::SETTLE`] ticks before `latest`: the tick
    /// whose updates every connected agent has heard, relays included, by
    /// now (the poses of a view made after a member left).
    pub settled: Tick,
    /// `1 + delay`: the first tick whose handling can have heard the
    /// start poses (the first cyclic view's slots start then).
    pub first: Tick,
    /// The tick until which a planner waits for every member's start
    /// pose before it plans without some: `first + suspect_after`.
    pub patience: Tick,
    /// Whether a change that takes as many members out as it brings in
    /// is a hand-over, the joiners taking the leavers' places in the
    /// plan ([`crate::policy::agree::substitution`]): with an energy
    /// model, where such a change is a spare relieving a UAV that left
    /// for its base.
    pub hand_over: bool,
    /// With a hand-over, the reliefs on their way and the member each
    /// relieves, `(relief, leaver)`: each leaver's place goes to its own
    /// relief.
    pub pairs: &'a [(UavId, UavId)],
}

/// A decision rule, called once per tick.
pub trait Policy: Send {
    /// The point to fly toward during this tick.
    fn decide(&mut self, ctx: &Context) -> Point;
    /// Hash of the current plan, for replicated planners; 0 otherwise.
    fn plan_hash(&self) -> u64 {
        0
    }
    /// A peer's update, heard before this tick's [`Policy::decide`]
    /// (replicated planners read its view; others ignore it).
    fn hear(&mut self, _update: &PeerUpdate) {}
    /// What to tell the peers after deciding: the view the plan was made
    /// from, and the whole view when a peer needs it.
    fn gossip(&mut self) -> (ViewId, Option<View>) {
        (ViewId::NONE, None)
    }
    /// Taking `leaver`'s place in the current plan, for a relief of
    /// [`crate::endurance`]: the ticks a UAV at `from` flying `speed`
    /// needs to be there, and the point a UAV at `ctx.pose` flies toward
    /// now to get there (or, there, to stay in it). Every agent on the
    /// plan computes the same ticks, so the leaver leaves when its relief
    /// is in its place. `None`: no place of `leaver`'s in the plan (a
    /// policy without one: the leaver leaves at the relief's launch).
    fn relief(
        &self,
        _ctx: &Context,
        _leaver: UavId,
        _from: Point,
        _speed: f64,
    ) -> Option<(Tick, Point)> {
        None
    }
    /// Whether it is a replicated planner, which needs [`Heard`].
    fn replicated(&self) -> bool {
        false
    }
}

/// What a policy needs to be built for one UAV.
pub struct BuildArgs {
    pub uav: UavId,
    pub speed: f64,
    /// The agent's own seeded stream (purpose `Policy`).
    pub rng: ChaCha8Rng,
    /// Scenario seed and trial, for streams every agent must share
    /// (replicated planning draws `stream(seed, trial, 0, Purpose::Plan)`).
    pub seed: u64,
    pub trial: u64,
    /// The fleet's speeds, when UAVs differ ([`Fleet`]); `None`: every
    /// UAV flies `speed`.
    pub fleet: Option<Fleet>,
    /// Per-cell priority weights by cell id (`surveil_world::priority`);
    /// `None`: every cell weighs 1.
    pub priorities: Option<CellWeights>,
    /// The scenario's bound and its swarm's spacing, the units of scaled
    /// weights ([`crate::scale`]).
    pub scale: crate::scale::SwarmScale,
}

impl BuildArgs {
    /// The target weight this UAV flies: see [`w0_for`].
    pub fn w0(&self, given: Option<f64>) -> f64 {
        w0_for(given, self.fleet.as_ref(), self.uav, self.speed)
    }

    /// `V/V_i`, what a weight written at the scenario's speed is
    /// multiplied by for this UAV ([`Fleet::own_scale`]; 1 without a
    /// fleet).
    pub fn own_scale(&self) -> f64 {
        self.fleet.as_ref().map_or(1.0, |f| f.own_scale(self.uav))
    }
}

/// Per-cell priority weights by cell id, shared by a policy and its agent.
pub type CellWeights = std::sync::Arc<[f64]>;

/// The speeds of a heterogeneous fleet, as every agent is told them.
///
/// **Distances in time.** A policy weighs distance against age, and an
/// age is ticks: a distance counts as the time it takes to fly. The
/// target weight's default `−1/V_i` is already a time (own speed `V_i`);
/// weights written in a scenario are in ticks per unit distance at the
/// scenario's `[uav] speed` `V`, so a UAV of speed `V_i` flies them times
/// `V/V_i` ([`Fleet::own_scale`]). MRP's peer term measures the nearest
/// peer in time too: peer `k` at `d_kj` counts as `d_kj·V_i/V_k`, the
/// length this UAV would fly while `k` flies to the cell.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Fleet {
    /// Speed of every UAV of the roster, by id.
    pub speeds: Vec<f64>,
    /// The scenario's `[uav] speed`, the unit of written weights.
    pub nominal: f64,
}

impl Fleet {
    /// Speed of `uav` (`fallback` beyond the roster).
    pub fn speed(&self, uav: UavId, fallback: f64) -> f64 {
        self.speeds.get(uav as usize).copied().unwrap_or(fallback)
    }

    /// `V/V_i`: what a written weight is multiplied by for `uav`.
    pub fn own_scale(&self, uav: UavId) -> f64 {
        self.nominal / self.speed(uav, self.nominal)
    }
}

/// The speed of `uav` under an optional fleet.
pub fn speed_of(fleet: Option<&Fleet>, uav: UavId, fallback: f64) -> f64 {
    fleet.map_or(fallback, |f| f.speed(uav, fallback))
}

/// The target weight UAV `uav` flies at its own speed `speed`: a written
/// `w0`, given in ticks per unit distance at the scenario's speed, scaled
/// to the UAV's own ([`Fleet::own_scale`]); else the default for its own
/// speed ([`default_w0`]). Every policy that weighs distance against age
/// takes its `w0` from here.
pub fn w0_for(given: Option<f64>, fleet: Option<&Fleet>, uav: UavId, speed: f64) -> f64 {
    match given {
        Some(w) => w * fleet.map_or(1.0, |f| f.own_scale(uav)),
        None => default_w0(speed),
    }
}

/// The paper's target weight `w0 = −1/V` ticks per unit distance: from
/// the two-cell analysis (§2, Fig. 4), a cell `d` away is worth `d/V`
/// ticks less, the time it takes to get there. The one place this default
/// is written; every policy that weighs distance against age (target, sum
/// of value, MRP, SD's in-rectangle target) takes it from here.
pub fn default_w0(speed: f64) -> f64 {
    -1.0 / speed
}

/// Least heading change first, then lower cell id: the paper's tie-break
/// among equally valued cells. A cell under the UAV (no bearing) ranks
/// last, so a UAV with nothing better to do keeps flying.
pub fn heading_change(pose: &Pose, to: Point) -> f64 {
    if pose.pos.dist2(to) < 1e-18 {
        return std::f64::consts::PI + 1.0;
    }
    surveil_world::geometry::wrap_angle(pose.pos.bearing_to(to) - pose.heading).abs()
}

/// Values closer than this (relative) are ties.
pub const TIE_EPS: f64 = 1e-9;

/// Keeps the running best `(value, heading change, cell)`.
#[derive(Clone, Copy, Debug)]
pub struct Best {
    pub value: f64,
    pub turn: f64,
    pub cell: u32,
}

impl Best {
    pub const NONE: Best = Best {
        value: f64::NEG_INFINITY,
        turn: f64::INFINITY,
        cell: u32::MAX,
    };

    /// Offers a candidate; `turn` is computed only when the value ties.
    pub fn offer(&mut self, value: f64, cell: u32, turn: impl FnOnce() -> f64) {
        let tol = TIE_EPS * value.abs().max(1.0);
        if value > self.value + tol {
            *self = Best {
                value,
                turn: turn(),
                cell,
            };
        } else if value >= self.value - tol {
            let t = turn();
            if t < self.turn - 1e-12 || (t <= self.turn + 1e-12 && cell < self.cell) {
                *self = Best {
                    value: self.value.max(value),
                    turn: t,
                    cell,
                };
            }
        }
    }
}
