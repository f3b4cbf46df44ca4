//! Shared checks: every trajectory is sampled at 1 ms and held to its limits.
#![allow(dead_code)]

use fieldtree_timing::{JointLimits, JointPath, JointState, Trajectory};

/// Sampling period of the limit checks, as the issue asks.
pub const CHECK_PERIOD: f64 = 1e-3;
/// Allowed excess over a limit: floating-point rounding only.
pub const LIMIT_TOLERANCE: f64 = 1e-6;

/// The JAKA C5's limits, read from robots/jaka_c5.urdf (where each number comes from:
/// robots/jaka_c5.md): 3.14 rad/s, 4π rad/s² (assumed), 40π rad/s³ (assumed).
pub fn c5_limits() -> JointLimits {
    fieldtree_kinematics::jaka_c5::joint_limits()
}

/// Euclidean distance between two states.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// A 6-joint pick-and-place-like path inside the C5's joint ranges.
pub fn c5_path() -> JointPath {
    JointPath::from_states(&[
        [0.0, 1.2, -1.0, 1.4, 1.57, 0.0],
        [0.6, 1.0, -1.4, 1.9, 1.2, 0.4],
        [1.1, 1.4, -0.8, 1.0, 1.6, -0.3],
        [0.9, 0.8, -1.6, 2.2, 0.9, 0.8],
        [1.6, 1.1, -1.1, 1.5, 1.57, 0.2],
    ])
    .unwrap()
}

/// Samples at 1 ms, plus the exact end, and asserts: every value finite; every joint within
/// its velocity and acceleration limits (+1e-6); the first sample is the path's start at rest
/// and the state at the duration is the path's end at rest, exactly; positions continuous
/// (no step larger than the velocity limit allows in 1 ms). Returns the samples.
pub fn check_limits_and_ends(
    trajectory: &Trajectory,
    limits: &JointLimits,
    path: &JointPath,
) -> Vec<(f64, JointState)> {
    let samples = trajectory.sample_at_period(CHECK_PERIOD).unwrap();
    let n = limits.len();
    let limit = |j: usize| limits.joints()[j];
    for (t, state) in &samples {
        for j in 0..n {
            let (q, v, a) = (
                state.position()[j],
                state.velocity()[j],
                state.acceleration()[j],
            );
            assert!(
                q.is_finite() && v.is_finite() && a.is_finite(),
                "non-finite at t={t}"
            );
            assert!(
                v.abs() <= limit(j).velocity + LIMIT_TOLERANCE,
                "joint {j} velocity {v} exceeds {} at t={t}",
                limit(j).velocity
            );
            assert!(
                a.abs() <= limit(j).acceleration + LIMIT_TOLERANCE,
                "joint {j} acceleration {a} exceeds {} at t={t}",
                limit(j).acceleration
            );
        }
    }
    for w in samples.windows(2) {
        let dt = w[1].0 - w[0].0;
        for j in 0..n {
            let step = (w[1].1.position()[j] - w[0].1.position()[j]).abs();
            assert!(
                step <= limit(j).velocity * dt + 1e-9,
                "joint {j} jumps by {step} in {dt} s at t={}",
                w[0].0
            );
        }
    }
    let first = &samples[0].1;
    assert_eq!(samples[0].0, 0.0);
    assert_eq!(
        first.position(),
        path.start(),
        "does not start at the path's start"
    );
    assert_eq!(first.velocity(), vec![0.0; n], "does not start at rest");
    let end = trajectory.sample(trajectory.duration()).unwrap();
    assert_eq!(end.position(), path.end(), "does not end at the path's end");
    assert_eq!(end.velocity(), vec![0.0; n], "does not end at rest");
    let last = &samples[samples.len() - 1];
    assert_eq!(last.0, trajectory.duration());
    // Approaching the end, the motion must already have come to rest (no jump to the hold).
    let just_before = trajectory
        .sample(trajectory.duration() * (1.0 - 1e-12))
        .unwrap();
    for j in 0..n {
        assert!((just_before.position()[j] - path.end()[j]).abs() < 1e-6);
        assert!(just_before.velocity()[j].abs() < 1e-4);
    }
    samples
}

/// Asserts that the sampled trajectory comes within `deviation` of every waypoint, allowing
/// for the 1 ms sampling: the closest sample can miss the closest point by half a step.
pub fn check_passes_waypoints(
    samples: &[(f64, JointState)],
    path: &JointPath,
    limits: &JointLimits,
    deviation: f64,
) {
    let velocity_norm = limits
        .joints()
        .iter()
        .map(|l| l.velocity * l.velocity)
        .sum::<f64>()
        .sqrt();
    let sampling_slack = 0.5 * CHECK_PERIOD * velocity_norm;
    for (i, waypoint) in path.waypoints().enumerate() {
        let closest = samples
            .iter()
            .map(|(_, s)| distance(s.position(), waypoint))
            .fold(f64::INFINITY, f64::min);
        assert!(
            closest <= deviation + sampling_slack + 1e-9,
            "waypoint {i} missed by {closest} (bound {deviation})"
        );
    }
}
