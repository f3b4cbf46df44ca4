//! The `arm` world kind end to end: configs/c5_two_barriers.toml through the
//! scenario engine, every returned joint path audited by the arm crate's
//! independent oracle (its own FK from Table 4's DH numbers, its own capsule
//! table and capsule-box distance, configurations every 0.5° of the largest
//! joint motion; it shares no code with `fieldtree-arm`), against the boxes
//! read raw from the scenario file.

#[path = "../crates/arm/tests/common/mod.rs"]
mod oracle;

use fieldtree::scenario::{Scenario, Trace};
use fieldtree_integration::configs_dir;

fn triple(v: &toml::Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    std::array::from_fn(|k| a[k].as_float().unwrap())
}

fn raw_boxes() -> Vec<oracle::Aabb> {
    let text = std::fs::read_to_string(configs_dir().join("c5_two_barriers.toml")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    doc["world"]["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            assert_eq!(o["shape"].as_str(), Some("box"));
            oracle::Aabb {
                min: triple(&o["min"]),
                max: triple(&o["max"]),
            }
        })
        .collect()
}

#[test]
fn arm_paths_are_free_within_limits_exact_and_deterministic() {
    let scenario = Scenario::load(configs_dir().join("c5_two_barriers.toml")).unwrap();
    let boxes = raw_boxes();
    let limits = oracle::limits();
    for (variant, planner, min_solved) in [(None, "rrt", 9), (Some("passage_guard"), "rrt_apf", 9)]
    {
        let case = scenario.case(variant).unwrap();
        let index = case
            .planners
            .iter()
            .position(|p| p.name == planner)
            .unwrap();
        let mut solved = 0;
        for seed in 1..=10 {
            let Some(Trace::Arm(result)) = case.run(index, seed).trace else {
                panic!("an arm world gives joint-space runs");
            };
            let Some(Trace::Arm(again)) = case.run(index, seed).trace else {
                unreachable!()
            };
            match (&result, &again) {
                (Ok(a), Ok(b)) => assert_eq!(a.path, b.path, "{planner} seed {seed}"),
                (Err(a), Err(b)) => assert_eq!(a, b, "{planner} seed {seed}"),
                _ => panic!("{planner} seed {seed}: not deterministic"),
            }
            let Ok(solution) = result else { continue };
            solved += 1;
            let path = &solution.path;
            assert_eq!(path[0], [1.27, 1.12, -1.34, 0.88, 1.57, 0.0]);
            assert_eq!(*path.last().unwrap(), [-1.26, 0.85, -1.23, 0.09, 1.57, 0.0]);
            for q in path {
                for (j, (lo, hi)) in limits.iter().enumerate() {
                    assert!(
                        q[j] >= *lo && q[j] <= *hi,
                        "{planner} seed {seed}: joint {j} at {}",
                        q[j]
                    );
                }
            }
            for w in path.windows(2) {
                assert_eq!(
                    oracle::dense_motion_collision(&w[0], &w[1], &boxes),
                    None,
                    "{planner} seed {seed}"
                );
            }
        }
        // docs/reproduction.md: 100/100 for both over 100 seeds.
        assert!(solved >= min_solved, "{planner}: {solved}/10");
    }
}
