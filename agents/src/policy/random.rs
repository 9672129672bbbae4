//! Random-action policy (paper §2, "Testing the Policy"): every tick a
//! heading drawn uniformly from `[-π, π)` out of the agent's own seeded
//! stream, and one step `V` along it. The paper only mentions it to say it
//! is much worse; it is kept as the floor every other policy must beat.
//!
//! **Staying inside: reflection.** A step that would leave the area is
//! mirrored in the boundary it crosses (as a billiard ball would be), then
//! clamped in case a step is longer than the area is wide. Clamping alone
//! would shorten every outward step and pile the UAV up along the walls
//! and in the corners; reflection keeps the step length and leaves the
//! uniform distribution over the area invariant, so the random walk is not
//! handicapped by the boundary rule.

use super::def::PolicyDef;
use crate::decide::{BuildArgs, Context, Policy};
use rand_chacha::ChaCha8Rng;
use surveil_world::Point;
use surveil_world::rng::uniform;

/// `policy = "random"`: nothing to set. A struct with braces, so that
/// `deny_unknown_fields` refuses a misspelt field.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSpec {}

impl PolicyDef for RandomSpec {
    const NAME: &'static str = "random";

    fn build(&self, args: BuildArgs) -> Box<dyn Policy> {
        Box::new(RandomPolicy::new(args.rng))
    }
}

/// The random policy for one UAV.
pub struct RandomPolicy {
    rng: ChaCha8Rng,
}

impl RandomPolicy {
    /// `rng` is the agent's `Purpose::Policy` stream, so two runs of one
    /// scenario and seed fly the same random walk.
    pub fn new(rng: ChaCha8Rng) -> Self {
        Self { rng }
    }
}

/// Mirrors `v` into `[0, hi]`.
fn reflect(v: f64, hi: f64) -> f64 {
    let r = if v < 0.0 {
        -v
    } else if v > hi {
        2.0 * hi - v
    } else {
        v
    };
    r.clamp(0.0, hi)
}

impl Policy for RandomPolicy {
    fn decide(&mut self, ctx: &Context) -> Point {
        let psi = uniform(&mut self.rng, -std::f64::consts::PI, std::f64::consts::PI);
        let p = ctx.pose.pos;
        Point::new(
            reflect(p.x + ctx.speed * psi.cos(), ctx.grid.width()),
            reflect(p.y + ctx.speed * psi.sin(), ctx.grid.height()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_world::rng::{Purpose, stream};
    use surveil_world::{AgeMap, Grid, Pose};

    fn run(seed: u64, steps: usize) -> Vec<Point> {
        let g = Grid::new(4, 4, 0.25);
        let map = AgeMap::for_grid(&g);
        let mut p = RandomPolicy::new(stream(seed, 0, 0, Purpose::Policy));
        let mut pose = Pose {
            pos: Point::new(0.01, 0.99),
            heading: 0.0,
        };
        let mut out = vec![];
        for t in 0..steps {
            let ctx = Context {
                grid: &g,
                map: &map,
                now: t as i64,
                me: 0,
                pose,
                peers: &[],
                speed: 0.1,
                r_sensor: 0.125,
                sensing: Default::default(),
                membership_changed: false,
                pose_as_heard: None,
                heard: None,
            };
            let to = p.decide(&ctx);
            pose.pos = to;
            out.push(to);
        }
        out
    }

    #[test]
    fn steps_stay_inside_keep_their_length_and_repeat_per_seed() {
        let a = run(3, 2000);
        assert_eq!(a, run(3, 2000));
        assert_ne!(a, run(4, 2000));
        let mut prev = Point::new(0.01, 0.99);
        for &p in &a {
            assert!((0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y));
            // A reflected step is never longer than V.
            assert!(prev.dist(p) <= 0.1 + 1e-12);
            prev = p;
        }
    }

    #[test]
    fn reflection_mirrors_in_the_wall() {
        assert!((reflect(-0.03, 1.0) - 0.03).abs() < 1e-15);
        assert!((reflect(1.02, 1.0) - 0.98).abs() < 1e-15);
        assert_eq!(reflect(0.5, 1.0), 0.5);
        assert_eq!(reflect(5.0, 1.0), 0.0);
    }
}
