//! Closed-form C5 IK: every branch verified by forward kinematics, round
//! trips on 1000 random reachable poses, nearest-branch selection.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use fieldtree_kinematics::analytical::{AnalyticalIkError, C5Solver};
use fieldtree_kinematics::{Chain, DhConvention, JointLimit, KinematicsError, jaka_c5};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn pose_error(chain: &Chain, q: &[f64], target: &Isometry3<f64>) -> (f64, f64) {
    let reached = chain.tip_pose(q).unwrap();
    (
        (reached.translation.vector - target.translation.vector).norm(),
        reached.rotation.angle_to(&target.rotation),
    )
}

fn same_angle(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(TAU);
    d < 1e-7 || TAU - d < 1e-7
}

#[test]
fn c5_solver_accepts_table4() {
    assert!(C5Solver::from_modified_dh(&jaka_c5::table4_rows()).is_ok());
    assert_eq!(
        C5Solver::jaka_c5(),
        C5Solver::from_modified_dh(&jaka_c5::table4_rows()).unwrap()
    );
}

#[test]
fn round_trips_on_1000_reachable_poses_every_branch_verified() {
    let chain = jaka_c5::chain();
    let solver = C5Solver::jaka_c5();
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let trials = 1000;
    let mut recovered = 0;
    let mut branch_counts = [0usize; 9];
    let mut worst_position = 0.0_f64;
    let mut worst_angle = 0.0_f64;
    for _ in 0..trials {
        let truth = chain.random_configuration(&mut rng);
        let target = chain.tip_pose(&truth).unwrap();
        let solutions = solver.solve(&target).unwrap();
        branch_counts[solutions.len()] += 1;
        for q in solutions.iter() {
            chain.check_within_limits(q).unwrap();
            let (position, angle) = pose_error(&chain, q, &target);
            worst_position = worst_position.max(position);
            worst_angle = worst_angle.max(angle);
            assert!(
                position < 1e-9 && angle < 1e-9,
                "branch {q:?} of {truth:?}: {position} m, {angle} rad"
            );
        }
        if solutions
            .iter()
            .any(|q| q.iter().zip(&truth).all(|(a, b)| same_angle(*a, *b)))
        {
            recovered += 1;
        }
        let nearest = solver
            .solve_nearest(&target, truth.as_slice().try_into().unwrap())
            .unwrap();
        let (position, angle) = pose_error(&chain, &nearest, &target);
        assert!(position < 1e-9 && angle < 1e-9);
        let distance: f64 = nearest
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            distance < 1e-6,
            "nearest branch {nearest:?} is not the original {truth:?}"
        );
    }
    println!(
        "analytical IK: original configuration among the branches for {recovered}/{trials}; \
         branches per pose (index = count): {branch_counts:?}; worst FK residual {worst_position:e} m, {worst_angle:e} rad"
    );
    assert_eq!(recovered, trials);
}

/// Eight distinct branches for a generic pose with unlimited joints, all
/// verified; the limited solver keeps a subset.
#[test]
fn a_generic_pose_has_eight_branches() {
    let mut rows = jaka_c5::table4_rows();
    for row in &mut rows {
        row.limits = JointLimit::UNLIMITED;
    }
    let chain = Chain::from_dh("c5 unlimited", DhConvention::Modified, &rows).unwrap();
    let solver = C5Solver::from_modified_dh(&rows).unwrap();
    let target = chain.tip_pose(&[0.4, 1.3, -1.1, 0.6, 0.9, -0.4]).unwrap();
    let solutions = solver.solve(&target).unwrap();
    assert_eq!(solutions.len(), 8);
    for q in solutions.iter() {
        let (position, angle) = pose_error(&chain, q, &target);
        assert!(position < 1e-10 && angle < 1e-10);
    }
    let limited = C5Solver::jaka_c5().solve(&target).unwrap();
    assert!(limited.len() <= 8);
}

/// Offsets, a tilted base row and θ offsets: the general C5 pattern.
#[test]
fn general_c5_pattern_with_offsets() {
    let mut rows = jaka_c5::table4_rows();
    rows[0].a = 0.05;
    rows[0].alpha = 0.3;
    rows[1].d = 0.07;
    rows[2].d = -0.02;
    for (i, row) in rows.iter_mut().enumerate() {
        row.theta_offset = 0.1 * (i as f64 + 1.0) - 0.35;
        row.limits = JointLimit::UNLIMITED;
    }
    let chain = Chain::from_dh("variant", DhConvention::Modified, &rows).unwrap();
    let solver = C5Solver::from_modified_dh(&rows).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    for _ in 0..300 {
        let truth: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
        let target = chain.tip_pose(&truth).unwrap();
        let solutions = solver.solve(&target).unwrap();
        for q in solutions.iter() {
            let (position, angle) = pose_error(&chain, q, &target);
            assert!(position < 1e-9 && angle < 1e-9, "{position} {angle}");
        }
        assert!(
            solutions
                .iter()
                .any(|q| q.iter().zip(&truth).all(|(a, b)| same_angle(*a, *b)))
        );
    }
}

#[test]
fn wrist_singularity_keeps_the_reference_wrist_angle() {
    let chain = jaka_c5::chain();
    let solver = C5Solver::jaka_c5();
    // θ5 = 0: joints 4 and 6 parallel, only θ4 + θ6 is determined.
    let truth = [0.2, 1.0, -0.7, 0.3, 0.0, 0.5];
    let target = chain.tip_pose(&truth).unwrap();
    let nearest = solver.solve_nearest(&target, &truth).unwrap();
    let (position, angle) = pose_error(&chain, &nearest, &target);
    assert!(
        position < 1e-9 && angle < 1e-9,
        "{nearest:?}: {position} m, {angle} rad"
    );
    assert!((nearest[5] - truth[5]).abs() < 1e-9, "{nearest:?}");
    assert!((nearest[3] - truth[3]).abs() < 1e-9, "{nearest:?}");
}

#[test]
fn every_branch_stays_accurate_as_the_wrist_approaches_singularity() {
    let chain = jaka_c5::chain();
    let solver = C5Solver::jaka_c5();
    for theta5 in [1e-3, 1e-6, 1e-9, 1e-12, 0.0, -1e-10, PI - 1e-9] {
        let truth = [0.2, 1.0, -0.7, 0.3, theta5, 0.5];
        let target = chain.tip_pose(&truth).unwrap();
        let solutions = solver.solve(&target).unwrap();
        for q in solutions.iter() {
            let (position, angle) = pose_error(&chain, q, &target);
            assert!(
                position < 1e-9 && angle < 1e-9,
                "θ5 = {theta5}: {q:?} off by {position} m, {angle} rad"
            );
        }
    }
}

#[test]
fn nearest_branch_prefers_the_close_whole_turn() {
    let chain = jaka_c5::chain();
    let solver = C5Solver::jaka_c5();
    // Joint 6 at 4 rad (beyond π, inside ±270°): the nearest solution keeps
    // 4 rad, not the wrapped 4 − 2π.
    let truth = [0.5, 1.2, -0.9, 0.2, 1.1, 4.0];
    let target = chain.tip_pose(&truth).unwrap();
    let nearest = solver.solve_nearest(&target, &truth).unwrap();
    assert!((nearest[5] - 4.0).abs() < 1e-9, "{nearest:?}");
    let reference = [0.5, 1.2, -0.9, 0.2, 1.1, 4.0 - TAU];
    let other = solver.solve_nearest(&target, &reference).unwrap();
    assert!((other[5] - (4.0 - TAU)).abs() < 1e-9, "{other:?}");
}

#[test]
fn unreachable_and_bad_input_are_typed_errors() {
    let solver = C5Solver::jaka_c5();
    let far = Isometry3::from_parts(Translation3::new(1.5, 0.0, 0.3), UnitQuaternion::identity());
    assert!(matches!(
        solver.solve(&far),
        Err(AnalyticalIkError::Unreachable { .. })
    ));
    // Wrist centre on the joint-1 axis while d4 ≠ 0.
    let on_axis = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.5 + jaka_c5::D6),
        UnitQuaternion::identity(),
    );
    match solver.solve(&on_axis) {
        Err(AnalyticalIkError::Unreachable { reason }) => {
            assert!(reason.contains("joint-1 axis"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    let mut nan = far;
    nan.translation.z = f64::NAN;
    assert!(matches!(
        solver.solve(&nan),
        Err(AnalyticalIkError::NonFiniteTarget {
            field: "translation",
            ..
        })
    ));
    let reachable = jaka_c5::chain()
        .tip_pose(&[0.0, 1.0, -1.0, 0.5, 1.0, 0.0])
        .unwrap();
    assert!(matches!(
        solver.solve_nearest(&reachable, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]),
        Err(AnalyticalIkError::Kinematics(
            KinematicsError::NonFinite { .. }
        ))
    ));
}

#[test]
fn chains_outside_the_pattern_are_rejected_by_name() {
    let mut rows = jaka_c5::table4_rows();
    rows[4].alpha = -FRAC_PI_2;
    match C5Solver::from_modified_dh(&rows) {
        Err(KinematicsError::InvalidValue { owner, field, .. }) => {
            assert_eq!((owner.as_str(), field), ("DH row 5", "alpha"))
        }
        other => panic!("{other:?}"),
    }
    let mut rows = jaka_c5::table4_rows();
    rows[2].a = 0.0;
    assert!(matches!(
        C5Solver::from_modified_dh(&rows),
        Err(KinematicsError::InvalidValue { field: "a", .. })
    ));
}
