//! Forward kinematics of all frames and the geometric Jacobian, checked
//! against finite differences and against each other.

use std::f64::consts::PI;

use fieldtree_kinematics::{Chain, DhConvention, DhRow, JointLimit, KinematicsError, jaka_c5};
use nalgebra::{Isometry3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Rotation vector of `b * a⁻¹`, i.e. the small base-frame rotation from `a` to `b`.
fn rotation_difference(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Vector3<f64> {
    (b.rotation * a.rotation.inverse()).scaled_axis()
}

fn check_jacobian_against_central_differences(chain: &Chain, q: &[f64]) {
    let jacobian = chain.jacobian(q).unwrap();
    let h = 1e-6;
    for i in 0..chain.dof() {
        let mut plus = q.to_vec();
        let mut minus = q.to_vec();
        plus[i] += h;
        minus[i] -= h;
        let p = chain.tip_pose(&plus).unwrap();
        let m = chain.tip_pose(&minus).unwrap();
        let linear = (p.translation.vector - m.translation.vector) / (2.0 * h);
        let angular = rotation_difference(&m, &p) / (2.0 * h);
        let column = jacobian.column(i);
        let linear_error = (column.fixed_rows::<3>(0) - linear).norm();
        let angular_error = (column.fixed_rows::<3>(3) - angular).norm();
        assert!(
            linear_error < 1e-7,
            "joint {i}: linear column off by {linear_error}"
        );
        assert!(
            angular_error < 1e-7,
            "joint {i}: angular column off by {angular_error}"
        );
    }
}

#[test]
fn c5_jacobian_matches_finite_differences() {
    let chain = jaka_c5::chain();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..300 {
        let q = chain.random_configuration(&mut rng);
        check_jacobian_against_central_differences(&chain, &q);
    }
}

#[test]
fn mixed_chain_jacobian_matches_finite_differences() {
    // Standard DH, a prismatic joint and θ offsets: the other code paths.
    let rows = [
        DhRow::revolute(0.1, PI / 2.0, 0.3, JointLimit::UNLIMITED),
        DhRow {
            kind: fieldtree_kinematics::DhJointKind::Prismatic,
            theta_offset: 0.4,
            ..DhRow::revolute(0.05, -PI / 2.0, 0.2, JointLimit::UNLIMITED)
        },
        DhRow {
            theta_offset: -0.7,
            ..DhRow::revolute(0.3, 0.3, 0.0, JointLimit::UNLIMITED)
        },
        DhRow::revolute(0.0, PI / 2.0, 0.15, JointLimit::UNLIMITED),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for convention in [DhConvention::Standard, DhConvention::Modified] {
        let chain = Chain::from_dh("mixed", convention, &rows).unwrap();
        for _ in 0..200 {
            let q: Vec<f64> = (0..4).map(|_| rng.random_range(-PI..PI)).collect();
            check_jacobian_against_central_differences(&chain, &q);
        }
    }
}

/// Every link frame from the one-pass FK equals the tip of the chain cut at
/// that link: the intermediate frames are right, not only the tip.
#[test]
fn every_link_frame_matches_truncated_chain_tip() {
    let chain = jaka_c5::chain();
    let rows = jaka_c5::table4_rows();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut frames = chain.new_frames();
    for _ in 0..200 {
        let q = chain.random_configuration(&mut rng);
        chain.forward_kinematics(&q, &mut frames).unwrap();
        assert_eq!(frames.tip(), &chain.tip_pose(&q).unwrap());
        for n in 1..=6 {
            let truncated = Chain::from_dh("cut", DhConvention::Modified, &rows[..n]).unwrap();
            let expected = truncated.tip_pose(&q[..n]).unwrap();
            let got = frames.links()[n];
            assert!((got.translation.vector - expected.translation.vector).norm() < 1e-14);
            assert!(rotation_difference(&got, &expected).norm() < 1e-14);
        }
        assert_eq!(frames.links()[0], Isometry3::identity());
    }
}

#[test]
fn zero_pose_of_the_c5_is_the_table_geometry() {
    // At q = 0 every Table 4 length shows up along a base axis.
    let frames = {
        let chain = jaka_c5::chain();
        let mut f = chain.new_frames();
        chain.forward_kinematics(&[0.0; 6], &mut f).unwrap();
        f
    };
    let p = |i: usize| frames.links()[i].translation.vector;
    assert!((p(1) - Vector3::new(0.0, 0.0, jaka_c5::D1)).norm() < 1e-15);
    assert!((p(3) - p(2) - Vector3::new(jaka_c5::A2, 0.0, 0.0)).norm() < 1e-15);
    // d4 runs along joint axis 4 = −y of the base at q = 0, so −114.19 mm
    // puts the wrist at +y.
    assert!((p(4) - p(3) - Vector3::new(jaka_c5::A3, -jaka_c5::D4, 0.0)).norm() < 1e-15);
    assert!((p(5) - p(4) - Vector3::new(0.0, 0.0, -jaka_c5::D5)).norm() < 1e-15);
    assert!((p(6) - p(5) - Vector3::new(0.0, -jaka_c5::D6, 0.0)).norm() < 1e-15);
}

#[test]
fn bad_joint_vectors_are_typed_errors() {
    let chain = jaka_c5::chain();
    let mut frames = chain.new_frames();
    let error = chain
        .forward_kinematics(&[0.0; 5], &mut frames)
        .unwrap_err();
    assert_eq!(
        error,
        KinematicsError::DimensionMismatch {
            what: "joint values",
            expected: 6,
            actual: 5
        }
    );
    let error = chain
        .jacobian(&[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0])
        .unwrap_err();
    assert!(
        error.to_string().contains("joint joint3") && error.to_string().contains("NaN"),
        "{error}"
    );
    let error = chain
        .check_within_limits(&[0.0, 0.0, 3.1, 0.0, 0.0, 0.0])
        .unwrap_err();
    assert!(
        matches!(error, KinematicsError::OutsideLimits { ref joint, .. } if joint == "joint3"),
        "{error}"
    );
}
