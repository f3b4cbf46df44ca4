//! Path shortening: collinear-waypoint removal and randomised shortcutting.

use nalgebra::DVector;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{TimingError, fmt_value};
use crate::path::JointPath;

/// Removes repeated and collinear waypoints.
///
/// A waypoint is dropped when every waypoint between two kept ones lies within `tolerance`
/// (joint-space Euclidean distance, rad) of the straight segment joining them *and* the
/// motion through them keeps going forward along that segment. The forward condition is
/// what keeps a 180° reversal: its turning point is on the line but the motion doubles back.
/// The result therefore deviates from the input by at most `tolerance`; with
/// `tolerance = 0.0` only exact repeats and exactly collinear points go. The first and last
/// waypoints are always kept.
///
/// ```
/// use fieldtree_timing::{JointPath, remove_collinear};
/// let path = JointPath::from_rows(&[vec![0.0], vec![0.5], vec![0.5], vec![1.0], vec![0.2]])?;
/// let simplified = remove_collinear(&path, 1e-9)?;
/// // 0.5 (twice) is on the way from 0 to 1; 1.0 is a reversal and stays.
/// assert_eq!(simplified.waypoints().len(), 3);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::InvalidParameter`] when `tolerance` is negative or not finite.
pub fn remove_collinear(path: &JointPath, tolerance: f64) -> Result<JointPath, TimingError> {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(TimingError::InvalidParameter {
            field: "tolerance",
            value: fmt_value(tolerance),
            expected: "finite and >= 0",
        });
    }
    let w = path.waypoints();
    let mut kept: Vec<DVector<f64>> = vec![w[0].clone()];
    let mut anchor = 0;
    let mut candidate = 1;
    while candidate < w.len() {
        if (&w[candidate] - &w[anchor]).norm() <= tolerance {
            // A repeat of the anchor: it cannot be an end of a segment.
            candidate += 1;
            continue;
        }
        // Extend the straight run from `anchor` as far as every skipped waypoint allows.
        let mut reach = candidate;
        while reach + 1 < w.len() && run_is_straight(&w[anchor..=reach + 1], tolerance) {
            reach += 1;
        }
        kept.push(w[reach].clone());
        anchor = reach;
        candidate = reach + 1;
    }
    if kept.len() > 1 && (kept[kept.len() - 1] != *path.end()) {
        // The last point was dropped as a repeat of its anchor: end exactly at the path's end.
        let last = kept.len() - 1;
        kept[last] = path.end().clone();
    } else if kept.len() == 1 && w.len() > 1 && (path.end() != path.start()) {
        kept.push(path.end().clone());
    }
    Ok(JointPath::from_valid(kept))
}

/// True when every interior point of `run` lies within `tolerance` of the segment from its
/// first to its last point, with strictly increasing progress along it.
fn run_is_straight(run: &[DVector<f64>], tolerance: f64) -> bool {
    let a = &run[0];
    let b = &run[run.len() - 1];
    let ab = b - a;
    let length_sq = ab.norm_squared();
    if length_sq <= tolerance * tolerance || length_sq == 0.0 {
        return false;
    }
    let mut previous_progress = 0.0;
    for p in &run[1..run.len() - 1] {
        let ap = p - a;
        let progress = ap.dot(&ab) / length_sq;
        if !(0.0..=1.0).contains(&progress) || progress < previous_progress {
            return false;
        }
        let off_line = (ap - &ab * progress).norm();
        if off_line > tolerance {
            return false;
        }
        previous_progress = progress;
    }
    true
}

/// Settings for [`shortcut`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortcutOptions {
    /// Number of random shortcut attempts.
    pub iterations: usize,
    /// Seed of the ChaCha8 generator that picks the attempts: the same seed, path and
    /// validity check give the same result.
    pub seed: u64,
}

impl Default for ShortcutOptions {
    fn default() -> Self {
        Self {
            iterations: 200,
            seed: 0,
        }
    }
}

/// Randomised shortcutting: repeatedly picks two random points on different segments of the
/// path and, when the caller's `motion_valid(a, b)` accepts the straight joint-space motion
/// between them, replaces the stretch in between by that straight motion.
///
/// Every segment of the returned path is either a segment (or sub-segment) of the input or a
/// shortcut `motion_valid` accepted, so if `motion_valid` is a sound check the result is as
/// valid as the input; the input's own segments are checked first. The result is never
/// longer than the input. Repeated and exactly collinear waypoints are removed at the end.
///
/// ```
/// use fieldtree_timing::{JointPath, ShortcutOptions, shortcut};
/// // A detour in free space: any straight motion is valid.
/// let path = JointPath::from_rows(&[vec![0.0, 0.0], vec![1.0, 1.0], vec![2.0, 0.0]])?;
/// let shorter = shortcut(&path, |_, _| true, ShortcutOptions::default())?;
/// assert!(shorter.length() < path.length());
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::InvalidInputSegment`] when a segment of the input already fails
/// `motion_valid`.
pub fn shortcut<F>(
    path: &JointPath,
    mut motion_valid: F,
    options: ShortcutOptions,
) -> Result<JointPath, TimingError>
where
    F: FnMut(&DVector<f64>, &DVector<f64>) -> bool,
{
    for (segment, w) in path.waypoints().windows(2).enumerate() {
        if !motion_valid(&w[0], &w[1]) {
            return Err(TimingError::InvalidInputSegment { segment });
        }
    }
    let mut waypoints = path.waypoints().to_vec();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    for _ in 0..options.iterations {
        let segment_count = waypoints.len() - 1;
        if segment_count < 2 {
            break;
        }
        let mut i = rng.random_range(0..segment_count);
        let mut j = rng.random_range(0..segment_count);
        if i == j {
            continue;
        }
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        let a = lerp(&waypoints[i], &waypoints[i + 1], rng.random_range(0.0..1.0));
        let b = lerp(&waypoints[j], &waypoints[j + 1], rng.random_range(0.0..1.0));
        let detour = (&waypoints[i + 1] - &a).norm()
            + waypoints[i + 1..=j]
                .windows(2)
                .map(|w| (&w[1] - &w[0]).norm())
                .sum::<f64>()
            + (&b - &waypoints[j]).norm();
        let direct = (&b - &a).norm();
        // Below this gain the shortcut only adds waypoints on an already straight stretch.
        if direct >= detour - 1e-12 || !motion_valid(&a, &b) {
            continue;
        }
        let mut next = Vec::with_capacity(waypoints.len() + 2);
        next.extend_from_slice(&waypoints[..=i]);
        next.push(a);
        next.push(b);
        next.extend_from_slice(&waypoints[j + 1..]);
        waypoints = next;
    }
    remove_collinear(&JointPath::from_valid(waypoints), 0.0)
}

fn lerp(a: &DVector<f64>, b: &DVector<f64>, f: f64) -> DVector<f64> {
    a * (1.0 - f) + b * f
}
