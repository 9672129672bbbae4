//! `policy = "sd"` as a scenario writes it.

use super::estimate::{self, Estimator};
use super::{SdPolicy, inside};
use crate::decide::{BuildArgs, Policy};
use crate::optimize::pcga::GaConfig;
use crate::policy::def::{PolicyDef, check_weight};
use crate::search::SearchMode;
use surveil_world::check::Checked;

/// `policy = "sd"`: space decomposition, a replicated GA partition plus
/// bottleneck assignment, then the target policy inside the own rectangle.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SdSpec {
    /// Weight of the in-partition target policy; `None` means
    /// [`crate::decide::default_w0`].
    pub w0: Option<f64>,
    pub objective: estimate::SdObjective,
    /// Tours the simulated estimate measures. 2: the first tour after
    /// settling already shows a shape's steady pattern, the second catches
    /// the patterns that alternate.
    pub sim_cycles: u32,
    pub ga: GaConfig,
    /// Re-plan when the believed membership changes (off: the first plan
    /// is flown to the end, whoever fails).
    pub replan: bool,
    /// Adopt a peer's view that beats the own ([`agree`]): the agreement
    /// rule. Off only to show what the rule does.
    pub agree: bool,
    /// Propose a member set planned before with its old view, so that
    /// its plan is reused ([`agree`]). Off only to show what it saves.
    pub reuse: bool,
    /// Once this UAV has flown a new rectangle for a sixteenth of its tour,
    /// rate its cells by the ticks since it took it over at most: the
    /// reactive in-rectangle policy settles into much better cycles from
    /// uniform ages ([`restart`]). Off: always the true ages.
    pub restart_ages: bool,
    /// A rectangle taken in a re-plan is first swept along its tour from
    /// the entry and direction that minimise the worst age the pass leaves,
    /// by the ages this UAV holds ([`super::sweep`]). Off: the in-rectangle policy
    /// (or the tour from its nearest cell) at once.
    #[serde(skip_serializing_if = "is_true")]
    pub first_sweep: bool,
    /// How a UAV covers its rectangle: the paper's target policy or, beyond
    /// the paper, the rectangle's closed tour ([`inside`]).
    #[serde(skip_serializing_if = "inside::Inside::is_target")]
    pub inside: inside::Inside,
    /// How the in-rectangle choice finds its cell; decisions do not
    /// depend on it.
    #[serde(skip_serializing_if = "SearchMode::is_pruned")]
    pub search: SearchMode,
}

fn is_true(b: &bool) -> bool {
    *b
}

impl Default for SdSpec {
    fn default() -> Self {
        Self {
            w0: None,
            objective: estimate::SdObjective::default(),
            sim_cycles: 2,
            ga: GaConfig::default(),
            replan: true,
            agree: true,
            reuse: true,
            restart_ages: true,
            first_sweep: true,
            inside: Default::default(),
            search: Default::default(),
        }
    }
}

impl SdSpec {
    /// The estimator for a scenario's geometry (every UAV at `speed`).
    pub fn estimator(&self, grid: surveil_world::Grid, speed: f64, r_sensor: f64) -> Estimator {
        self.member_estimator(grid, None, 0, speed, r_sensor)
    }

    /// The estimator of member `uav` flying at its own `speed` in `fleet`:
    /// its `w0` is [`crate::decide::w0_for`]'s.
    pub fn member_estimator(
        &self,
        grid: surveil_world::Grid,
        fleet: Option<&crate::decide::Fleet>,
        uav: surveil_world::messages::UavId,
        speed: f64,
        r_sensor: f64,
    ) -> Estimator {
        Estimator {
            grid,
            speed,
            r_sensor,
            sensing: Default::default(),
            w0: crate::decide::w0_for(self.w0, fleet, uav, speed),
            objective: self.objective,
            sim_cycles: self.sim_cycles,
        }
    }
}

impl PolicyDef for SdSpec {
    const NAME: &'static str = "sd";

    fn check(&self) -> Checked {
        check_weight("w0", self.w0)?;
        surveil_world::check::int_in("sim_cycles", self.sim_cycles, 1, 100)?;
        self.ga.check().map_err(|e| e.within("ga"))
    }

    fn set_search(&mut self, mode: SearchMode) {
        self.search = mode;
    }

    /// The first pass and the tour fly from cell centre to cell centre and
    /// move on only once on a centre, which only a vehicle that turns on
    /// the spot (`turn_radius` `None`) reaches: with a turn radius the UAV
    /// circles one cell after every re-plan (3 UAVs of the Fig. 15 point
    /// mass, one crashed: worst age 16.9 × the bound, 1.41 × with
    /// `first_sweep = false`). So both need `model = "kinematic"`; the
    /// paper's SD (target policy inside, `first_sweep = false`) flies any
    /// model.
    fn check_motion(&self, turn_radius: Option<f64>) -> Checked {
        use surveil_world::check::{FieldError, num};
        let Some(r) = turn_radius else {
            return Ok(());
        };
        let why = match (self.inside, self.first_sweep) {
            (inside::Inside::Tour, _) => {
                "policy \"sd\" with inside = \"tour\" needs model = \"kinematic\": its tour moves on only at cell centres"
            }
            (_, true) => {
                "policy \"sd\" sweeps a rectangle taken in a re-plan from cell centre to cell centre, which needs model = \"kinematic\"; set first_sweep = false to fly it with a turn radius"
            }
            _ => return Ok(()),
        };
        Err(FieldError::new("model", format!("a turn radius of {}", num(r)), why))
    }

    fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        Box::new(
            SdPolicy::new(args.uav, args.seed, args.trial, self.clone())
                .with_fleet(args.fleet)
                .with_priorities(args.priorities),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's SD flies any vehicle; the first pass and the tour need
    /// one that turns on the spot.
    #[test]
    fn a_turn_radius_is_refused_only_where_sd_flies_cell_centres() {
        let paper = SdSpec {
            first_sweep: false,
            ..SdSpec::default()
        };
        assert!(paper.check_motion(Some(3.0)).is_ok());
        assert!(SdSpec::default().check_motion(None).is_ok());
        let e = SdSpec::default().check_motion(Some(3.0)).unwrap_err();
        assert!(e.to_string().contains("first_sweep = false"), "{e}");
        let tour = SdSpec {
            inside: inside::Inside::Tour,
            ..paper
        };
        let e = tour.check_motion(Some(3.0)).unwrap_err();
        assert!(e.to_string().contains("inside = \"tour\""), "{e}");
        assert!(tour.check_motion(None).is_ok());
    }
}
