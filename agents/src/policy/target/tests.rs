use super::*;
use crate::distance::{Flyable, Straight};
use crate::search::testkit::{case, pose_in, weight};
use proptest::prelude::*;
use surveil_world::AgeMap;
use surveil_world::rng::{below, uniform};

fn ctx<'a>(c: &'a crate::search::testkit::Case, pose: Pose) -> Context<'a> {
    Context {
        grid: &c.grid,
        map: &c.map,
        now: c.now,
        me: 0,
        pose,
        peers: &[],
        speed: c.grid.cell,
        r_sensor: c.grid.cell / 2.0,
        sensing: Default::default(),
        membership_changed: false,
        pose_as_heard: None,
        heard: None,
    }
}

fn same(a: &Best, b: &Best) -> bool {
    a.cell == b.cell
        && a.value.to_bits() == b.value.to_bits()
        && a.turn.to_bits() == b.turn.to_bits()
}

/// The pruned search on `c` (it must not decline) and the plain scan.
fn both(c: &crate::search::testkit::Case, pose: Pose, w0: f64, model: Model) -> (Best, Best) {
    let p = TargetPolicy::new(w0, model, SearchMode::Pruned);
    let q = Query {
        grid: &c.grid,
        map: &c.map,
        now: c.now,
        pose,
        region: CellBox::of_grid(&c.grid),
    };
    let mut s = Scratch::default();
    let mut search = || match model {
        Model::Straight(m) => best_in(&q, w0, m, &mut s),
        Model::Flyable(m) => best_in(&q, w0, m, &mut s),
    };
    let fast = search().expect("the search declined an ordinary case");
    // Again, starting from its own answer (the search's hint).
    let again = search().expect("the search declined an ordinary case");
    assert!(
        same(&fast, &again),
        "from its hint: {again:?}, first {fast:?}"
    );
    (fast, p.scan(&ctx(c, pose)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Branch and bound picks exactly the plain scan's cell, value and
    /// turn, on random maps (distinct ages, many exact ties, all equal,
    /// all zero), poses, weights of either sign and both distance models,
    /// on grids whose blocks are cut by the edges.
    #[test]
    fn pruned_search_decides_as_the_plain_scan(seed in any::<u64>()) {
        let mut c = case(seed, 90);
        let w0 = weight(&c.grid, &mut c.rng, -30.0, 2.0);
        let model = if below(&mut c.rng, 3) == 0 {
            Model::Flyable(Flyable { radius: uniform(&mut c.rng, 0.0, 4.0) * c.grid.cell })
        } else {
            Model::Straight(Straight)
        };
        for _ in 0..3 {
            let pose = pose_in(&c.grid, &mut c.rng);
            let (fast, slow) = both(&c, pose, w0, model);
            prop_assert!(same(&fast, &slow), "seed {seed}: pruned {fast:?}, plain {slow:?}");
        }
    }
}

/// With every value clamped to zero (a fresh all-zero map) every cell
/// ties, and the search falls back on the heading change: straight ahead,
/// nearest id first.
#[test]
fn all_zero_values_tie_break_the_same() {
    let grid = Grid::new(80, 80, 1.0);
    let c = crate::search::testkit::Case {
        grid,
        map: AgeMap::for_grid(&grid),
        now: 0,
        rng: surveil_world::rng::stream(0, 0, 0, surveil_world::rng::Purpose::Policy),
    };
    let pose = Pose {
        pos: grid.centre(grid.id(10, 10)),
        heading: 0.0,
    };
    let (fast, slow) = both(&c, pose, -1.0, Model::Straight(Straight));
    assert!(same(&fast, &slow));
    assert_eq!(fast.cell, grid.id(11, 10));
}
