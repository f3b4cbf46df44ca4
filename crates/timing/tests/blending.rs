//! Corner blending: the deviation bound, and the re-check against the validity check.

mod common;

use common::{check_limits_and_ends, check_passes_waypoints, distance};
use fieldtree_timing::{
    BlendOptions, JointPath, TimeOptimalOptions, blend_corners, rate_limits, time_optimal,
};

const OBSTACLE: [f64; 2] = [0.86, 0.14];
const OBSTACLE_RADIUS: f64 = 0.03;

fn distance_point_segment(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let ab: Vec<f64> = a.iter().zip(b).map(|(a, b)| b - a).collect();
    let ab_sq: f64 = ab.iter().map(|v| v * v).sum();
    let ap_ab: f64 = p
        .iter()
        .zip(a)
        .zip(&ab)
        .map(|((p, a), d)| (p - a) * d)
        .sum();
    let t = (ap_ab / ab_sq.max(1e-300)).clamp(0.0, 1.0);
    let closest: Vec<f64> = a.iter().zip(&ab).map(|(a, d)| a + d * t).collect();
    distance(p, &closest)
}

/// Exact segment-vs-disk check, inflated by the blend's arc check tolerance as
/// `BlendOptions::arc_check_tolerance` asks.
fn disk_free(a: &[f64], b: &[f64], margin: f64) -> bool {
    distance_point_segment(&OBSTACLE, a, b) > OBSTACLE_RADIUS + margin
}

fn corner_path() -> JointPath {
    JointPath::from_rows(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]]).unwrap()
}

#[test]
fn blend_comes_within_the_bound_of_each_corner() {
    let path = JointPath::from_rows(&[
        vec![0.0, 0.0, 0.0],
        vec![1.0, 0.2, -0.3],
        vec![0.4, 1.0, 0.1],
        vec![1.5, 1.2, 0.9],
    ])
    .unwrap();
    for deviation in [1e-4, 0.01, 0.1, 0.3] {
        let blended = blend_corners(
            &path,
            BlendOptions::with_max_deviation(deviation),
            |_, _| true,
        )
        .unwrap();
        assert_eq!(blended.stop_count(), 0);
        for corner in path.waypoints().skip(1).take(2) {
            let d = blended.distance_to(corner);
            assert!(d <= deviation * (1.0 + 1e-9), "{d} > {deviation}");
        }
        assert!(blended.length() < path.length());
        // Ends are exact.
        assert_eq!(blended.distance_to(path.start()), 0.0);
        assert_eq!(blended.distance_to(path.end()), 0.0);
    }
}

#[test]
fn blend_reaching_the_obstacle_is_halved_until_valid() {
    let path = corner_path();
    let options = BlendOptions::with_max_deviation(0.3);
    let margin = options.arc_check_tolerance;
    let blended = blend_corners(&path, options, |a, b| disk_free(a, b, margin)).unwrap();
    assert_eq!(blended.stop_count(), 0);
    // Asked for 0.3, the blend is capped by half the 1 rad segments (reach 0.5, radius 0.5,
    // deviation 0.5(√2 − 1) ≈ 0.207) and passes at (0.854, 0.146), inside the disk. Halved
    // to 0.15 it passes at (0.894, 0.106), 0.048 from the disk's centre: valid.
    let d = blended.distance_to(&[1.0, 0.0]);
    assert!((d - 0.15).abs() < 1e-9, "{d}");
    // Independently of the chord check: the path, densely sampled, never enters the disk.
    let mut q = [0.0; 2];
    for segment in blended.segments() {
        for k in 0..=1000 {
            segment.position_into(segment.length() * k as f64 / 1000.0, &mut q);
            assert!(distance(&q, &OBSTACLE) > OBSTACLE_RADIUS);
        }
    }
    let limits = rate_limits(&[1.0; 2], &[2.0; 2]).unwrap();
    let trajectory = time_optimal(&blended, &limits, TimeOptimalOptions::default()).unwrap();
    let samples = check_limits_and_ends(&trajectory, &limits, &path);
    check_passes_waypoints(&samples, &path, &limits, 0.3);
    for (_, state) in &samples {
        assert!(distance(state.position(), &OBSTACLE) > OBSTACLE_RADIUS);
    }
}

#[test]
fn corner_whose_every_blend_is_rejected_becomes_a_stop() {
    // Only single-joint motions are certified: every chord of every arc fails.
    let axis_aligned = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .filter(|(a, b)| (*a - *b).abs() > 0.0)
            .count()
            <= 1
    };
    let path = JointPath::from_rows(&[
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![1.0, 1.0],
        vec![2.0, 1.0],
    ])
    .unwrap();
    let mut calls = 0;
    let blended = blend_corners(&path, BlendOptions::with_max_deviation(0.1), |a, b| {
        calls += 1;
        axis_aligned(a, b)
    })
    .unwrap();
    assert_eq!(blended.stop_count(), 2);
    assert_eq!(blended.segments().len(), 3);
    // 3 input segments, 2 corners × (1 + 4 retries) rejected arcs, 3 final lines.
    assert_eq!(calls, 3 + 2 * 5 + 3);
    for corner in path.waypoints() {
        assert_eq!(blended.distance_to(corner), 0.0);
    }
}

#[test]
fn zero_deviation_keeps_the_polyline() {
    let path = corner_path();
    let blended = blend_corners(&path, BlendOptions::with_max_deviation(0.0), |_, _| true).unwrap();
    assert_eq!(blended.stop_count(), 1);
    assert_eq!(blended.segments().len(), 2);
}

#[test]
fn straight_through_waypoints_neither_blend_nor_stop() {
    let path = JointPath::from_rows(&[vec![0.0, 0.0], vec![0.5, 0.5], vec![1.0, 1.0]]).unwrap();
    let blended = blend_corners(&path, BlendOptions::with_max_deviation(0.1), |_, _| true).unwrap();
    assert_eq!(blended.stop_count(), 0);
    assert_eq!(blended.segments().len(), 2);
}
