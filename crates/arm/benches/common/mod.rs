//! The C5 workload the arm bench and the `c5_profile` example share, so the
//! example's instruction counts are of the bench's configurations and seeds:
//! configs/c5_two_barriers.toml's scene and problem, 1024 random
//! configurations (seed 7) and a 0.2 rad step from each valid one.

use fieldtree_arm::JointSpaceChecker;
use fieldtree_collision::WorldSpec3;
use fieldtree_core::{PointValidity, StateSpace};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SCENARIO: &str = include_str!("../../../../configs/c5_two_barriers.toml");

fn scenario() -> toml::Table {
    toml::from_str(SCENARIO).unwrap()
}

/// The scenario file's `[world]` bounds and obstacles.
pub fn scene() -> WorldSpec3 {
    let file = scenario();
    let world = file["world"].as_table().unwrap();
    let mut spec = toml::Table::new();
    for key in ["bounds", "obstacles"] {
        spec.insert(key.into(), world[key].clone());
    }
    spec.try_into().unwrap()
}

/// The scenario's start configuration.
pub fn start() -> [f64; 6] {
    let file = scenario();
    let start = file["problem"]["start"].as_array().unwrap();
    std::array::from_fn(|i| start[i].as_float().unwrap())
}

/// The scenario's goal: its `goal_pose` solved by IK when the scenario loads
/// (the collision-free analytical branch nearest the start; the last sample
/// of docs/data/trajectories/c5_two_barriers_rrt_seed1.csv). Checked here:
/// the flange reaches the pose's position.
pub fn goal(checker: &JointSpaceChecker<6>) -> [f64; 6] {
    const GOAL: [f64; 6] = [
        -0.9886561436873048,
        1.3944828025626097,
        -1.5465544725492573,
        1.7228679967815443,
        std::f64::consts::FRAC_PI_2,
        2.1529365099024886,
    ];
    let file = scenario();
    let position = file["problem"]["goal_pose"]["position"].as_array().unwrap();
    let tip = checker
        .model()
        .chain()
        .tip_pose(&GOAL)
        .unwrap()
        .translation
        .vector;
    for k in 0..3 {
        assert!((tip[k] - position[k].as_float().unwrap()).abs() < 1e-9);
    }
    assert!(checker.point_valid(&GOAL));
    GOAL
}

/// A motion of the workload: from a valid configuration, a 0.2 rad step.
pub type Step = ([f64; 6], [f64; 6]);

/// 1024 configurations drawn uniformly within the limits (seed 7), and from
/// each valid one a planner-sized step (0.2 rad, random direction, clamped
/// to the limits), drawn after them from the same generator.
pub fn configurations_and_steps(checker: &JointSpaceChecker<6>) -> (Vec<[f64; 6]>, Vec<Step>) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let bounds = checker.bounds();
    let qs: Vec<[f64; 6]> = (0..1024)
        .map(|_| std::array::from_fn(|i| rng.random_range(bounds.lower[i]..bounds.upper[i])))
        .collect();
    let steps = qs
        .iter()
        .filter(|q| checker.point_valid(q))
        .map(|a| {
            let b: [f64; 6] = std::array::from_fn(|i| {
                (a[i] + 0.2 * (2.0 * rng.random::<f64>() - 1.0) / 6f64.sqrt())
                    .clamp(bounds.lower[i], bounds.upper[i])
            });
            (*a, b)
        })
        .collect();
    (qs, steps)
}
