//! Metrics against closed-form values, sampling against finite differences, and exports
//! parsed back.

mod common;

use common::{c5_limits, c5_path};
use fieldtree_timing::{
    ABRUPT_ANGLE, BlendOptions, DEFAULT_CONTROL_PERIOD, JointPath, TimeOptimalOptions, Trajectory,
    blend_corners, rate_limits, time_optimal, to_csv, to_json, trajectory_metrics, trapezoidal,
};

fn one_joint(distance: f64, velocity: f64, acceleration: f64) -> Trajectory {
    let path = JointPath::from_states(&[[0.0], [distance]]).unwrap();
    let limits = rate_limits(&[velocity], &[acceleration]).unwrap();
    trapezoidal(&path, &limits).unwrap()
}

fn blended_c5() -> Trajectory {
    let blended = blend_corners(&c5_path(), BlendOptions::with_max_deviation(0.1), |_, _| {
        true
    })
    .unwrap();
    time_optimal(&blended, &c5_limits(), TimeOptimalOptions::default()).unwrap()
}

#[test]
fn peaks_and_energy_of_a_triangle_profile() {
    // 1 rad at 1 rad/s, 1 rad/s²: a triangle peaking at 1 rad/s after 1 s.
    let metrics = trajectory_metrics(&one_joint(1.0, 1.0, 1.0), 1e-3).unwrap();
    assert!((metrics.duration - 2.0).abs() < 1e-12);
    assert!((metrics.peak_velocity[0] - 1.0).abs() < 1e-12);
    assert!((metrics.peak_acceleration[0] - 1.0).abs() < 1e-12);
    // ∫|v a| dt = 2 ∫₀¹ t dt = v_peak² = 1, up to the trapezoidal rule at the kink.
    assert!(
        (metrics.energy_proxy - 1.0).abs() < 1e-3,
        "{}",
        metrics.energy_proxy
    );
}

#[test]
fn jerk_counts_each_acceleration_step_once() {
    // Same triangle, sampled every 3 ms: the step +1 → −1 at t = 1 s falls inside one
    // 3 ms interval ((Δa)²/h = 4/0.003); the step −1 → 0 at the end falls in the last,
    // 2 ms interval (1.998 s to 2 s: 1/0.002). The acceleration is constant elsewhere.
    let metrics = trajectory_metrics(&one_joint(1.0, 1.0, 1.0), 0.003).unwrap();
    let expected = 4.0 / 0.003 + 1.0 / 0.002;
    assert!(
        (metrics.integrated_squared_jerk - expected).abs() < 1e-6 * expected,
        "{}",
        metrics.integrated_squared_jerk
    );
}

#[test]
fn abrupt_transitions_follow_the_papers_threshold() {
    // Near-constant 1 rad/s: 0.1 rad (5.7°) per 0.1 s window. The duration is 1.01 s: ten
    // windows move more than 5° (the first loses only 0.005 rad to the 10 ms ramp), the
    // eleventh, 10 ms long, moves 0.005 rad.
    let fast = trajectory_metrics(&one_joint(1.0, 1.0, 100.0), 1e-3).unwrap();
    assert_eq!(fast.abrupt_transitions, vec![10]);
    assert_eq!(fast.abrupt_transition_total(), 10);
    // At 0.5 rad/s a window moves 0.05 rad (2.9°): none.
    let slow = trajectory_metrics(&one_joint(1.0, 0.5, 100.0), 1e-3).unwrap();
    assert_eq!(slow.abrupt_transitions, vec![0]);
    const { assert!(0.1 > ABRUPT_ANGLE && 0.05 < ABRUPT_ANGLE) };
}

/// The C5's acceleration limit (the same on every joint in robots/jaka_c5.urdf).
fn c5_acceleration_limit() -> f64 {
    let limits = c5_limits();
    let a = limits.joints()[0].acceleration;
    assert!(limits.joints().iter().all(|l| l.acceleration == a));
    a
}

#[test]
fn peak_acceleration_of_the_optimum_is_its_limit() {
    let metrics = trajectory_metrics(&blended_c5(), 1e-3).unwrap();
    let limit = c5_acceleration_limit();
    assert!(metrics.max_peak_acceleration() <= limit * (1.0 + 1e-9));
    assert!(metrics.max_peak_acceleration() >= 0.99 * limit);
}

#[test]
fn velocity_is_the_derivative_of_position_and_acceleration_of_velocity() {
    let trajectory = blended_c5();
    let h = 1e-6;
    let a_max = c5_acceleration_limit();
    let mut smooth_points = 0;
    let steps = 2000;
    for k in 1..steps {
        let t = trajectory.duration() * k as f64 / steps as f64;
        let (before, here, after) = (
            trajectory.sample(t - h).unwrap(),
            trajectory.sample(t).unwrap(),
            trajectory.sample(t + h).unwrap(),
        );
        for j in 0..6 {
            // q is C¹ with |q̈| ≤ a_max: the central difference is within a_max·h of q̇.
            let dq = (after.position()[j] - before.position()[j]) / (2.0 * h);
            assert!(
                (dq - here.velocity()[j]).abs() <= a_max * h + 1e-7,
                "t={t} joint {j}"
            );
        }
        // q̇ is only piecewise C¹: compare with q̈ away from acceleration steps.
        let step = (0..6)
            .map(|j| (after.acceleration()[j] - before.acceleration()[j]).abs())
            .fold(0.0, f64::max);
        if step < 1e-3 {
            smooth_points += 1;
            for j in 0..6 {
                let ddq = (after.velocity()[j] - before.velocity()[j]) / (2.0 * h);
                assert!(
                    (ddq - here.acceleration()[j]).abs() < 1e-3,
                    "t={t} joint {j}"
                );
            }
        }
    }
    assert!(smooth_points > steps / 2);
}

#[test]
fn control_period_sampling_ends_on_the_duration() {
    let trajectory = blended_c5();
    let ticks = trajectory.sample_at_period(DEFAULT_CONTROL_PERIOD).unwrap();
    assert_eq!(DEFAULT_CONTROL_PERIOD, 0.008);
    for (k, (t, _)) in ticks.iter().enumerate().take(ticks.len() - 1) {
        assert_eq!(*t, k as f64 * DEFAULT_CONTROL_PERIOD);
    }
    let (t_last, last) = ticks.last().unwrap();
    assert_eq!(*t_last, trajectory.duration());
    assert_eq!(last.position(), c5_path().end());
    assert!(trajectory.duration() - ticks[ticks.len() - 2].0 <= DEFAULT_CONTROL_PERIOD);
}

const NAMES: [&str; 6] = ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6"];

#[test]
fn csv_round_trips_every_sample_exactly() {
    let trajectory = blended_c5();
    let csv = to_csv(&trajectory, &NAMES, DEFAULT_CONTROL_PERIOD).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 3 * 6);
    assert_eq!(header[0], "time");
    assert_eq!(header[1], "joint1_position");
    assert_eq!(header[7], "joint1_velocity");
    assert_eq!(header[18], "joint6_acceleration");
    let times = trajectory.sample_times(DEFAULT_CONTROL_PERIOD).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), times.len());
    for (row, t) in rows.iter().zip(&times) {
        assert_eq!(row[0], *t);
        let state = trajectory.sample(*t).unwrap();
        for j in 0..6 {
            assert_eq!(row[1 + j], state.position()[j]);
            assert_eq!(row[7 + j], state.velocity()[j]);
            assert_eq!(row[13 + j], state.acceleration()[j]);
        }
    }
}

#[test]
fn csv_quotes_awkward_joint_names() {
    let csv = to_csv(&one_joint(1.0, 1.0, 1.0), &["arm, \"left\""], 0.5).unwrap();
    assert!(csv.starts_with("time,\"arm, \"\"left\"\"_position\","));
}

#[test]
fn json_carries_names_units_and_samples() {
    let trajectory = blended_c5();
    let json = to_json(&trajectory, &NAMES, DEFAULT_CONTROL_PERIOD).unwrap();
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(value["joint_names"][5], "joint6");
    assert_eq!(value["units"]["acceleration"], "rad/s^2");
    assert_eq!(value["period"], DEFAULT_CONTROL_PERIOD);
    assert_eq!(value["duration"], trajectory.duration());
    let samples = value["samples"].as_array().unwrap();
    let times = trajectory.sample_times(DEFAULT_CONTROL_PERIOD).unwrap();
    assert_eq!(samples.len(), times.len());
    let k = samples.len() / 2;
    let state = trajectory.sample(times[k]).unwrap();
    let sample = &samples[k];
    for j in 0..6 {
        assert_eq!(sample["position"][j].as_f64().unwrap(), state.position()[j]);
        assert_eq!(sample["velocity"][j].as_f64().unwrap(), state.velocity()[j]);
    }
}
