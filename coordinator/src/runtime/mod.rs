//! Run modes. There are four, and for one setup they must produce the
//! same [`TrialOutcome`] (metrics and events; only [`Timing`] differs):
//! - [`inline`]: world and agents driven in one thread, message by message;
//! - [`threads`]: the world and every agent on their own thread, talking
//!   over crossbeam channels;
//! - [`processes`]: one world process and one process per UAV, talking
//!   over iceoryx2 shared memory;
//! - `zenoh` (cargo feature `zenoh`): one world process and one process
//!   per UAV, talking over zenoh on the network (the loopback here; other
//!   hosts with `surveil world` / `surveil agent`).
//!
//! [`lockstep`] is the world-side loop the two concurrent modes share.

pub mod inline;
pub mod lockstep;
pub mod processes;
pub mod threads;
pub mod transport;
pub mod zenoh;

use serde::{Deserialize, Serialize};
use surveil_agents::{AgentConfig, PolicySpec};
use surveil_world::failure::{FailurePlan, FailurePlanError, FailureSpec, RunEvents};
use surveil_world::initial::InitialAges;
use surveil_world::messages::UavId;
use surveil_world::{AgeMap, Pose, WorldConfig};

/// How a trial's world and agents run (`--mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunMode {
    /// One thread, no transport: the fastest, and the reference.
    #[default]
    Inline,
    /// A thread per agent, crossbeam channels.
    Threads,
    /// A process per agent and one for the world, iceoryx2.
    Processes,
    /// A process per agent and one for the world, zenoh over TCP on the
    /// loopback (needs the `zenoh` cargo feature).
    Zenoh,
}

/// Runs one trial in `mode` (processes mode with default options).
pub fn run_trial(mode: RunMode, setup: &TrialSetup) -> Result<TrialOutcome, RunError> {
    match mode {
        RunMode::Inline => Ok(inline::try_run_trial(setup)?),
        RunMode::Threads => threads::run_trial(setup),
        RunMode::Processes => processes::run_trial(setup, &processes::ProcessOptions::default()),
        RunMode::Zenoh => zenoh::run_trial(setup, &zenoh::ZenohOptions::default()),
    }
}

/// Everything one trial needs, fully resolved from a scenario and a seed:
/// the same value drives every run mode, and processes mode hands it to
/// each child as is. What the world and every agent share is stored once;
/// each agent's own configuration is derived from it ([`TrialSetup::agent`]),
/// and the maps are built from the [`InitialAges`] recipe where they live.
///
/// Made only by `Scenario::trial` (hence `non_exhaustive`).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[non_exhaustive]
pub struct TrialSetup {
    /// Scenario seed and trial index: every random stream of the trial
    /// derives from them.
    pub seed: u64,
    pub trial: u64,
    pub world: WorldConfig,
    /// One start pose per UAV, in id order.
    pub starts: Vec<Pose>,
    pub initial: InitialAges,
    /// The policy every agent flies (per-UAV weights inside it).
    pub policy: PolicySpec,
    /// Ticks excluded from the worst-age window.
    pub warmup: i64,
    /// Keep the UAV paths for pictures: the last this many positions of
    /// each UAV (`usize::MAX`: all of them), none when `None`.
    pub record_paths: Option<usize>,
    /// Record a trace of the trial (`surveil run --trace`); it changes
    /// nothing else of the outcome.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trace: Option<TraceRequest>,
    /// Planned failures (scenario `[[failures]]`).
    pub failures: Vec<FailureSpec>,
    /// Links between agents (scenario `[comms]`).
    pub comms: surveil_world::comms::CommsSpec,
    /// How long the world waits for each tick's commands, in ms
    /// (scenario `[runtime] deadline_ms`).
    pub deadline_ms: u64,
}

impl TrialSetup {
    /// Number of UAVs.
    pub fn uavs(&self) -> usize {
        self.starts.len()
    }

    /// The initial map (every agent and the world build their own).
    pub fn initial_map(&self) -> AgeMap {
        self.initial.map(&self.world.grid, self.seed, self.trial)
    }

    /// The configuration of UAV `uav`'s agent.
    /// In a fleet it flies its own speed and knows everyone's.
    pub fn agent(&self, uav: UavId) -> AgentConfig {
        let fleet = (!self.world.fleet.is_empty()).then(|| surveil_agents::decide::Fleet {
            speeds: self.world.fleet.iter().map(|v| v.speed).collect(),
            nominal: self.world.speed,
        });
        AgentConfig {
            uav,
            roster: self.uavs(),
            grid: self.world.grid,
            r_sensor: self.world.r_sensor,
            sensing: self.world.sensing,
            speed: self.world.vehicle(uav as usize).0,
            fleet,
            priorities: self.world.priorities.clone(),
            policy: self.policy.clone(),
            initial: self.initial_map(),
            seed: self.seed,
            trial: self.trial,
            comms: self.comms.clone(),
            endurance: self.endurance(),
        }
    }

    /// What every agent is told of endurance, with an energy model.
    fn endurance(&self) -> Option<surveil_agents::endurance::EnduranceConfig> {
        let e = self.world.energy.as_ref()?;
        let grid = &self.world.grid;
        let corners = [
            (0.0, 0.0),
            (grid.width(), 0.0),
            (0.0, grid.height()),
            (grid.width(), grid.height()),
        ];
        let far = e
            .bases
            .iter()
            .flat_map(|b| corners.map(|(x, y)| b.pos().dist(surveil_world::Point::new(x, y))))
            .fold(0.0, f64::max);
        let slowest = (0..self.uavs())
            .map(|i| self.world.vehicle(i).0)
            .fold(f64::INFINITY, f64::min);
        Some(surveil_agents::endurance::EnduranceConfig {
            transit: (far / slowest).ceil(),
            hush: (self.comms.suspect_after as surveil_world::Tick - 1).max(0),
            delay: self.comms.delay as surveil_world::Tick,
            tanks: e.uavs.clone(),
            speeds: (0..self.uavs()).map(|i| self.world.vehicle(i).0).collect(),
            bases: e.bases.iter().map(|b| b.pos()).collect(),
            airborne: self.uavs() - e.spares as usize,
        })
    }

    /// The failure plan and the referee of this trial (watching the ends
    /// of the scenario's partitions); fails only on an invalid plan.
    pub fn referee(
        &self,
    ) -> Result<(FailurePlan, surveil_world::failure::Referee), FailurePlanError> {
        let n = self.uavs();
        let plan = FailurePlan::new(&self.failures, n)?;
        let ends = self.comms.partitions.iter().map(|p| p.to);
        let mut referee = surveil_world::failure::Referee::new(plan.clone(), n)
            .with_partition_ends(ends)
            .with_links(&self.comms, self.seed, self.trial);
        if self.trace.is_some() {
            referee = referee.record_trace(&self.comms.partitions);
        }
        Ok((plan, referee))
    }

    /// The world at tick 0.
    pub fn new_world(&self) -> surveil_world::World {
        let mut world =
            surveil_world::World::new(self.world.clone(), &self.starts, self.initial_map());
        if let Some(keep) = self.record_paths {
            world.record_paths(keep);
        }
        world
    }
}

/// What a traced trial records beyond the world's side
/// ([`surveil_world::trace`]).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TraceRequest {
    /// The agents whose whole belief map is followed (every raise of a
    /// cell), where the run mode holds the agents (inline); every agent's
    /// believed max age is recorded there anyway.
    pub belief_maps: Vec<UavId>,
}

/// 1000 ms: a healthy agent answers most ticks in well under a
/// millisecond, so a miss means a failure, not a slow tick, even on a
/// loaded 2-core machine running 30 agent processes; the cost is one
/// second of waiting per planned failure, paid once since a declared UAV
/// is not awaited again. A tick that plans takes longer: an agent still
/// computing at the deadline is waited for (`transport::busy`).
pub const DEFAULT_DEADLINE_MS: u64 = 1000;

/// The shortest deadline accepted: below 100 ms a loaded machine misses
/// ticks of healthy agents, which would then be declared failed.
pub const MIN_DEADLINE_MS: u64 = 100;

fn default_deadline_ms() -> u64 {
    DEFAULT_DEADLINE_MS
}

/// A scenario's `[runtime]` table: how the concurrent modes behave.
/// It changes no result as long as healthy agents meet the deadline; an
/// agent that misses it is declared failed and recorded as an unplanned
/// failure in the summary, so a deadline too short for the machine shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuntimeSpec {
    /// See [`TrialSetup::deadline_ms`] and [`DEFAULT_DEADLINE_MS`].
    #[serde(default = "default_deadline_ms")]
    pub deadline_ms: u64,
}

impl Default for RuntimeSpec {
    fn default() -> Self {
        Self {
            deadline_ms: DEFAULT_DEADLINE_MS,
        }
    }
}

impl RuntimeSpec {
    /// `deadline_ms` from [`MIN_DEADLINE_MS`] to one hour.
    pub fn check(&self) -> surveil_world::check::Checked {
        surveil_world::check::int_in("deadline_ms", self.deadline_ms, MIN_DEADLINE_MS, 3_600_000)
    }
}

/// What a trial produced. Everything except `timing` depends only on the
/// setup: it is identical in every mode and every run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrialOutcome {
    pub series: surveil_world::metrics::Series,
    pub metrics: surveil_world::metrics::RunMetrics,
    pub paths: Option<Vec<surveil_world::paths::PathTail>>,
    /// Failures, deadline misses and plan agreement.
    pub events: RunEvents,
    /// With an energy model: airborne ticks, landings, energy-outs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub endurance: Option<surveil_world::energy::EnduranceRecord>,
    /// The trace, when the setup asked for one; never part of
    /// `summary.json`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trace: Option<surveil_world::trace::Trace>,
    /// Wall-clock figures: never part of `summary.json`, which must be
    /// byte-identical across modes and runs.
    pub timing: Timing,
}

impl TrialOutcome {
    /// What a finished world and its referee recorded, with the mode's
    /// wall-clock figures: the one place every mode assembles its outcome.
    pub fn of(
        world: &surveil_world::World,
        referee: surveil_world::failure::Referee,
        warmup: i64,
        timing: Timing,
    ) -> Self {
        let (events, trace) = referee.into_parts();
        Self {
            metrics: world.series().summarise(warmup),
            series: world.series().clone(),
            paths: world.paths(),
            events,
            endurance: world.endurance(),
            trace,
            timing,
        }
    }
}

/// Wall-clock figures of one trial (all zero in inline mode, which has
/// no messaging to measure except the whole run).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// The mode that measured them.
    pub mode: RunMode,
    /// Wall time of the lockstep loop, tick 0 to the end, in ms.
    pub run_ms: f64,
    /// Time from publishing `Tick(t)` to holding every awaited
    /// `Command(t)`, per tick, in µs: mean, median, 99th percentile, max.
    pub tick_latency_us: LatencyStats,
    /// Per declared failure `(uav, ms)`: from the crash injection (or, for
    /// a silent or late UAV, from publishing the tick it missed) to the
    /// declaration.
    pub detection_ms: Vec<(u32, f64)>,
}

/// Summary of a latency sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LatencyStats {
    pub mean: f64,
    pub p50: f64,
    pub p99: f64,
    pub max: f64,
}

impl LatencyStats {
    /// Summarises a sample (any order); all zero when empty.
    pub fn of(sample: &mut [f64]) -> Self {
        if sample.is_empty() {
            return Self::default();
        }
        sample.sort_by(f64::total_cmp);
        let at = |q: f64| sample[((sample.len() - 1) as f64 * q).round() as usize];
        Self {
            mean: sample.iter().sum::<f64>() / sample.len() as f64,
            p50: at(0.5),
            p99: at(0.99),
            max: sample[sample.len() - 1],
        }
    }
}

/// Why a threads or processes trial could not run to its end.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The setup's failure plan is invalid.
    #[error("invalid failure plan: {0}")]
    Plan(#[from] surveil_world::failure::FailurePlanError),
    /// A transport could not be set up or used.
    #[error("transport: {0}")]
    Transport(#[from] crate::runtime::transport::TransportError),
    /// An agent could not send what it decided.
    #[error("agent {uav} at tick {t}, {op}: {source}")]
    AgentLink {
        uav: u32,
        t: surveil_world::Tick,
        op: &'static str,
        source: crate::runtime::transport::TransportError,
    },
    /// A message could not be decoded.
    #[error("undecodable {what}: {source}")]
    Decode {
        what: &'static str,
        source: surveil_world::messages::codec::DecodeError,
    },
    /// A file of the run directory could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    /// A child process could not be started, or ended badly.
    #[error("{role} process: {detail}")]
    Child { role: String, detail: String },
    /// An agent thread panicked.
    #[error("agent thread {uav} panicked: {message}")]
    AgentPanic { uav: u32, message: String },
    /// The mode needs a cargo feature this build lacks.
    #[error(
        "this surveil was built without the `{0}` cargo feature (build it with `--features {0}`)"
    )]
    NotBuilt(&'static str),
    /// Something did not happen within its bound.
    #[error("timed out after {ms} ms waiting for {what}")]
    Timeout { what: String, ms: u64 },
}

#[cfg(test)]
mod tests {
    use crate::lab::scenario::Scenario;

    /// What a processes-mode child reads holds no map: its size does not
    /// grow with the grid (a million cells here) or with the swarm.
    #[test]
    fn a_setup_carries_no_map_copy() {
        let text = "ticks = 10\n[area]\nr_sensor = 0.0005\n[uav]\ncount = 20\nspeed = 0.001\n[ages]\ninitial = \"random\"\nmax = 99\n[policy]\npolicy = \"target\"\n";
        let sc = Scenario::parse(text, std::path::Path::new("big.toml")).unwrap();
        assert_eq!(sc.grid().len(), 1_000_000);
        let setup = sc.trial(&sc.variants()[0], 1, 0);
        let json = serde_json::to_vec(&setup).unwrap();
        assert!(json.len() < 10_000, "{} bytes", json.len());
        assert_eq!(setup.agent(3).initial, setup.initial_map());
    }
}
