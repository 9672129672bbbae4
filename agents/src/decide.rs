//! What every policy shares: the [`Context`] it decides from, the
//! [`Policy`] trait, the paper's tie-break among equally valued cells, and
//! the one default of the target weight `w0`.

use rand_chacha::ChaCha8Rng;
use surveil_world::messages::UavId;
use surveil_world::{AgeMap, Grid, Point, Pose, Tick};

/// What a policy knows when it decides: the agent's own map copy, its own
/// pose, and the peers' poses as last heard (one tick old), sorted by id.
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
}

/// A decision rule, called once per tick.
pub trait Policy: Send {
    /// The point to fly toward during this tick.
    fn decide(&mut self, ctx: &Context) -> Point;
    /// Hash of the current plan, for replicated planners; 0 otherwise.
    fn plan_hash(&self) -> u64 {
        0
    }
    /// Told of every peer update as it is heard (`t`: the tick it was
    /// sent at), for policies that keep their own view of who is alive;
    /// nothing by default.
    fn heard(&mut self, _from: UavId, _t: Tick) {}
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
