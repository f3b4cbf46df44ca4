//! Path-quality metrics of the paper's sections 3 and 4.3, defined once.
//!
//! All take a polyline `path` (the states a planner returned, in order).

use fieldtree_core::{Clearance, vector};

/// Sum of the Euclidean lengths of the path's segments.
pub fn path_length<const N: usize>(path: &[[f64; N]]) -> f64 {
    path.windows(2)
        .map(|w| vector::distance(&w[0], &w[1]))
        .sum()
}

/// The turning angle (radians, in `[0, π]`) at each interior vertex whose
/// neighbouring segments both have length; a straight continuation is 0.
pub fn turning_angles<const N: usize>(path: &[[f64; N]]) -> Vec<(usize, f64)> {
    path.windows(3)
        .enumerate()
        .filter_map(|(i, w)| {
            let e1 = vector::sub(&w[1], &w[0]);
            let e2 = vector::sub(&w[2], &w[1]);
            let (l1, l2) = (vector::norm(&e1), vector::norm(&e2));
            (l1 > 0.0 && l2 > 0.0).then(|| {
                let cos = (vector::dot(&e1, &e2) / (l1 * l2)).clamp(-1.0, 1.0);
                (i + 1, cos.acos())
            })
        })
        .collect()
}

/// Inflection points: interior vertices where the path turns by more than
/// `min_turn_deg` degrees. The paper counts "turns" without stating a
/// threshold; the threshold is a scenario parameter (see docs/decisions.md).
pub fn inflection_points<const N: usize>(path: &[[f64; N]], min_turn_deg: f64) -> usize {
    let limit = min_turn_deg.to_radians();
    turning_angles(path)
        .iter()
        .filter(|(_, a)| *a > limit)
        .count()
}

/// Discrete curvature at each interior vertex: turning angle over the mean of
/// the two neighbouring segment lengths, `κᵢ = 2θᵢ / (|eᵢ₋₁| + |eᵢ|)`.
pub fn discrete_curvature<const N: usize>(path: &[[f64; N]]) -> Vec<f64> {
    turning_angles(path)
        .into_iter()
        .map(|(i, theta)| {
            let l =
                vector::distance(&path[i - 1], &path[i]) + vector::distance(&path[i], &path[i + 1]);
            2.0 * theta / l
        })
        .collect()
}

/// Curvature variation coefficient: population standard deviation of
/// [`discrete_curvature`] over its mean. `None` for a path with no interior
/// vertex; `Some(0.0)` for a straight path (no curvature, nothing varies).
pub fn curvature_variation<const N: usize>(path: &[[f64; N]]) -> Option<f64> {
    let k = discrete_curvature(path);
    if k.is_empty() {
        return None;
    }
    let n = k.len() as f64;
    let mean = k.iter().sum::<f64>() / n;
    if mean == 0.0 {
        return Some(0.0);
    }
    let var = k.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    Some(var.sqrt() / mean)
}

/// Smallest distance from any point of the path (its segments, not only its
/// vertices) to any obstacle; `+∞` in an empty world.
pub fn min_clearance<const N: usize, W: Clearance<N> + ?Sized>(
    path: &[[f64; N]],
    world: &W,
) -> f64 {
    match path {
        [] => f64::INFINITY,
        [q] => world.clearance(q),
        _ => path
            .windows(2)
            .map(|w| world.motion_clearance(&w[0], &w[1]))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Redundant-node ratio: the share of tree nodes that are not on the final
/// path, `(tree_nodes − path_nodes) / tree_nodes`.
pub fn redundant_node_ratio(tree_nodes: usize, path_nodes: usize) -> f64 {
    if tree_nodes == 0 {
        return 0.0;
    }
    tree_nodes.saturating_sub(path_nodes) as f64 / tree_nodes as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn square_corner_metrics() {
        let path = [[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]];
        assert_eq!(path_length(&path), 7.0);
        assert_eq!(inflection_points(&path, 15.0), 1);
        assert_eq!(inflection_points(&path, 95.0), 0);
        let k = discrete_curvature(&path);
        assert!((k[0] - 2.0 * FRAC_PI_2 / 7.0).abs() < 1e-12);
        assert_eq!(curvature_variation(&path), Some(0.0));
    }

    #[test]
    fn curvature_variation_is_std_over_mean() {
        // Turns of 90° and 45° on unit segments: κ = π/2 and π/4.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let path = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0 + s, 1.0 + s]];
        let k = discrete_curvature(&path);
        let (a, b) = (k[0], k[1]);
        assert!((a - FRAC_PI_2).abs() < 1e-12 && (b - FRAC_PI_2 / 2.0).abs() < 1e-12);
        let mean = (a + b) / 2.0;
        let std = ((a - mean).powi(2) / 2.0 + (b - mean).powi(2) / 2.0).sqrt();
        assert!((curvature_variation(&path).unwrap() - std / mean).abs() < 1e-12);
    }

    #[test]
    fn straight_and_degenerate_paths() {
        assert_eq!(curvature_variation(&[[0.0, 0.0], [1.0, 1.0]]), None);
        assert_eq!(
            curvature_variation(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]),
            Some(0.0)
        );
        assert_eq!(
            inflection_points(&[[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]], 1.0),
            0
        );
        assert_eq!(redundant_node_ratio(10, 4), 0.6);
        assert_eq!(redundant_node_ratio(0, 0), 0.0);
    }
}
