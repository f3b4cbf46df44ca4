//! Shortcutting and collinear removal.

use fieldtree_timing::{JointPath, ShortcutOptions, remove_collinear, shortcut};

/// The wall x ∈ [0.4, 0.6], y ≤ 0.5 in a 2-joint space.
const WALL_MIN: [f64; 2] = [0.4, -10.0];
const WALL_MAX: [f64; 2] = [0.6, 0.5];

/// Exact segment-vs-box test (slab method).
fn misses_wall(a: &[f64], b: &[f64]) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for j in 0..2 {
        let d = b[j] - a[j];
        if d.abs() < 1e-15 {
            if a[j] < WALL_MIN[j] || a[j] > WALL_MAX[j] {
                return true;
            }
        } else {
            let (mut lo, mut hi) = ((WALL_MIN[j] - a[j]) / d, (WALL_MAX[j] - a[j]) / d);
            if lo > hi {
                std::mem::swap(&mut lo, &mut hi);
            }
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 > t1 {
                return true;
            }
        }
    }
    false
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Distance from `p` to the point of the line through `a` and `b` at parameter
/// t = (p − a)·(b − a) / |b − a|², clamped to [`lo`, `hi`].
fn distance_at_projection(p: &[f64], a: &[f64], b: &[f64], lo: f64, hi: f64) -> f64 {
    let ab_sq: f64 = a.iter().zip(b).map(|(a, b)| (b - a) * (b - a)).sum();
    let ap_ab: f64 = p
        .iter()
        .zip(a.iter().zip(b))
        .map(|(p, (a, b))| (p - a) * (b - a))
        .sum();
    let t = (ap_ab / ab_sq).clamp(lo, hi);
    let foot: Vec<f64> = a.iter().zip(b).map(|(a, b)| a + (b - a) * t).collect();
    distance(p, &foot)
}

fn distance_to_line(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    distance_at_projection(p, a, b, f64::NEG_INFINITY, f64::INFINITY)
}

fn distance_to_segment(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    distance_at_projection(p, a, b, 0.0, 1.0)
}

fn detour() -> JointPath {
    JointPath::from_rows(&[
        vec![0.0, 0.0],
        vec![0.0, 1.0],
        vec![0.3, 1.0],
        vec![0.7, 1.0],
        vec![1.0, 1.0],
        vec![1.0, 0.0],
    ])
    .unwrap()
}

#[test]
fn shortcut_in_free_space_approaches_the_straight_line() {
    let path = detour();
    let options = ShortcutOptions {
        iterations: 300,
        seed: 7,
    };
    let shorter = shortcut(&path, |_, _| true, options).unwrap();
    let direct = distance(path.end(), path.start());
    assert!(shorter.length() < path.length());
    assert!(shorter.length() < 1.05 * direct, "{}", shorter.length());
    assert_eq!(shorter.start(), path.start());
    assert_eq!(shorter.end(), path.end());
}

#[test]
fn shortcut_around_a_wall_stays_valid_and_is_reproducible() {
    let path = detour();
    for (a, b) in path.waypoints().zip(path.waypoints().skip(1)) {
        assert!(misses_wall(a, b));
    }
    let options = ShortcutOptions {
        iterations: 300,
        seed: 42,
    };
    let first = shortcut(&path, misses_wall, options).unwrap();
    let again = shortcut(&path, misses_wall, options).unwrap();
    assert_eq!(first, again, "same seed, same result");
    assert!(first.length() < path.length());
    // Going over the wall top (0.4..0.6, 0.5) is the shortest any valid path can be.
    let lower_bound = (0.4f64.powi(2) + 0.5f64.powi(2)).sqrt() * 2.0 + 0.2;
    assert!(first.length() >= lower_bound - 1e-9);
    for (a, b) in first.waypoints().zip(first.waypoints().skip(1)) {
        assert!(misses_wall(a, b));
        // Independent of the slab test: dense samples stay outside the wall.
        for k in 0..=200 {
            let f = k as f64 / 200.0;
            let q: Vec<f64> = a
                .iter()
                .zip(b)
                .map(|(a, b)| a * (1.0 - f) + b * f)
                .collect();
            let inside = (0..2).all(|j| q[j] >= WALL_MIN[j] && q[j] <= WALL_MAX[j]);
            assert!(!inside, "{q:?}");
        }
    }
}

#[test]
fn zero_iterations_only_removes_repeats_and_collinear_points() {
    let path = detour();
    let options = ShortcutOptions {
        iterations: 0,
        seed: 0,
    };
    let same = shortcut(&path, |_, _| true, options).unwrap();
    // (0.3, 1) and (0.7, 1) lie on the top edge.
    assert_eq!(same.waypoint_count(), 4);
    assert_eq!(same.length(), path.length());
}

#[test]
fn collinear_removal_respects_its_tolerance() {
    let path = JointPath::from_rows(&[
        vec![0.0, 0.0],
        vec![0.5, 0.001],
        vec![1.0, 0.0],
        vec![1.0, 1.0],
    ])
    .unwrap();
    assert_eq!(remove_collinear(&path, 0.01).unwrap().waypoint_count(), 3);
    assert_eq!(remove_collinear(&path, 1e-4).unwrap().waypoint_count(), 4);
    // Within a tolerance, no removed waypoint is further than it from the result.
    let simplified = remove_collinear(&path, 0.01).unwrap();
    let p = [0.5, 0.001];
    let (a, b) = (
        simplified.waypoint(0).unwrap(),
        simplified.waypoint(1).unwrap(),
    );
    assert!(distance_to_line(&p, a, b) <= 0.01);
}

#[test]
fn collinear_removal_keeps_ends_and_drops_drift_accumulation() {
    // Points each within 0.006 of their neighbours' line, but drifting 0.02 overall.
    let rows: Vec<Vec<f64>> = (0..=10)
        .map(|k| {
            let x = k as f64 * 0.1;
            vec![x, 0.02 * (x * std::f64::consts::PI).sin()]
        })
        .collect();
    let path = JointPath::from_rows(&rows).unwrap();
    let tolerance = 0.006;
    let simplified = remove_collinear(&path, tolerance).unwrap();
    assert_eq!(simplified.start(), path.start());
    assert_eq!(simplified.end(), path.end());
    assert!(simplified.waypoint_count() > 2, "drift must not accumulate");
    for p in path.waypoints() {
        let nearest = simplified
            .waypoints()
            .zip(simplified.waypoints().skip(1))
            .map(|(a, b)| distance_to_segment(p, a, b))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest <= tolerance + 1e-12);
    }
}
