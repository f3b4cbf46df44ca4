//! The jerk-limited baseline: stop at every waypoint, a seven-phase S-curve on each segment.

use fieldtree_core::JointLimits;

use crate::error::TimingError;
use crate::geometry::{GeometricPath, Segment};
use crate::limits::check_limits;
use crate::path::JointPath;
use crate::trajectory::{Piece, Trajectory};

/// The jerk-limited baseline: the polyline through `path`'s waypoints, at rest with zero
/// acceleration at every waypoint, and on each segment a synchronised seven-phase S-curve
/// (jerk +J, 0, −J to accelerate; cruise; −J, 0, +J to brake) limited by
/// |q̇ᵢ| ≤ vᵢ, |q̈ᵢ| ≤ aᵢ and |q⃛ᵢ| ≤ jᵢ, all three from `limits` (rad/s, rad/s², rad/s³).
///
/// On a segment with unit direction d, the path limits are min vᵢ/|dᵢ|, min aᵢ/|dᵢ| and
/// min jᵢ/|dᵢ|; the peak speed is the velocity limit if the segment is long enough, and
/// otherwise solved in closed form so the two ramps meet exactly. A joint with no jerk limit
/// (infinite, the [`fieldtree_core::JointLimit`] convention) does not bind; where no moving
/// joint has one, the jerk phases take no time and the segment is the trapezoidal profile.
///
/// Guarantees: every joint within its velocity, acceleration and jerk limits at every time
/// (up to rounding); acceleration continuous where the jerk is limited, zero at every
/// waypoint; never faster than [`crate::trapezoidal`] on the same path, and equal to it as
/// the jerk limit grows.
///
/// ```
/// use fieldtree_timing::{JointLimit, JointLimits, JointPath, s_curve, trapezoidal};
///
/// // 10 rad at 1 rad/s, 1 rad/s², 1 rad/s³: 2 s to reach full speed (1 rad), 8 s cruise,
/// // 2 s to stop.
/// let path = JointPath::from_states(&[[0.0], [10.0]])?;
/// let limit = JointLimit { velocity: 1.0, acceleration: 1.0, jerk: 1.0, ..JointLimit::UNLIMITED };
/// let limits = JointLimits::new(vec![limit])?;
/// let smooth = s_curve(&path, &limits)?;
/// assert!((smooth.duration() - 12.0).abs() < 1e-12);
/// assert!(smooth.duration() > trapezoidal(&path, &limits)?.duration());
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::LimitDimension`] when the limits do not match the path's joint count,
/// [`TimingError::InvalidLimit`] for an infinite velocity or acceleration limit. (Zero,
/// negative and NaN jerk limits cannot reach here: [`fieldtree_core::JointLimits::new`]
/// rejects them, naming the joint, field and value.)
pub fn s_curve(path: &JointPath, limits: &JointLimits) -> Result<Trajectory, TimingError> {
    check_limits(limits, path.joint_count())?;
    let geometry = GeometricPath::polyline(path);
    let mut pieces = Vec::with_capacity(7 * geometry.segment_count());
    for (index, segment) in geometry.segments().enumerate() {
        // A polyline has only lines.
        let Segment::Line {
            direction, length, ..
        } = segment
        else {
            continue;
        };
        let mut speed = f64::INFINITY;
        let mut acceleration = f64::INFINITY;
        let mut path_jerk = f64::INFINITY;
        for (d, limit) in direction.iter().zip(limits.joints()) {
            let d = d.abs();
            if d > 0.0 {
                speed = speed.min(limit.velocity / d);
                acceleration = acceleration.min(limit.acceleration / d);
                path_jerk = path_jerk.min(limit.jerk / d);
            }
        }
        push_s_curve(&mut pieces, index, length, speed, acceleration, path_jerk);
    }
    Ok(Trajectory::from_pieces(geometry, pieces))
}

/// Durations of the jerk ramp and of the constant-acceleration phase that take the path
/// speed from 0 to `peak` (and the distance covered), under acceleration `a` and jerk `j`.
fn ramp(peak: f64, a: f64, j: f64) -> (f64, f64, f64) {
    let (jerk_time, hold_time) = if peak * j >= a * a {
        (a / j, peak / a - a / j)
    } else {
        ((peak / j).sqrt(), 0.0)
    };
    // The speed curve of a ramp is point-symmetric about its middle: mean speed peak/2.
    let distance = 0.5 * peak * (2.0 * jerk_time + hold_time);
    (jerk_time, hold_time, distance)
}

/// Largest peak speed whose two ramps together cover exactly `length`.
fn peak_speed_for(length: f64, a: f64, j: f64) -> f64 {
    // With a hold phase: 2·distance = peak (peak/a + a/j) = length, a quadratic in peak.
    let with_hold = 0.5 * a * (-a / j + ((a / j).powi(2) + 4.0 * length / a).sqrt());
    if with_hold * j >= a * a {
        with_hold
    } else {
        // Without: 2·peak·sqrt(peak/j) = length.
        (0.5 * length * j.sqrt()).powf(2.0 / 3.0)
    }
}

fn push_s_curve(
    pieces: &mut Vec<Piece>,
    segment: usize,
    length: f64,
    speed_limit: f64,
    acceleration_limit: f64,
    jerk_limit: f64,
) {
    let (_, _, full_ramp) = ramp(speed_limit, acceleration_limit, jerk_limit);
    let (peak, cruise_length) = if 2.0 * full_ramp <= length {
        (speed_limit, length - 2.0 * full_ramp)
    } else {
        (
            peak_speed_for(length, acceleration_limit, jerk_limit).min(speed_limit),
            0.0,
        )
    };
    let (jerk_time, hold_time, _) = ramp(peak, acceleration_limit, jerk_limit);
    let j = jerk_limit;
    // The acceleration at the end of the first jerk phase, j·t_j, is the ramp's peak. With
    // no jerk limit the jerk phases take no time and the acceleration steps straight to the
    // limit, so the acceleration after each phase is given, not integrated: j · 0 would be
    // NaN.
    let peak_acceleration = if j.is_finite() {
        j * jerk_time
    } else {
        acceleration_limit
    };
    let phases = [
        (j, jerk_time, peak_acceleration),
        (0.0, hold_time, peak_acceleration),
        (-j, jerk_time, 0.0),
        (0.0, cruise_length / peak, 0.0),
        (-j, jerk_time, -peak_acceleration),
        (0.0, hold_time, -peak_acceleration),
        (j, jerk_time, 0.0),
    ];
    let (mut s, mut v, mut a) = (0.0f64, 0.0f64, 0.0f64);
    for (phase_jerk, duration, acceleration_after) in phases {
        if duration > 0.0 {
            let s_end = s + duration * (v + duration * (0.5 * a + duration * phase_jerk / 6.0));
            let v_end = v + duration * (a + 0.5 * phase_jerk * duration);
            pieces.push(Piece {
                segment,
                s_start: s,
                s_end: s_end.min(length),
                speed_start: v,
                speed_end: v_end.max(0.0),
                path_acceleration: a,
                path_jerk: phase_jerk,
                duration,
            });
            s = s_end;
            v = v_end;
        }
        a = acceleration_after;
    }
}
