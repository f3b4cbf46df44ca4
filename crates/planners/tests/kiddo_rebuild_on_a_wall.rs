//! kiddo 6.3's mutable tree trips a debug assertion ("left_capacity is zero -
//! should never happen") while rebuilding itself on some trees RRT+APF grows
//! with section 2.4's pushes as written, on configs/narrow_passage.toml
//! (nodes piled along the wall). The workspace turns kiddo's internal debug
//! assertions off (Cargo.toml, `[profile.*.package.kiddo]`); this test is the
//! evidence that the index still answers exactly on those trees: every
//! nearest-neighbour and radius query is compared with a linear scan.

mod common;

use fieldtree_planners::{Budget, NearestIndex, PassageGuard, PlanError, Planner, Problem};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn d2(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

#[test]
fn the_index_is_exact_on_trees_piled_along_a_wall() {
    let world = common::config_world("narrow_passage");
    let problem = Problem::new(&world, [50.0, 50.0], [950.0, 950.0]);
    let planner = common::table1_rrt_apf().with_passage_guard(PassageGuard::PAPER);
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut checked_trees = 0;
    for seed in 1..=100 {
        let result = planner.solve(
            &problem,
            &mut ChaCha8Rng::seed_from_u64(seed),
            &Budget::iterations(6000),
        );
        let tree = match result {
            Ok(s) => s.tree,
            Err(PlanError::IterationsExhausted { tree, .. }) => tree,
            Err(e) => panic!("seed {seed}: {e}"),
        };
        // The same insertions, in the same order, as the planner made.
        let mut index = NearestIndex::<2>::default();
        for (i, q) in tree.nodes.iter().enumerate() {
            index.insert(q, i).unwrap();
        }
        assert_eq!(index.len(), tree.len());
        for _ in 0..300 {
            let q = [rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)];
            let (id, d) = index.nearest(&q).unwrap();
            let best = tree
                .nodes
                .iter()
                .map(|p| d2(p, &q))
                .fold(f64::INFINITY, f64::min);
            assert!(
                (d * d - best).abs() <= 1e-9 * best.max(1.0),
                "seed {seed}: nearest {id} at {d}, scan {}",
                best.sqrt()
            );
            let mut found = Vec::new();
            index.within(&q, 60.0, |i, _| found.push(i));
            found.sort_unstable();
            let expected: Vec<usize> = (0..tree.len())
                .filter(|&i| d2(&tree.nodes[i], &q) <= 3600.0)
                .collect();
            assert_eq!(found, expected, "seed {seed}: radius query at {q:?}");
        }
        checked_trees += 1;
    }
    assert_eq!(checked_trees, 100);
}
