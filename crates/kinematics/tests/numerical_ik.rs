//! Damped-least-squares IK round trips on the C5 and its error paths.

use fieldtree_kinematics::jaka_c5;
use fieldtree_kinematics::numerical::{IkError, IkMode, NumericalIk, NumericalIkOptions};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn round_trips(mode: IkMode, seed: u64) -> (usize, usize) {
    let chain = jaka_c5::chain();
    let options = NumericalIkOptions {
        mode,
        ..NumericalIkOptions::default()
    };
    let mut ik = NumericalIk::new(&chain, options);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let trials = 1000;
    let mut solved = 0;
    for _ in 0..trials {
        let truth = chain.random_configuration(&mut rng);
        let target = chain.tip_pose(&truth).unwrap();
        // Start from an unrelated configuration, not from the answer.
        let start = chain.random_configuration(&mut rng);
        match ik.solve(&chain, &target, &start, &mut rng) {
            Ok(solution) => {
                chain.check_within_limits(&solution.joints).unwrap();
                let reached = chain.tip_pose(&solution.joints).unwrap();
                let position_error =
                    (reached.translation.vector - target.translation.vector).norm();
                assert!(
                    position_error <= options.position_tolerance,
                    "{position_error}"
                );
                assert!((solution.position_error - position_error).abs() < 1e-12);
                if mode == IkMode::Pose {
                    let angle = reached.rotation.angle_to(&target.rotation);
                    assert!(angle <= options.orientation_tolerance, "{angle}");
                }
                solved += 1;
            }
            Err(IkError::Unreachable { .. }) => {}
            Err(other) => panic!("unexpected error {other}"),
        }
    }
    (solved, trials)
}

#[test]
fn full_pose_round_trips_on_1000_reachable_poses() {
    let (solved, trials) = round_trips(IkMode::Pose, 31);
    let fraction = solved as f64 / trials as f64;
    println!(
        "numerical IK, full pose: solved {solved}/{trials} = {:.1} %",
        100.0 * fraction
    );
    assert!(fraction >= 0.99, "only {solved}/{trials} solved");
}

#[test]
fn position_only_round_trips_on_1000_reachable_poses() {
    let (solved, trials) = round_trips(IkMode::Position, 32);
    let fraction = solved as f64 / trials as f64;
    println!(
        "numerical IK, position only: solved {solved}/{trials} = {:.1} %",
        100.0 * fraction
    );
    assert!(fraction >= 0.99, "only {solved}/{trials} solved");
}

#[test]
fn out_of_reach_target_is_a_typed_error_with_the_best_attempt() {
    let chain = jaka_c5::chain();
    let options = NumericalIkOptions {
        max_attempts: 3,
        ..NumericalIkOptions::default()
    };
    let mut ik = NumericalIk::new(&chain, options);
    let target =
        Isometry3::from_parts(Translation3::new(2.0, 0.0, 0.5), UnitQuaternion::identity());
    let mut rng = ChaCha8Rng::seed_from_u64(33);
    match ik.solve(&chain, &target, &[0.0; 6], &mut rng) {
        Err(IkError::Unreachable {
            attempts,
            best_position_error,
            best_joints,
            ..
        }) => {
            assert_eq!(attempts, 3);
            // The arm reaches about 0.92 m from the shoulder, so at least 1 m is left.
            assert!(best_position_error > 1.0, "{best_position_error}");
            let reached = chain.tip_pose(&best_joints).unwrap();
            let error = (reached.translation.vector - target.translation.vector).norm();
            assert!((error - best_position_error).abs() < 1e-12);
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    let chain = jaka_c5::chain();
    let mut rng = ChaCha8Rng::seed_from_u64(34);
    let target = chain.tip_pose(&[0.1; 6]).unwrap();
    let mut ik = NumericalIk::new(&chain, NumericalIkOptions::default());
    assert!(matches!(
        ik.solve(&chain, &target, &[0.0; 5], &mut rng),
        Err(IkError::Kinematics(
            fieldtree_kinematics::KinematicsError::DimensionMismatch { .. }
        ))
    ));
    let mut nan_target = target;
    nan_target.translation.y = f64::NAN;
    assert!(matches!(
        ik.solve(&chain, &nan_target, &[0.0; 6], &mut rng),
        Err(IkError::NonFiniteTarget {
            field: "translation",
            ..
        })
    ));
    let mut bad = NumericalIk::new(
        &chain,
        NumericalIkOptions {
            position_tolerance: -1.0,
            ..NumericalIkOptions::default()
        },
    );
    assert_eq!(
        bad.solve(&chain, &target, &[0.0; 6], &mut rng),
        Err(IkError::InvalidOption {
            field: "position_tolerance",
            value: -1.0
        })
    );
}

#[test]
fn same_seed_same_answer() {
    let chain = jaka_c5::chain();
    let target = chain.tip_pose(&[1.0, 0.4, 1.2, -0.3, 0.7, 2.0]).unwrap();
    let solve = || {
        let mut ik = NumericalIk::new(&chain, NumericalIkOptions::default());
        let mut rng = ChaCha8Rng::seed_from_u64(35);
        ik.solve(
            &chain,
            &target,
            &[-2.0, 2.5, -2.0, 2.0, -2.0, 0.0],
            &mut rng,
        )
        .unwrap()
    };
    assert_eq!(solve(), solve());
}
