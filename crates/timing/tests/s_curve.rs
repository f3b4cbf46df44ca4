//! The jerk-limited baseline, sampled at 1 ms: velocity, acceleration and jerk limits,
//! continuous acceleration, rest at the ends, never faster than trapezoidal.

mod common;

use common::{CHECK_PERIOD, c5_limits, c5_path, check_limits_and_ends, check_passes_waypoints};
use fieldtree_timing::{JointLimits, JointPath, TimingError, s_curve, trapezoidal};
use nalgebra::DVector;
use proptest::prelude::*;
use std::f64::consts::PI;

/// Asserts |q̈ᵢ(t + h) − q̈ᵢ(t)| ≤ jerkᵢ·h between consecutive samples: the acceleration is
/// continuous and changes no faster than the jerk limit allows.
fn check_jerk(samples: &[(f64, fieldtree_timing::JointState)], jerk: &DVector<f64>) {
    for w in samples.windows(2) {
        let dt = w[1].0 - w[0].0;
        for j in 0..jerk.len() {
            let change = (w[1].1.acceleration[j] - w[0].1.acceleration[j]).abs();
            assert!(
                change <= jerk[j] * dt + 1e-6,
                "joint {j}: acceleration changes by {change} in {dt} s at t={}",
                w[0].0
            );
        }
    }
}

#[test]
fn c5_path_respects_all_three_limits() {
    let (path, limits) = (c5_path(), c5_limits());
    // Assumed: full acceleration reached in 0.1 s.
    let jerk = DVector::from_element(6, 40.0 * PI);
    let trajectory = s_curve(&path, &limits, &jerk).unwrap();
    let samples = check_limits_and_ends(&trajectory, &limits, &path);
    check_jerk(&samples, &jerk);
    // Stop-and-go: through every waypoint exactly (up to the 1 ms sampling).
    check_passes_waypoints(&samples, &path, &limits, 0.0);
    assert!(trajectory.duration() >= trapezoidal(&path, &limits).unwrap().duration());
    // At rest with zero acceleration at every waypoint: the closest sample to each interior
    // waypoint is slow and barely accelerating.
    for waypoint in &path.waypoints()[1..4] {
        let (_, closest) = samples
            .iter()
            .min_by(|a, b| {
                let da = (&a.1.position - waypoint).norm();
                let db = (&b.1.position - waypoint).norm();
                da.total_cmp(&db)
            })
            .unwrap();
        assert!(closest.velocity.norm() < 1e-3);
        assert!(closest.acceleration.amax() <= 40.0 * PI * CHECK_PERIOD + 1e-9);
    }
}

#[test]
fn long_segment_matches_closed_form() {
    // 10 rad at V = A = J = 1: ramp of 2 s (1 s jerk up, 1 s down, no hold: V·J = A²),
    // covering 1 rad; 8 s cruise; 2 s to stop.
    let path = JointPath::from_rows(&[vec![0.0], vec![10.0]]).unwrap();
    let limits =
        JointLimits::new(DVector::from_element(1, 1.0), DVector::from_element(1, 1.0)).unwrap();
    let trajectory = s_curve(&path, &limits, &DVector::from_element(1, 1.0)).unwrap();
    assert!((trajectory.duration() - 12.0).abs() < 1e-12);
    let at_one = trajectory.sample(1.0).unwrap();
    assert!((at_one.acceleration[0] - 1.0).abs() < 1e-12);
    assert!((at_one.velocity[0] - 0.5).abs() < 1e-12);
    assert!((at_one.position[0] - 1.0 / 6.0).abs() < 1e-12);
}

#[test]
fn short_segment_peak_speed_is_solved_exactly() {
    // 0.1 rad at V = 1, A = 1, J = 1: neither limit is reached, the two ramps meet.
    let path = JointPath::from_rows(&[vec![0.0], vec![0.1]]).unwrap();
    let limits =
        JointLimits::new(DVector::from_element(1, 1.0), DVector::from_element(1, 1.0)).unwrap();
    let trajectory = s_curve(&path, &limits, &DVector::from_element(1, 1.0)).unwrap();
    // Peak v with 2 v sqrt(v/J) = D: v = (D √J / 2)^(2/3); duration 4 sqrt(v/J).
    let peak: f64 = (0.05f64).powf(2.0 / 3.0);
    assert!((trajectory.duration() - 4.0 * peak.sqrt()).abs() < 1e-12);
    let middle = trajectory.sample(0.5 * trajectory.duration()).unwrap();
    assert!((middle.velocity[0] - peak).abs() < 1e-12);
    assert!((middle.position[0] - 0.05).abs() < 1e-12);
    assert_eq!(
        trajectory.sample(trajectory.duration()).unwrap().position[0],
        0.1
    );
}

#[test]
fn large_jerk_limit_approaches_trapezoidal() {
    let (path, limits) = (c5_path(), c5_limits());
    let baseline = trapezoidal(&path, &limits).unwrap().duration();
    let stiff = s_curve(&path, &limits, &DVector::from_element(6, 1e7)).unwrap();
    assert!(stiff.duration() >= baseline);
    assert!(
        stiff.duration() - baseline < 1e-4,
        "{}",
        stiff.duration() - baseline
    );
}

#[test]
fn bad_jerk_limits_are_rejected() {
    let path = c5_path();
    let limits = c5_limits();
    assert_eq!(
        s_curve(&path, &limits, &DVector::from_element(5, 1.0)).unwrap_err(),
        TimingError::LimitDimension {
            field: "jerk",
            expected: 6,
            found: 5
        }
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut jerk = DVector::from_element(6, 1.0);
        jerk[3] = bad;
        assert_eq!(
            s_curve(&path, &limits, &jerk).unwrap_err(),
            TimingError::InvalidLimit {
                field: "jerk",
                joint: 3,
                value: bad.to_string()
            }
        );
    }
    let single = JointPath::from_rows(&[vec![0.0; 6]]).unwrap();
    assert_eq!(
        s_curve(&single, &limits, &DVector::from_element(6, 1.0))
            .unwrap()
            .duration(),
        0.0
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn random_paths_respect_limits_and_are_never_faster_than_trapezoidal(
        rows in prop::collection::vec(prop::collection::vec(-2.0..2.0f64, 3), 1..6),
        velocity in prop::collection::vec(0.3..3.0f64, 3),
        acceleration in prop::collection::vec(0.5..10.0f64, 3),
        jerk in prop::collection::vec(1.0..100.0f64, 3),
    ) {
        let path = JointPath::from_rows(&rows).unwrap();
        let limits = JointLimits::new(DVector::from_vec(velocity), DVector::from_vec(acceleration)).unwrap();
        let jerk = DVector::from_vec(jerk);
        let trajectory = s_curve(&path, &limits, &jerk).unwrap();
        let samples = check_limits_and_ends(&trajectory, &limits, &path);
        check_jerk(&samples, &jerk);
        check_passes_waypoints(&samples, &path, &limits, 0.0);
        let baseline = trapezoidal(&path, &limits).unwrap().duration();
        prop_assert!(trajectory.duration() >= baseline * (1.0 - 1e-12));
    }
}
