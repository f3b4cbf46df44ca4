//! The jerk-limited baseline, sampled at 1 ms: velocity, acceleration and jerk limits,
//! continuous acceleration, rest at the ends, never faster than trapezoidal.

mod common;

use common::{
    CHECK_PERIOD, c5_limits, c5_path, check_limits_and_ends, check_passes_waypoints, distance,
};
use fieldtree_timing::{
    JointLimit, JointLimits, JointPath, LimitError, TimingError, s_curve, trapezoidal,
};
use proptest::prelude::*;
use std::f64::consts::PI;

/// `limits` with every joint's jerk limit replaced by `jerk[i]`.
fn with_jerk(limits: &JointLimits, jerk: &[f64]) -> JointLimits {
    let joints = limits
        .joints()
        .iter()
        .zip(jerk)
        .map(|(l, &jerk)| JointLimit { jerk, ..*l })
        .collect();
    JointLimits::new(joints).unwrap()
}

/// One joint with V = A = J = 1.
fn unit_limits() -> JointLimits {
    let limit = JointLimit {
        velocity: 1.0,
        acceleration: 1.0,
        jerk: 1.0,
        ..JointLimit::UNLIMITED
    };
    JointLimits::new(vec![limit]).unwrap()
}

/// The jerk limits of `limits`, joint by joint.
fn jerks(limits: &JointLimits) -> Vec<f64> {
    limits.joints().iter().map(|l| l.jerk).collect()
}

/// Asserts |q̈ᵢ(t + h) − q̈ᵢ(t)| ≤ jerkᵢ·h between consecutive samples: the acceleration is
/// continuous and changes no faster than the jerk limit allows.
fn check_jerk(samples: &[(f64, fieldtree_timing::JointState)], jerk: &[f64]) {
    for w in samples.windows(2) {
        let dt = w[1].0 - w[0].0;
        for (j, jerk) in jerk.iter().enumerate() {
            let change = (w[1].1.acceleration()[j] - w[0].1.acceleration()[j]).abs();
            assert!(
                change <= jerk * dt + 1e-6,
                "joint {j}: acceleration changes by {change} in {dt} s at t={}",
                w[0].0
            );
        }
    }
}

#[test]
fn c5_path_respects_all_three_limits() {
    let (path, limits) = (c5_path(), c5_limits());
    // The URDF's assumed jerk: full acceleration reached in 0.1 s.
    let jerk = jerks(&limits);
    assert_eq!(jerk, vec![40.0 * PI; 6]);
    let trajectory = s_curve(&path, &limits).unwrap();
    let samples = check_limits_and_ends(&trajectory, &limits, &path);
    check_jerk(&samples, &jerk);
    // Stop-and-go: through every waypoint exactly (up to the 1 ms sampling).
    check_passes_waypoints(&samples, &path, &limits, 0.0);
    assert!(trajectory.duration() >= trapezoidal(&path, &limits).unwrap().duration());
    // At rest with zero acceleration at every waypoint: the closest sample to each interior
    // waypoint is slow and barely accelerating.
    for waypoint in path.waypoints().skip(1).take(3) {
        let (_, closest) = samples
            .iter()
            .min_by(|a, b| {
                let da = distance(a.1.position(), waypoint);
                let db = distance(b.1.position(), waypoint);
                da.total_cmp(&db)
            })
            .unwrap();
        assert!(distance(closest.velocity(), &[0.0; 6]) < 1e-3);
        let largest = closest
            .acceleration()
            .iter()
            .fold(0.0, |m: f64, a| m.max(a.abs()));
        assert!(largest <= 40.0 * PI * CHECK_PERIOD + 1e-9);
    }
}

#[test]
fn long_segment_matches_closed_form() {
    // 10 rad at V = A = J = 1: ramp of 2 s (1 s jerk up, 1 s down, no hold: V·J = A²),
    // covering 1 rad; 8 s cruise; 2 s to stop.
    let path = JointPath::from_states(&[[0.0], [10.0]]).unwrap();
    let trajectory = s_curve(&path, &unit_limits()).unwrap();
    assert!((trajectory.duration() - 12.0).abs() < 1e-12);
    let at_one = trajectory.sample(1.0).unwrap();
    assert!((at_one.acceleration()[0] - 1.0).abs() < 1e-12);
    assert!((at_one.velocity()[0] - 0.5).abs() < 1e-12);
    assert!((at_one.position()[0] - 1.0 / 6.0).abs() < 1e-12);
}

#[test]
fn short_segment_peak_speed_is_solved_exactly() {
    // 0.1 rad at V = 1, A = 1, J = 1: neither limit is reached, the two ramps meet.
    let path = JointPath::from_states(&[[0.0], [0.1]]).unwrap();
    let trajectory = s_curve(&path, &unit_limits()).unwrap();
    // Peak v with 2 v sqrt(v/J) = D: v = (D √J / 2)^(2/3); duration 4 sqrt(v/J).
    let peak: f64 = (0.05f64).powf(2.0 / 3.0);
    assert!((trajectory.duration() - 4.0 * peak.sqrt()).abs() < 1e-12);
    let middle = trajectory.sample(0.5 * trajectory.duration()).unwrap();
    assert!((middle.velocity()[0] - peak).abs() < 1e-12);
    assert!((middle.position()[0] - 0.05).abs() < 1e-12);
    assert_eq!(
        trajectory.sample(trajectory.duration()).unwrap().position()[0],
        0.1
    );
}

#[test]
fn large_jerk_limit_approaches_trapezoidal() {
    let (path, limits) = (c5_path(), c5_limits());
    let baseline = trapezoidal(&path, &limits).unwrap().duration();
    let stiff = s_curve(&path, &with_jerk(&limits, &[1e7; 6])).unwrap();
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
        s_curve(&JointPath::from_states(&[[0.0; 5]]).unwrap(), &limits).unwrap_err(),
        TimingError::LimitDimension {
            field: "joint",
            expected: 5,
            found: 6
        }
    );
    // Zero, negative and NaN jerk limits cannot be built: the one limits type refuses them,
    // naming the joint, field and value, and timing passes that error on.
    for bad in [0.0, -1.0, f64::NAN] {
        let mut joints = limits.joints().to_vec();
        joints[3].jerk = bad;
        let err = TimingError::from(JointLimits::new(joints).unwrap_err());
        let TimingError::Limits(LimitError {
            joint,
            field,
            value,
            ..
        }) = err
        else {
            panic!("{err:?}");
        };
        assert_eq!((joint, field), (3, "jerk"));
        assert_eq!(value.to_string(), bad.to_string());
    }
    // Infinity is "no jerk limit" (fieldtree_core's convention for an absent limit): the
    // jerk phases take no time and the profile is the trapezoidal one.
    let unlimited = with_jerk(&limits, &[f64::INFINITY; 6]);
    let trajectory = s_curve(&path, &unlimited).unwrap();
    check_limits_and_ends(&trajectory, &unlimited, &path);
    let baseline = trapezoidal(&path, &unlimited).unwrap().duration();
    assert!((trajectory.duration() - baseline).abs() <= 1e-12 * baseline);
    let single = JointPath::from_states(&[[0.0; 6]]).unwrap();
    assert_eq!(s_curve(&single, &limits).unwrap().duration(), 0.0);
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
        let limits = with_jerk(&fieldtree_timing::rate_limits(&velocity, &acceleration).unwrap(), &jerk);
        let trajectory = s_curve(&path, &limits).unwrap();
        let samples = check_limits_and_ends(&trajectory, &limits, &path);
        check_jerk(&samples, &jerk);
        check_passes_waypoints(&samples, &path, &limits, 0.0);
        let baseline = trapezoidal(&path, &limits).unwrap().duration();
        prop_assert!(trajectory.duration() >= baseline * (1.0 - 1e-12));
    }
}
