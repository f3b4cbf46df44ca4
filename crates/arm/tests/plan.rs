//! Joint-space planning with the existing planners, unchanged: the C5 on a
//! table with two barriers between the start and the goal configuration.
//! Every returned path is checked by the independent dense oracle.

#![allow(clippy::result_large_err)] // PlanError carries the search tree, by design.

mod common;

use common::*;
use fieldtree_arm::JointSpaceChecker;
use fieldtree_core::{MotionValidity, PointValidity, RepulsionSource, RepulsiveField};
use fieldtree_planners::{
    Budget, PlanError, Planner, Problem, Rrt, RrtApf, RrtApfParams, RrtParams,
};
use fieldtree_sampling::BiasKind;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Arm reaching down beyond the left barrier, and beyond the right one.
const START: [f64; 6] = [1.27, 1.12, -1.34, 0.88, 1.57, 0.0];
const GOAL: [f64; 6] = [-1.26, 0.85, -1.23, 0.09, 1.57, 0.0];
const SEEDS: u64 = 20;

fn checker() -> JointSpaceChecker<6> {
    JointSpaceChecker::jaka_c5(&scene()).unwrap()
}

#[test]
fn the_scene_needs_a_detour() {
    let c5 = checker();
    assert!(c5.point_valid(&START) && c5.point_valid(&GOAL));
    assert!(min_distance(&START, &scene_boxes()).0 > 0.0);
    assert!(min_distance(&GOAL, &scene_boxes()).0 > 0.0);
    assert!(!c5.motion_valid(&START, &GOAL));
    assert!(
        dense_motion_collision(&START, &GOAL, &scene_boxes()).is_some(),
        "the oracle sees the straight motion blocked too"
    );
}

fn check<P: Planner<6, JointSpaceChecker<6>>>(name: &str, planner: &P, min_solved: u64) {
    let c5 = checker();
    let problem = Problem::new(&c5, START, GOAL);
    let boxes = scene_boxes();
    let lim = limits();
    let mut solved = 0;
    for seed in 0..SEEDS {
        let run = |s| {
            planner.solve(
                &problem,
                &mut ChaCha8Rng::seed_from_u64(s),
                &Budget::iterations(4000),
            )
        };
        match run(seed) {
            Ok(solution) => {
                solved += 1;
                let path = &solution.path;
                assert_eq!(path.first(), Some(&START), "{name} seed {seed}");
                assert_eq!(path.last(), Some(&GOAL), "{name} seed {seed}");
                for q in path {
                    for (v, (lo, hi)) in q.iter().zip(lim) {
                        assert!(*v >= lo && *v <= hi, "{name} seed {seed}: {q:?}");
                    }
                }
                for w in path.windows(2) {
                    assert_eq!(
                        dense_motion_collision(&w[0], &w[1], &boxes),
                        None,
                        "{name} seed {seed}: segment {:?} -> {:?}",
                        w[0],
                        w[1]
                    );
                }
                assert_eq!(
                    run(seed).unwrap().path,
                    solution.path,
                    "{name}: deterministic"
                );
            }
            Err(e) => assert!(matches!(e, PlanError::IterationsExhausted { .. }), "{e}"),
        }
    }
    eprintln!("{name}: {solved}/{SEEDS} solved");
    assert!(solved >= min_solved, "{name} solved {solved}/{SEEDS}");
}

#[test]
fn rrt_plans_around_the_barriers() {
    let rrt = Rrt::new(RrtParams {
        step: 0.2,
        goal_sample_rate: 0.1,
        goal_region: 0.4,
    })
    .unwrap();
    check("rrt", &rrt, RRT_MIN);
}

/// Joint-space field: gains in field units of 0.1 m, reach 0.1 m of the links.
fn field() -> RepulsiveField {
    RepulsiveField {
        source: RepulsionSource::Surface,
        gain: 0.1,
        influence: 0.1,
        unit: 0.1,
    }
}

#[test]
fn rrt_apf_plans_around_the_barriers() {
    let planner = RrtApf::new(RrtApfParams {
        step: 0.2,
        goal_sample_rate: 0.1,
        goal_region: 0.4,
        bias: BiasKind::NormalizedStep,
        k_att: 1.0,
        repulsion: field(),
        too_close: 0.02,
        max_push: 0.2,
        reselect_attempts: 2,
    })
    .unwrap();
    check("rrt_apf", &planner, RRT_APF_MIN);
}

/// Observed 18/20 (RRT) and 19/20 (RRT+APF) at 4000 iterations; the floors allow
/// two fewer so a harmless change of draw order does not fail the test.
const RRT_MIN: u64 = 16;
const RRT_APF_MIN: u64 = 17;
