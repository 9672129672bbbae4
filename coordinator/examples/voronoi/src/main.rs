//! A policy of one's own, run by the whole `surveil` command line.
//!
//! **Voronoi**: each UAV takes the cells nearer to it than to any peer it
//! hears (its Voronoi region, from the peers' positions of the last tick)
//! and flies to the one of highest value `age − k·(ticks to fly there)`,
//! ties going to the least heading change, then the lower cell id, as
//! the shipped policies break them. `k` is tunable: `voronoi tune
//! voronoi.toml` finds it with ISIS.
//!
//! Everything else (scenario files, every run mode, link models,
//! failures, sweeps, traces, reports) comes with
//! [`surveil_coordinator::cli::main_with`]: this binary is `surveil` with
//! one more policy. Processes and zenoh mode start this same binary for
//! the world and each agent, so every process knows `policy = "voronoi"`.

use serde::{Deserialize, Serialize};
use std::process::ExitCode;
use surveil_agents::decide::{Best, heading_change};
use surveil_agents::{BuildArgs, Context, Policy, PolicyDef, Registry, Tunable, TuneEnv};
use surveil_world::Point;
use surveil_world::check::{Checked, finite};

/// `policy = "voronoi"` in a scenario file, with its one parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VoronoiSpec {
    /// Ticks of value a cell loses per tick of flight to it. 1 (the
    /// default): the paper's `w0 = −1/V`, a cell is worth what it will be
    /// when the UAV gets there; 0: the oldest cell of the region.
    #[serde(default = "one")]
    pub k: f64,
}

fn one() -> f64 {
    1.0
}

impl PolicyDef for VoronoiSpec {
    const NAME: &'static str = "voronoi";

    fn check(&self) -> Checked {
        finite("k", self.k, 1e6)
    }

    fn build(&self, _args: BuildArgs) -> Box<dyn Policy> {
        Box::new(Voronoi { k: self.k })
    }

    /// `k` in `[0, 5]`.
    fn tunable(&self, _env: &TuneEnv) -> Option<Tunable> {
        Some(Tunable {
            names: vec!["k".into()],
            start: vec![self.k],
            bounds: vec![(0.0, 5.0)],
        })
    }

    fn tuned(&self, x: &[f64], _env: &TuneEnv) -> Self {
        VoronoiSpec { k: x[0] }
    }

    /// A tuned `k` is checked against the default.
    fn reference(&self, _env: &TuneEnv) -> Option<Self> {
        Some(VoronoiSpec { k: 1.0 })
    }

    fn tuned_fields() -> &'static [&'static str] {
        &["k"]
    }
}

/// The decision of one UAV.
struct Voronoi {
    k: f64,
}

impl Policy for Voronoi {
    fn decide(&mut self, ctx: &Context) -> Point {
        let mut best = Best::NONE;
        for (j, seen) in ctx.map.last_seen_iter().enumerate() {
            let c = ctx.grid.centre(j as u32);
            let mine = ctx.pose.pos.dist2(c);
            // A cell exactly between two UAVs belongs to both.
            if ctx.peers.iter().any(|(_, p)| p.pos.dist2(c) < mine) {
                continue;
            }
            let value = (ctx.now - seen) as f64 - self.k * mine.sqrt() / ctx.speed;
            best.offer(value, j as u32, || heading_change(&ctx.pose, c));
        }
        if best.cell == Best::NONE.cell {
            // Every cell is nearer to a peer (peers all around): hold on.
            return ctx.pose.pos;
        }
        ctx.grid.centre(best.cell)
    }
}

fn main() -> ExitCode {
    surveil_coordinator::cli::main_with(Registry::shipped().with::<VoronoiSpec>())
}
