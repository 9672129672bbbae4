//! What happened in a run, tick by tick, as values: the referee fills a
//! [`Trace`] when asked ([`crate::failure::Referee::record_trace`]), the
//! runtime adds what its agents believed ([`Beliefs`]) and writes it out
//! (the coordinator's Parquet trace). Nothing here does I/O.
//!
//! The tables are columnar (one `Vec` per column) so that recording a
//! tick is a few pushes and writing a column needs no conversion.
//!
//! Tick conventions, those of [`crate::metrics`]:
//! - a [`UavColumns`] row of tick `t` is the UAV as `Tick(t)` finds it
//!   (its pose before the integration of tick `t`) and the target it flies
//!   during tick `t`;
//! - a [`SightingColumns`] row is one credit to the true map, stamped with
//!   the tick it counts for: the max age of tick `T` is `T − min` over the
//!   cells of their latest stamp before `T` (or their initial last-seen
//!   tick, [`Trace::initial`]).

use crate::age_map::{AgeMap, Tick};
use crate::comms::Partition;
use crate::grid::CellId;
use crate::messages::{Answer, UavId};
use crate::world::World;
use serde::{Deserialize, Serialize};

/// Every UAV at every tick, in (tick, uav) order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UavColumns {
    pub tick: Vec<Tick>,
    pub uav: Vec<UavId>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub heading: Vec<f64>,
    /// The point flown toward during the tick: the accepted command's, or
    /// the one held from before when none was accepted.
    pub target_x: Vec<f64>,
    pub target_y: Vec<f64>,
    /// The vehicle flies and sees (false from a crash on).
    pub alive: Vec<bool>,
    /// The world accepted this UAV's command for the tick.
    pub answered: Vec<bool>,
    /// The accepted command's plan hash (0 without one, or planless).
    pub plan_hash: Vec<u64>,
}

impl UavColumns {
    pub fn len(&self) -> usize {
        self.tick.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tick.is_empty()
    }
}

/// Credits to the true map: cell `cell` seen by `uav`, counting for tick
/// `tick`, in the order the world took them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SightingColumns {
    pub tick: Vec<Tick>,
    pub uav: Vec<UavId>,
    pub cell: Vec<CellId>,
}

impl SightingColumns {
    pub fn len(&self) -> usize {
        self.tick.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tick.is_empty()
    }

    fn push(&mut self, tick: Tick, uav: UavId, cell: CellId) {
        self.tick.push(tick);
        self.uav.push(uav);
        self.cell.push(cell);
    }
}

/// Kinds of [`TraceEvent`]; a new kind is one variant here (its name is
/// what the trace's `kind` column holds).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// A planned crash of `uav`, injected at the start of the tick.
    Crash,
    /// A planned silence of `uav` starts: it answers nothing from this tick.
    Silent,
    /// The world declared `uav` failed: its command was missing at the
    /// tick's deadline (planned or not).
    Failed,
    /// Agent `by` declared `uav` failed (wrongly too: a false suspicion).
    Declared,
    /// Agent `by` heard `uav` again after declaring it.
    Rejoined,
    /// A scheduled partition starts; `detail` lists its groups.
    Partition,
    /// A scheduled partition ends: messages cross again from this tick.
    Heal,
    /// Agent `by` lost `count` peer updates due at this tick.
    Lost,
}

impl EventKind {
    /// Every kind, in declaration order.
    pub const ALL: [EventKind; 8] = [
        EventKind::Crash,
        EventKind::Silent,
        EventKind::Failed,
        EventKind::Declared,
        EventKind::Rejoined,
        EventKind::Partition,
        EventKind::Heal,
        EventKind::Lost,
    ];

    /// The name the trace's `kind` column holds.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Crash => "crash",
            EventKind::Silent => "silent",
            EventKind::Failed => "failed",
            EventKind::Declared => "declared",
            EventKind::Rejoined => "rejoined",
            EventKind::Partition => "partition",
            EventKind::Heal => "heal",
            EventKind::Lost => "lost",
        }
    }

    /// The kind named `name`, as [`EventKind::name`] gives it.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// One failure or link event.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TraceEvent {
    pub tick: Tick,
    pub kind: EventKind,
    /// The UAV it concerns (the failed, declared or rejoined one).
    pub uav: Option<UavId>,
    /// The agent that declared, rejoined or lost.
    pub by: Option<UavId>,
    /// Lost updates; 0 for the other kinds.
    pub count: u32,
    /// Free text (a partition's groups); empty otherwise.
    pub detail: String,
}

/// What the agents believed, recorded by a runtime that holds them
/// (inline mode): each agent's max age, and the growth of chosen agents'
/// maps.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Beliefs {
    /// Whether they were recorded at all (a runtime without access to its
    /// agents leaves them out).
    pub recorded: bool,
    /// Per agent handling `Tick(t)`: the max age of its own map at `t`,
    /// after merging that tick's sightings and peer updates.
    pub max_age: BeliefMaxAge,
    /// Per chosen agent: every raise of a cell's last-seen tick in its
    /// map, in order (`tick` when it learned it, `seen` the tick learned).
    pub learned: Learned,
    /// The agents whose maps `learned` follows.
    pub mapped: Vec<UavId>,
}

/// Columns of [`Beliefs::max_age`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BeliefMaxAge {
    pub tick: Vec<Tick>,
    pub uav: Vec<UavId>,
    pub max_age: Vec<Tick>,
}

/// Columns of [`Beliefs::learned`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Learned {
    pub tick: Vec<Tick>,
    pub uav: Vec<UavId>,
    pub cell: Vec<CellId>,
    pub seen: Vec<Tick>,
}

impl Beliefs {
    /// Records what agent `uav` believes after handling `Tick(t)`: its
    /// max age, and (if it is one of [`Beliefs::mapped`]) the cells its
    /// map raised, drained from its journal ([`AgeMap::keep_journal`]).
    pub fn agent(&mut self, t: Tick, uav: UavId, map: &AgeMap, raised: &[(CellId, Tick)]) {
        self.max_age.tick.push(t);
        self.max_age.uav.push(uav);
        self.max_age.max_age.push(map.max_age(t));
        for &(c, seen) in raised {
            self.learned.tick.push(t);
            self.learned.uav.push(uav);
            self.learned.cell.push(c);
            self.learned.seen.push(seen);
        }
    }
}

/// One trial's trace.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    pub uavs: UavColumns,
    pub sightings: SightingColumns,
    /// In tick order; within a tick: crashes and silences, failures,
    /// partition ends and starts, then each agent's declarations,
    /// rejoins and losses by agent.
    pub events: Vec<TraceEvent>,
    /// Cells whose last-seen tick at tick 0 (before any flight, the
    /// scenario's initial ages) is not 0: `(cell, last_seen)`.
    pub initial: Vec<(CellId, Tick)>,
    pub beliefs: Beliefs,
}

/// The referee's side of tracing: what it sees at each end of a tick.
#[derive(Clone, Debug, Default)]
pub(crate) struct Recorder {
    trace: Trace,
    partitions: Vec<Partition>,
}

impl Recorder {
    pub fn new(partitions: &[Partition]) -> Self {
        Self {
            trace: Trace::default(),
            partitions: partitions.to_vec(),
        }
    }

    pub fn event(&mut self, tick: Tick, kind: EventKind, uav: Option<UavId>, by: Option<UavId>) {
        self.trace.events.push(TraceEvent {
            tick,
            kind,
            uav,
            by,
            count: 0,
            detail: String::new(),
        });
    }

    /// Before the world steps tick `now` with `accepted` (sorted by
    /// UAV): the UAVs as the tick finds them, the scheduled partition
    /// events of the tick, the agents' reports; at tick 0 the initial map
    /// and the start sightings too.
    pub fn before_step(&mut self, world: &World, accepted: &[&Answer]) {
        let now = world.now();
        if now == 0 {
            self.initial(world);
            self.reserve(world);
        }
        let heals = self.partitions.iter().filter(|p| p.to == now).count();
        for _ in 0..heals {
            self.event(now, EventKind::Heal, None, None);
        }
        let starts: Vec<String> = (self.partitions.iter())
            .filter(|p| p.from == now)
            .map(|p| {
                let groups: Vec<String> = (p.groups.iter())
                    .map(|g| {
                        g.iter()
                            .map(|u| u.to_string())
                            .collect::<Vec<_>>()
                            .join(",")
                    })
                    .collect();
                groups.join(" | ")
            })
            .collect();
        for detail in starts {
            self.trace.events.push(TraceEvent {
                detail,
                ..self.blank(now, EventKind::Partition)
            });
        }
        for a in accepted {
            let by = Some(a.command.uav);
            for &of in &a.report.declared {
                self.event(now, EventKind::Declared, Some(of), by);
            }
            for &of in &a.report.rejoined {
                self.event(now, EventKind::Rejoined, Some(of), by);
            }
            if a.report.lost > 0 {
                self.trace.events.push(TraceEvent {
                    by,
                    count: a.report.lost,
                    ..self.blank(now, EventKind::Lost)
                });
            }
        }
        let u = &mut self.trace.uavs;
        for k in 0..world.uav_count() as UavId {
            let pose = world.pose(k);
            let answer = accepted.iter().find(|a| a.command.uav == k);
            let target = match answer {
                Some(a) if world.is_alive(k) => world.grid().clamp(a.command.target),
                _ => world.target(k),
            };
            u.tick.push(now);
            u.uav.push(k);
            u.x.push(pose.pos.x);
            u.y.push(pose.pos.y);
            u.heading.push(pose.heading);
            u.target_x.push(target.x);
            u.target_y.push(target.y);
            u.alive.push(world.is_alive(k));
            u.answered.push(answer.is_some());
            u.plan_hash.push(answer.map_or(0, |a| a.command.plan_hash));
        }
    }

    /// Room for every UAV row of the run, and as many sightings, so that
    /// the columns grow without copying.
    fn reserve(&mut self, world: &World) {
        let rows = (world.config().ticks.max(0) as usize).saturating_mul(world.uav_count());
        let rows = rows.min(1 << 26);
        let u = &mut self.trace.uavs;
        u.tick.reserve(rows);
        u.uav.reserve(rows);
        for c in [
            &mut u.x,
            &mut u.y,
            &mut u.heading,
            &mut u.target_x,
            &mut u.target_y,
        ] {
            c.reserve(rows);
        }
        u.alive.reserve(rows);
        u.answered.reserve(rows);
        u.plan_hash.reserve(rows);
        let s = &mut self.trace.sightings;
        s.tick.reserve(rows);
        s.uav.reserve(rows);
        s.cell.reserve(rows);
    }

    fn blank(&self, tick: Tick, kind: EventKind) -> TraceEvent {
        TraceEvent {
            tick,
            kind,
            uav: None,
            by: None,
            count: 0,
            detail: String::new(),
        }
    }

    /// The initial map and the start sightings (stamped 0), from the
    /// world at tick 0: the start cells are in the map already.
    fn initial(&mut self, world: &World) {
        self.trace.initial = (world.truth().last_seen_iter().enumerate())
            .filter(|&(_, s)| s != 0)
            .map(|(c, s)| (c as CellId, s))
            .collect();
        for k in 0..world.uav_count() as UavId {
            for &c in &world.credits(k).end {
                self.trace.sightings.push(0, k, c);
            }
        }
    }

    /// After the world stepped tick `now → now + 1`: the credits it took,
    /// `passed` ones for `now`, `end` ones for `now + 1`.
    pub fn after_step(&mut self, world: &World) {
        let next = world.now();
        for k in 0..world.uav_count() as UavId {
            let credits = world.credits(k);
            for &c in &credits.passed {
                self.trace.sightings.push(next - 1, k, c);
            }
            for &c in &credits.end {
                self.trace.sightings.push(next, k, c);
            }
        }
    }

    pub fn into_trace(self) -> Trace {
        self.trace
    }
}

#[cfg(test)]
#[path = "trace_tests.rs"]
mod tests;
