//! Corner blending with circular arcs in joint space (Kunz & Stilman, "Time-optimal
//! trajectory generation for path following with bounded acceleration and velocity", 2012),
//! with a bounded deviation and a re-check of everything against the caller's validity check.

use nalgebra::DVector;

use crate::error::{TimingError, fmt_value};
use crate::geometry::{GeometricPath, MIN_SEGMENT_LENGTH, Segment};
use crate::path::JointPath;

/// Corners turning by less than this (rad) are treated as straight: passed through
/// without a blend and without a stop.
const STRAIGHT_ANGLE: f64 = 1e-9;
/// Corners within this (rad) of a full reversal cannot be blended (the arc radius goes to
/// zero): the robot stops there.
const REVERSAL_MARGIN: f64 = 1e-6;

/// Settings for [`blend_corners`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendOptions {
    /// Largest joint-space (Euclidean, rad) distance between a waypoint and the blended path.
    /// Zero gives the polyline with a stop at every corner.
    pub max_deviation: f64,
    /// Arcs are handed to the validity check as chains of chords that stay within this
    /// distance (rad) of the arc; the check should be conservative by this margin.
    pub arc_check_tolerance: f64,
    /// A blend the validity check rejects is retried with half the deviation this many
    /// times before that corner becomes a stop.
    pub retries: usize,
}

impl BlendOptions {
    /// Options with the given deviation bound, a 1e-3 rad arc check tolerance and 4 retries.
    ///
    /// ```
    /// let options = fieldtree_timing::BlendOptions::with_max_deviation(0.05);
    /// assert_eq!(options.max_deviation, 0.05);
    /// ```
    pub fn with_max_deviation(max_deviation: f64) -> Self {
        Self {
            max_deviation,
            arc_check_tolerance: 1e-3,
            retries: 4,
        }
    }
}

/// A blend at one interior waypoint.
struct Blend {
    /// Distance from the waypoint, along each adjacent segment, where the arc starts or ends.
    reach: f64,
    arc: Segment,
}

/// Replaces each corner of `path` by a circular arc tangent to both adjacent segments, so
/// the path can be followed without stopping.
///
/// Following Kunz & Stilman, the arc at waypoint i, between unit directions ŷᵢ (in) and
/// ŷᵢ₊₁ (out) turning by α, starts and ends at distance ℓ from the waypoint:
/// ℓ = min(|segment in|/2, |segment out|/2, δ sin(α/2)/(1 − cos(α/2))), radius ℓ/tan(α/2), so
/// the arc comes within δ = `max_deviation` of the waypoint and adjacent blends never overlap.
/// Straight-through waypoints get no arc; reversals (α ≈ 180°) become stops.
///
/// Validity: every input segment is checked with `motion_valid` first. Then every piece of
/// the blended path is checked: the straight remainders directly, each arc as a chain of
/// chords within [`BlendOptions::arc_check_tolerance`] of it. A rejected arc is retried with
/// half the deviation, [`BlendOptions::retries`] times, and then that corner is left sharp
/// (a stop). Repeated waypoints are skipped.
///
/// ```
/// use fieldtree_timing::{BlendOptions, JointPath, blend_corners};
/// use nalgebra::DVector;
///
/// let path = JointPath::from_rows(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]])?;
/// let blended = blend_corners(&path, BlendOptions::with_max_deviation(0.1), |_, _| true)?;
/// assert_eq!(blended.stop_count(), 0);
/// let corner = DVector::from_vec(vec![1.0, 0.0]);
/// assert!(blended.distance_to(&corner) <= 0.1 + 1e-12);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::InvalidParameter`] for a negative or non-finite `max_deviation`, a
/// non-positive or non-finite `arc_check_tolerance`; [`TimingError::InvalidInputSegment`]
/// when an input segment already fails `motion_valid`.
pub fn blend_corners<F>(
    path: &JointPath,
    options: BlendOptions,
    mut motion_valid: F,
) -> Result<GeometricPath, TimingError>
where
    F: FnMut(&DVector<f64>, &DVector<f64>) -> bool,
{
    if !(options.max_deviation.is_finite() && options.max_deviation >= 0.0) {
        return Err(TimingError::InvalidParameter {
            field: "max_deviation",
            value: fmt_value(options.max_deviation),
            expected: "finite and >= 0",
        });
    }
    if !(options.arc_check_tolerance.is_finite() && options.arc_check_tolerance > 0.0) {
        return Err(TimingError::InvalidParameter {
            field: "arc_check_tolerance",
            value: fmt_value(options.arc_check_tolerance),
            expected: "finite and > 0",
        });
    }
    for (segment, w) in path.waypoints().windows(2).enumerate() {
        if !motion_valid(&w[0], &w[1]) {
            return Err(TimingError::InvalidInputSegment { segment });
        }
    }
    // Distinct consecutive waypoints only: a repeat has no direction to blend.
    let mut points: Vec<&DVector<f64>> = vec![path.start()];
    for q in &path.waypoints()[1..] {
        if (q - points[points.len() - 1]).norm() > MIN_SEGMENT_LENGTH {
            points.push(q);
        }
    }
    let mut geometry = GeometricPath {
        start: path.start().clone(),
        end: path.end().clone(),
        segments: Vec::new(),
        stops: Vec::new(),
    };
    if points.len() < 2 {
        return Ok(geometry);
    }

    // blends[i] is the blend at points[i] (None at the ends and at sharp or straight corners);
    // straight[i] says the corner needs neither blend nor stop.
    let mut blends: Vec<Option<Blend>> = (0..points.len()).map(|_| None).collect();
    let mut straight = vec![false; points.len()];
    for i in 1..points.len() - 1 {
        let incoming = points[i] - points[i - 1];
        let outgoing = points[i + 1] - points[i];
        let (len_in, len_out) = (incoming.norm(), outgoing.norm());
        let (dir_in, dir_out) = (incoming / len_in, outgoing / len_out);
        // 2·atan2(|a − b|, |a + b|) keeps full precision near 0 and near π, unlike acos.
        let turn = 2.0
            * (&dir_out - &dir_in)
                .norm()
                .atan2((&dir_out + &dir_in).norm());
        if turn < STRAIGHT_ANGLE {
            straight[i] = true;
            continue;
        }
        if turn > std::f64::consts::PI - REVERSAL_MARGIN {
            continue;
        }
        let mut deviation = options.max_deviation;
        for _ in 0..=options.retries {
            if deviation <= 0.0 {
                break;
            }
            let Some(blend) = circular_blend(
                points[i],
                &dir_in,
                &dir_out,
                turn,
                0.5 * len_in.min(len_out),
                deviation,
            ) else {
                break;
            };
            if arc_is_valid(&blend.arc, options.arc_check_tolerance, &mut motion_valid) {
                blends[i] = Some(blend);
                break;
            }
            deviation *= 0.5;
        }
    }

    for k in 0..points.len() - 1 {
        let (a, b) = (points[k], points[k + 1]);
        let direction = (b - a) / (b - a).norm();
        let start = match &blends[k] {
            Some(blend) => a + &direction * blend.reach,
            None => a.clone(),
        };
        let end = match &blends[k + 1] {
            Some(blend) => b - &direction * blend.reach,
            None => b.clone(),
        };
        let stop_here = k == 0 || (blends[k].is_none() && !straight[k]);
        let mut first_of_segment = true;
        if let Some(line) = Segment::line(start.clone(), end.clone()) {
            if !motion_valid(&start, &end) {
                // A sub-segment of a segment that passed: the check is not monotone along
                // segments, which the blend cannot work around.
                return Err(TimingError::InvalidInputSegment { segment: k });
            }
            geometry.segments.push(line);
            geometry.stops.push(stop_here);
            first_of_segment = false;
        }
        if let Some(blend) = &blends[k + 1] {
            geometry.segments.push(blend.arc.clone());
            geometry.stops.push(first_of_segment && stop_here);
        }
    }
    Ok(geometry)
}

/// The Kunz–Stilman arc at `corner`, or `None` when it would be degenerate.
fn circular_blend(
    corner: &DVector<f64>,
    dir_in: &DVector<f64>,
    dir_out: &DVector<f64>,
    turn: f64,
    half_segment: f64,
    deviation: f64,
) -> Option<Blend> {
    let half = 0.5 * turn;
    // 1 − cos(α/2) = 2 sin²(α/4), without cancellation for small turns.
    let one_minus_cos = 2.0 * (0.25 * turn).sin().powi(2);
    let reach = half_segment.min(deviation * half.sin() / one_minus_cos);
    let radius = reach / half.tan();
    if !(radius.is_finite() && radius > MIN_SEGMENT_LENGTH && reach > MIN_SEGMENT_LENGTH) {
        return None;
    }
    let bisector = dir_out - dir_in;
    let center = corner + bisector.normalize() * (radius / half.cos());
    let arc_start = corner - dir_in * reach;
    let x_axis = (&arc_start - &center) / radius;
    Some(Blend {
        reach,
        arc: Segment::Arc {
            center,
            x_axis,
            y_axis: dir_in.clone(),
            radius,
            angle: turn,
        },
    })
}

/// Checks an arc as a chain of chords whose sagitta is at most `tolerance`.
fn arc_is_valid<F>(arc: &Segment, tolerance: f64, motion_valid: &mut F) -> bool
where
    F: FnMut(&DVector<f64>, &DVector<f64>) -> bool,
{
    let Segment::Arc { radius, angle, .. } = arc else {
        return true;
    };
    // A chord spanning φ rad of a radius-r arc strays r(1 − cos(φ/2)) from it.
    let max_step = if tolerance >= *radius {
        *angle
    } else {
        2.0 * (1.0 - tolerance / radius).acos()
    };
    let chords = (angle / max_step).ceil().clamp(1.0, 1e6) as usize;
    let mut previous = arc.position(0.0);
    for k in 1..=chords {
        let next = arc.position(arc.length() * k as f64 / chords as f64);
        if !motion_valid(&previous, &next) {
            return false;
        }
        previous = next;
    }
    true
}
