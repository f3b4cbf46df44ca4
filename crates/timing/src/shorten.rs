//! Path shortening: collinear-waypoint removal and randomised shortcutting.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{TimingError, fmt_value};
use crate::path::JointPath;
use crate::slices::{distance, lerp_into};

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
/// let path = JointPath::from_states(&[[0.0], [0.5], [0.5], [1.0], [0.2]])?;
/// let simplified = remove_collinear(&path, 1e-9)?;
/// // 0.5 (twice) is on the way from 0 to 1; 1.0 is a reversal and stays.
/// assert_eq!(simplified.waypoint_count(), 3);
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
    let n = path.joint_count();
    let flat = path.as_flat();
    let count = path.waypoint_count();
    let w = |i: usize| &flat[i * n..(i + 1) * n];
    let mut kept: Vec<f64> = Vec::with_capacity(flat.len());
    kept.extend_from_slice(w(0));
    let mut anchor = 0;
    let mut candidate = 1;
    while candidate < count {
        if distance(w(candidate), w(anchor)) <= tolerance {
            // A repeat of the anchor: it cannot be an end of a segment.
            candidate += 1;
            continue;
        }
        // Extend the straight run from `anchor` as far as every skipped waypoint allows.
        let mut reach = candidate;
        while reach + 1 < count && run_is_straight(flat, n, anchor, reach + 1, tolerance) {
            reach += 1;
        }
        kept.extend_from_slice(w(reach));
        anchor = reach;
        candidate = reach + 1;
    }
    let kept_count = kept.len() / n;
    if kept_count > 1 && kept[kept.len() - n..] != *path.end() {
        // The last point was dropped as a repeat of its anchor: end exactly at the path's end.
        let last = kept.len() - n;
        kept[last..].copy_from_slice(path.end());
    } else if kept_count == 1 && count > 1 && path.end() != path.start() {
        kept.extend_from_slice(path.end());
    }
    Ok(JointPath::from_valid_flat(n, kept))
}

/// True when every waypoint strictly between `first` and `last` (indices into the flat
/// `values`, `n` per waypoint) lies within `tolerance` of the segment joining them, with
/// strictly increasing progress along it.
fn run_is_straight(values: &[f64], n: usize, first: usize, last: usize, tolerance: f64) -> bool {
    let w = |i: usize| &values[i * n..(i + 1) * n];
    let (a, b) = (w(first), w(last));
    let length_sq: f64 = a.iter().zip(b).map(|(a, b)| (b - a) * (b - a)).sum();
    if length_sq <= tolerance * tolerance || length_sq == 0.0 {
        return false;
    }
    let mut previous_progress = 0.0;
    for index in first + 1..last {
        let p = w(index);
        // (p − a)·(b − a) / |b − a|², without a vector for either difference.
        let progress = p
            .iter()
            .zip(a.iter().zip(b))
            .map(|(p, (a, b))| (p - a) * (b - a))
            .sum::<f64>()
            / length_sq;
        if !(0.0..=1.0).contains(&progress) || progress < previous_progress {
            return false;
        }
        let off_line = p
            .iter()
            .zip(a.iter().zip(b))
            .map(|(p, (a, b))| {
                let d = p - a - (b - a) * progress;
                d * d
            })
            .sum::<f64>()
            .sqrt();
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
/// let path = JointPath::from_states(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])?;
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
    F: FnMut(&[f64], &[f64]) -> bool,
{
    let n = path.joint_count();
    for segment in 0..path.waypoint_count() - 1 {
        let pair = &path.as_flat()[segment * n..(segment + 2) * n];
        if !motion_valid(&pair[..n], &pair[n..]) {
            return Err(TimingError::InvalidInputSegment { segment });
        }
    }
    let mut waypoints = path.as_flat().to_vec();
    // The two shortcut ends, reused by every attempt.
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    for _ in 0..options.iterations {
        let segment_count = waypoints.len() / n - 1;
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
        let w = |k: usize| &waypoints[k * n..(k + 1) * n];
        lerp_into(&mut a, w(i), w(i + 1), rng.random_range(0.0..1.0));
        lerp_into(&mut b, w(j), w(j + 1), rng.random_range(0.0..1.0));
        let detour = distance(w(i + 1), &a)
            + (i + 1..j).map(|k| distance(w(k + 1), w(k))).sum::<f64>()
            + distance(&b, w(j));
        let direct = distance(&b, &a);
        // Below this gain the shortcut only adds waypoints on an already straight stretch.
        if direct >= detour - 1e-12 || !motion_valid(&a, &b) {
            continue;
        }
        // Waypoints i + 1 ..= j give way to a and b, in place.
        waypoints.splice((i + 1) * n..(j + 1) * n, a.iter().chain(&b).copied());
    }
    remove_collinear(&JointPath::from_valid_flat(n, waypoints), 0.0)
}
