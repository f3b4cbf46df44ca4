//! RRT+APF through a 20 px gap (configs/narrow_passage.toml): with the
//! passage guard (the default) its success rate is RRT's within noise, where
//! section 2.4 as written almost never gets through (2 of 100 seeds).

mod common;

use fieldtree_collision::World2;
use fieldtree_planners::{
    ApfGuidance, Budget, Planner, Problem, Rrt, RrtApf, RrtApfParams, RrtParams,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn map() -> World2 {
    common::config_world("narrow_passage")
}

fn rate<P: Planner<2, World2>>(planner: &P, world: &World2, seeds: u64) -> f64 {
    let problem = Problem::new(world, [50.0, 50.0], [950.0, 950.0]);
    let solved = (0..seeds)
        .filter(|&seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            match planner.solve(&problem, &mut rng, &Budget::iterations(6000)) {
                Ok(s) => {
                    // Every path must cross the wall (x 480-520) in the gap (y 780-800).
                    assert!(
                        s.path
                            .windows(2)
                            .any(|w| w[0][0] <= 500.0 && w[1][0] >= 500.0)
                    );
                    for w in s.path.windows(2) {
                        if (w[0][0] - 500.0) * (w[1][0] - 500.0) <= 0.0 && w[0][0] != w[1][0] {
                            let t = (500.0 - w[0][0]) / (w[1][0] - w[0][0]);
                            let y = w[0][1] + t * (w[1][1] - w[0][1]);
                            assert!(y > 780.0 && y < 800.0, "crossed the wall at y = {y}");
                        }
                    }
                    true
                }
                Err(_) => false,
            }
        })
        .count();
    solved as f64 / seeds as f64
}

#[test]
fn rrt_apf_crosses_a_narrow_passage_as_often_as_rrt() {
    let world = map();
    let seeds = 100;
    let rrt = Rrt::new(RrtParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
    })
    .unwrap();
    let g = ApfGuidance::table1(100.0);
    let rrt_apf = RrtApf::new(RrtApfParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
        bias: g.bias,
        k_att: g.k_att,
        repulsion: g.repulsion,
        too_close: g.too_close,
        max_push: g.max_push,
        reselect_attempts: g.reselect_attempts,
    })
    .unwrap();
    let r_rrt = rate(&rrt, &world, seeds);
    let r_fixed = rate(&rrt_apf, &world, seeds);
    eprintln!("narrow passage, {seeds} seeds: rrt {r_rrt}, rrt+apf {r_fixed}");
    // Two binomial rates near 0.9 over 100 seeds differ by about 0.04 (one
    // standard error of the difference); 0.1 is 2.5 of them.
    assert!(r_fixed >= r_rrt - 0.1, "rrt+apf {r_fixed} vs rrt {r_rrt}");
    assert!(r_fixed >= 0.8, "{r_fixed}");
    // Section 2.4 as written (`PassageGuard::PAPER`) solves 2 of 100 here
    // (examples/rrt_apf_maps.rs, release build). It is not run in this test:
    // its trees, nodes piled along walls, trip a debug assertion inside
    // kiddo 6.3's mutable-tree rebuild ("left_capacity is zero") on one of
    // these seeds; see docs/decisions.md.
}
