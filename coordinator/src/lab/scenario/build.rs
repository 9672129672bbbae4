//! What a checked scenario turns into: its grid, its variants, and one
//! [`TrialSetup`] per (variant, trial). [`Scenario::trial`] is the only
//! place a `TrialSetup` is made; tuning, the examples, the benches and the
//! tests all build their trials through it.

use super::{AgesKind, Scenario, StartKind};
use crate::runtime::TrialSetup;
use serde::Serialize;
use surveil_agents::PolicySpec;
use surveil_world::initial::InitialAges;
use surveil_world::motion::MotionSpec;
use surveil_world::rng::{Purpose, below, stream, uniform};
use surveil_world::sensor::SensingRule;
use surveil_world::world::VehicleSpec;
use surveil_world::{Grid, Point, Pose, WorldConfig};

/// A variant resolved: its name, policy (distance models completed with
/// the vehicle's turn radius) and motion model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResolvedVariant {
    pub name: String,
    pub policy: PolicySpec,
    pub motion: MotionSpec,
}

impl Scenario {
    /// Cell side: `area.cell`, or `2·r_sensor` (they must agree).
    pub fn cell_side(&self) -> f64 {
        self.area.cell.unwrap_or(2.0 * self.area.r_sensor)
    }

    /// Cells across and up: the area is a whole number of cells (within
    /// [`super::validate::WHOLE_CELLS_TOL`] of one, which rounding absorbs).
    pub fn grid_dims(&self) -> (u32, u32) {
        let c = self.cell_side();
        let n = |len: f64| (len / c).round().clamp(1.0, u32::MAX as f64) as u32;
        (n(self.area.width), n(self.area.height))
    }

    pub fn grid(&self) -> Grid {
        let (nx, ny) = self.grid_dims();
        Grid::new(nx, ny, self.cell_side())
    }

    /// Every UAV's speed, by id: its `[[uav.fleet]]` group's, else
    /// `uav.speed`.
    pub fn speeds(&self) -> Vec<f64> {
        if self.uav.fleet.is_empty() {
            return vec![self.uav.speed; self.uav.count as usize];
        }
        self.uav
            .fleet
            .iter()
            .flat_map(|g| std::iter::repeat_n(g.speed.unwrap_or(self.uav.speed), g.count as usize))
            .collect()
    }

    /// UAV `i`'s motion model when the variant flies `motion`: its fleet
    /// group's own, else `motion`.
    pub fn motion_of(&self, i: usize, motion: &MotionSpec) -> MotionSpec {
        let mut first = 0;
        for g in &self.uav.fleet {
            if i < first + g.count as usize {
                return g.motion.clone().unwrap_or_else(|| motion.clone());
            }
            first += g.count as usize;
        }
        motion.clone()
    }

    /// The scenario's sensing rule.
    pub fn sensing(&self) -> SensingRule {
        self.sensing.rule
    }

    /// The lower bound on the worst age proven for the scenario's sensing
    /// rule: `cells · c / ΣV_i` ticks under dwell, `cells / UAVs` under
    /// tick, the area argument's under swept (see `surveil_world::bound`;
    /// a fleet has one cell size, so one `c`).
    pub fn lower_bound(&self) -> f64 {
        self.lower_bound_under(self.sensing())
    }

    /// The lower bound as if the scenario sensed by `rule`.
    pub fn lower_bound_under(&self, rule: SensingRule) -> f64 {
        surveil_world::bound::lower_bound(rule, self.grid().len(), self.cell_side(), &self.speeds())
    }

    /// The UAVs alive over the measured window, by id: every UAV but those
    /// planned to fail during the run (`[[failures]]` before its last
    /// tick). A failure inside the window leaves that window to more UAVs
    /// for a while; the survivors' bound is still the one the swarm is
    /// left with.
    pub fn alive_uavs(&self) -> Vec<usize> {
        (0..self.uav.count as usize)
            .filter(|&i| {
                !self
                    .failures
                    .iter()
                    .any(|f| f.uav as usize == i && f.tick < self.ticks)
            })
            .collect()
    }

    /// [`Scenario::lower_bound`] of the UAVs alive over the measured
    /// window ([`Scenario::alive_uavs`]), when planned failures leave
    /// fewer than the fleet; `None` when every UAV stays (or none does).
    pub fn alive_lower_bound(&self) -> Option<f64> {
        let alive = self.alive_uavs();
        if alive.len() == self.uav.count as usize || alive.is_empty() {
            return None;
        }
        let speeds = self.speeds();
        let speeds: Vec<f64> = alive.iter().map(|&i| speeds[i]).collect();
        Some(surveil_world::bound::lower_bound(
            self.sensing(),
            self.grid().len(),
            self.cell_side(),
            &speeds,
        ))
    }

    /// The units of scaled weights (`surveil_agents::scale`): the full
    /// fleet's bound and spacing, as every agent computes them.
    pub fn swarm_scale(&self) -> surveil_agents::scale::SwarmScale {
        surveil_agents::scale::SwarmScale::of(&self.grid(), self.sensing(), &self.speeds())
    }

    /// The bound a summary's `ratio` is taken against: the alive UAVs'
    /// ([`Scenario::alive_lower_bound`]), else the fleet's.
    pub fn ratio_bound(&self) -> f64 {
        self.alive_lower_bound()
            .unwrap_or_else(|| self.lower_bound())
    }

    /// Whether the run ends before any age can reach its bound: every
    /// cell counts as seen at tick 0, so no age exceeds the ticks flown,
    /// and with fewer ticks than [`Scenario::ratio_bound`] the ratio is
    /// below 1 whatever the policy does; it is not a result. (A measured
    /// window shorter than the bound is not itself a problem: the bound
    /// holds at any measured tick at least a bound after the start.)
    pub fn shorter_than_bound(&self) -> bool {
        (self.ticks as f64) < self.ratio_bound()
    }

    /// With `[priorities]`: the lower bound on the maximum weighted age
    /// under the scenario's rule, `max(c · Σ_j w_j / ΣV_i, max_j w_j)` under
    /// dwell (`surveil_world::bound::weighted_lower_bound`).
    pub fn weighted_lower_bound(&self) -> Option<f64> {
        let p = self.priorities.as_ref().filter(|p| !p.is_empty())?;
        let w = p.weights(&self.grid());
        Some(surveil_world::bound::weighted_lower_bound(
            self.sensing(),
            &w,
            self.cell_side(),
            &self.speeds(),
        ))
    }

    /// The worst age of the cyclic strategy (UAVs evenly spaced on the
    /// closed tour of `surveil_world::tour`): `steps · c / (UAVs · V)`
    /// ticks, 626/m on Table 1's grid; `None` when the scenario's vehicle
    /// has a turn radius (no flyable tour is built for it). A fleet is
    /// spaced at its slowest member's pace (`steps · c / (m · V_min)`).
    pub fn cyclic_bound(&self) -> Option<f64> {
        let speeds = self.speeds();
        let turns = (0..speeds.len()).any(|i| {
            self.motion_of(i, &self.motion)
                .turn_radius(speeds[i])
                .is_some()
        });
        if turns {
            return None;
        }
        let steps = surveil_world::tour::steps(&self.grid());
        Some(surveil_world::bound::cyclic_bound(
            steps,
            self.cell_side(),
            &speeds,
        ))
    }

    /// The variants in file order (the single `[policy]` as one variant).
    pub fn variants(&self) -> Vec<ResolvedVariant> {
        if let Some(p) = &self.policy {
            return vec![self.resolve(None, p, &self.motion)];
        }
        self.variants
            .iter()
            .map(|v| {
                self.resolve(
                    v.name.clone(),
                    &v.policy,
                    v.motion.as_ref().unwrap_or(&self.motion),
                )
            })
            .collect()
    }

    /// A variant flying `policy` with the scenario's own motion model
    /// (for tuning and the examples).
    pub fn variant_with(&self, name: &str, policy: &PolicySpec) -> ResolvedVariant {
        self.resolve(Some(name.to_owned()), policy, &self.motion)
    }

    fn resolve(
        &self,
        name: Option<String>,
        policy: &PolicySpec,
        motion: &MotionSpec,
    ) -> ResolvedVariant {
        let radius = motion.turn_radius(self.uav.speed);
        ResolvedVariant {
            name: name.unwrap_or_else(|| policy.label()),
            policy: policy.clone().resolved(radius),
            motion: motion.clone(),
        }
    }

    /// Start poses of trial `trial` (the same for every variant).
    pub fn starts(&self, seed: u64, trial: u64) -> Vec<Pose> {
        let grid = self.grid();
        let mut rng = stream(seed, trial, 0, Purpose::Starts);
        let turn = std::f64::consts::PI;
        (0..self.uav.count as usize)
            .map(|i| match self.uav.start {
                StartKind::Random => {
                    let cell = below(&mut rng, grid.len() as u64) as u32;
                    let heading = uniform(&mut rng, -turn, turn);
                    Pose {
                        pos: grid.centre(cell),
                        heading,
                    }
                }
                StartKind::RandomPoint => {
                    let pos = Point::new(
                        uniform(&mut rng, 0.0, grid.width()),
                        uniform(&mut rng, 0.0, grid.height()),
                    );
                    let heading = uniform(&mut rng, -turn, turn);
                    Pose { pos, heading }
                }
                StartKind::Corner => Pose {
                    pos: grid.centre(0),
                    heading: 0.0,
                },
                StartKind::Explicit => {
                    let p = &self.uav.positions[i];
                    Pose {
                        pos: grid.clamp(Point::new(p[0], p[1])),
                        heading: 0.0,
                    }
                }
            })
            .collect()
    }

    /// The initial ages, as a recipe each map is built from.
    pub fn initial_ages(&self) -> InitialAges {
        match self.ages.initial {
            AgesKind::Zero => InitialAges::Zero,
            AgesKind::Random => InitialAges::Random {
                max: self.ages.max.unwrap_or(0).clamp(0, u32::MAX as i64) as u32,
            },
        }
    }

    /// Everything trial `trial` of `variant` needs, for seed `seed`: the
    /// only constructor of [`TrialSetup`].
    pub fn trial(&self, variant: &ResolvedVariant, seed: u64, trial: u64) -> TrialSetup {
        let fleet = if self.uav.fleet.is_empty() {
            vec![]
        } else {
            self.speeds()
                .into_iter()
                .enumerate()
                .map(|(i, speed)| VehicleSpec {
                    speed,
                    motion: self.motion_of(i, &variant.motion),
                })
                .collect()
        };
        TrialSetup {
            seed,
            trial,
            world: WorldConfig {
                grid: self.grid(),
                r_sensor: self.area.r_sensor,
                speed: self.uav.speed,
                sensing: self.sensing(),
                motion: variant.motion.clone(),
                ticks: self.ticks,
                fleet,
                priorities: self.priorities.clone().filter(|p| !p.is_empty()),
                energy: self.energy_of(seed, trial),
            },
            starts: self.starts(seed, trial),
            initial: self.initial_ages(),
            policy: variant.policy.clone(),
            warmup: self.warmup,
            record_paths: None,
            trace: None,
            failures: self.failures.clone(),
            comms: self.comms.clone(),
            deadline_ms: self.runtime.deadline_ms,
        }
    }
}
