//! Run modes. There is one so far:
//! - [`inline`]: world and agents driven in one thread, message by message.

pub mod inline;

use surveil_agents::AgentConfig;
use surveil_world::{AgeMap, Pose, WorldConfig};

/// Everything one trial needs, fully resolved from a scenario and a seed:
/// the same value drives every run mode.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TrialSetup {
    pub trial: u64,
    pub world: WorldConfig,
    pub starts: Vec<Pose>,
    pub initial: AgeMap,
    pub agents: Vec<AgentConfig>,
    /// Ticks excluded from the worst-age window.
    pub warmup: i64,
    /// Keep the UAV paths for pictures.
    pub record_paths: bool,
}

/// What a trial produced.
#[derive(Clone, Debug)]
pub struct TrialOutcome {
    pub series: surveil_world::metrics::Series,
    pub metrics: surveil_world::metrics::RunMetrics,
    pub paths: Option<Vec<Vec<surveil_world::Point>>>,
}
