//! What a UAV sees. There are three rules, one per scenario
//! (`[sensing] rule`), applied alike by the world's true map and by every
//! agent's belief (an agent is told what its own UAV saw, in `Tick(t)`,
//! and SD's simulated partition estimate senses by the same rule):
//!
//! - [`tick`]: at each tick a UAV sees the cell that holds its position,
//!   the paper's discrete model. Bound: `cells / UAVs`.
//! - [`swept`]: a cell whose centre comes within `r_sensor` of the path
//!   flown during the tick. Bound: what the area argument of its module
//!   proves, under half of `cells · c / Σ V`.
//! - [`dwell`]: a cell is seen once a UAV has been inside its square for
//!   `c/V` ticks in one visit. Bound: `cells · c / Σ V`.
//!
//! Each rule's module states the argument for its bound;
//! [`crate::bound`] computes them. The footprint is the cell in every rule
//! ("the sensor footprint equals the cell dimensions", paper note 3).
//!
//! **Which rule is the paper's.** The paper's text describes the discrete
//! one: "the sensor footprint equals the cell size in all cases" (§4),
//! "the UAV travels from one cell center to the next one" (note 14), "at
//! best a UAV can sense one cell at each time step" (§3) with the lower
//! bound "the total number of cells in the domain divided by the number
//! of UAVs" (note 17). The paper's experiments name `rule = "tick"`.
//!
//! **The default is `dwell`**, for a scenario that names no rule and for
//! the experiments beyond the paper: it is the only rule under which a
//! UAV's speed is what it can see (a slow UAV sees less, so fleets,
//! turn-limited vehicles and speeds other than one cell a tick are
//! measured honestly), and no path sees more than its own swath. Under
//! `tick` a UAV at two cells a tick skips every other cell and one at half
//! a cell sees its cell twice; under `swept` a path along a cell boundary
//! sees two rows at once.
//!
//! **Timing, every rule.** A sighting at instant `τ = t + f` counts for
//! tick `⌊τ⌋`: [`Credits::passed`] (seen at `t`) or [`Credits::end`] (exactly
//! at the tick's end, seen at `t + 1`). The metrics take the max age of
//! tick `t + 1` after the `passed` credits and before the `end` ones
//! ([`crate::metrics`]), so a perfect cycle of `N` cells at one cell a
//! tick peaks at exactly `N` under every rule.

pub mod dwell;
pub mod swept;
pub mod tick;

pub use dwell::{DwellSensor, SLACK};
pub use swept::SweptSensor;
pub use tick::TickSensor;

use crate::check::Checked;
use crate::geometry::{Point, TimedPoint};
use crate::grid::{CellId, Grid};
use serde::{Deserialize, Serialize};

/// Which passes count as seeing a cell (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SensingRule {
    /// The cell holding the UAV's position at each tick.
    Tick,
    /// Every cell whose centre comes within `r_sensor` of the tick's path.
    Swept,
    /// A cell after `c/V` ticks inside its square in one visit.
    #[default]
    Dwell,
}

impl SensingRule {
    /// Every rule, in the order the tables list them.
    pub const ALL: [SensingRule; 3] = [SensingRule::Tick, SensingRule::Swept, SensingRule::Dwell];

    /// The name scenario files and results use.
    pub fn as_str(self) -> &'static str {
        match self {
            SensingRule::Tick => "tick",
            SensingRule::Swept => "swept",
            SensingRule::Dwell => "dwell",
        }
    }

    /// The rule named `name` (`tick`, `swept`, `dwell`).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.as_str() == name)
    }
}

impl std::fmt::Display for SensingRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `[sensing]`: the scenario's sensing rule.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensingSpec {
    /// Default [`SensingRule::Dwell`] (see the module docs for why).
    #[serde(default)]
    pub rule: SensingRule,
}

impl SensingSpec {
    /// Every rule works with every grid, speed and motion model, so there
    /// is nothing to check beyond the name, which the parser checks; kept
    /// so that the table checks itself like every other.
    pub fn check(&self) -> Checked {
        Ok(())
    }
}

/// The credits one tick earned, split by the tick they count for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Credits {
    /// Credited exactly at the tick's end: seen at `t + 1`.
    pub end: Vec<CellId>,
    /// Credited during the tick, before its end: seen at `t`. A cell may
    /// be in both lists (hovering at two cells per tick is credited at
    /// `t + ½` and `t + 1`): the world measures between the two.
    pub passed: Vec<CellId>,
}

impl Credits {
    pub fn clear(&mut self) {
        self.end.clear();
        self.passed.clear();
    }

    /// Sorts both lists and drops duplicates.
    fn finish(&mut self) {
        self.end.sort_unstable();
        self.end.dedup();
        self.passed.sort_unstable();
        self.passed.dedup();
    }
}

/// The sensing state of one vehicle under its scenario's rule.
#[derive(Clone, Debug)]
pub enum Sensor {
    Tick(TickSensor),
    Swept(SweptSensor),
    Dwell(DwellSensor),
}

impl Sensor {
    /// A vehicle at `start` at instant 0, flying `speed` length units per
    /// tick over `grid`, seeing by `rule` (`r_sensor` is the swept rule's
    /// radius).
    pub fn new(rule: SensingRule, grid: &Grid, speed: f64, r_sensor: f64, start: Point) -> Self {
        match rule {
            SensingRule::Tick => Sensor::Tick(TickSensor::new(grid, start)),
            SensingRule::Swept => Sensor::Swept(SweptSensor::new(r_sensor, start)),
            SensingRule::Dwell => Sensor::Dwell(DwellSensor::new(grid, speed, start)),
        }
    }

    /// The cells seen at tick 0 from the start position (the initial
    /// condition).
    pub fn start_cells(&self, grid: &Grid) -> Vec<CellId> {
        match self {
            Sensor::Tick(s) => s.cell().into_iter().collect(),
            Sensor::Swept(s) => s.start_cells(grid),
            Sensor::Dwell(s) => s.cell().into_iter().collect(),
        }
    }

    /// Senses one tick's flight `path` (timed points from `at = 0` to
    /// `at = 1`) into `out`, sorted and without duplicates.
    pub fn sense(&mut self, grid: &Grid, path: &[TimedPoint], out: &mut Credits) {
        match self {
            Sensor::Tick(s) => s.sense(grid, path, out),
            Sensor::Swept(s) => s.sense(grid, path, out),
            Sensor::Dwell(s) => s.sense(grid, path, out),
        }
    }

    /// A cell whose credit is already certain though not yet earned, with
    /// the vehicle at `pos`: only the dwell rule credits a cell after the
    /// vehicle reaches it ([`DwellSensor::committed`]); the others credit
    /// the cell under the vehicle at once.
    pub fn committed(&self, grid: &Grid, pos: Point) -> Option<CellId> {
        match self {
            Sensor::Dwell(s) => s.committed(grid, pos),
            _ => None,
        }
    }
}
