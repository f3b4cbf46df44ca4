//! The baseline profile: stop at every waypoint, trapezoidal speed on each straight segment.

use fieldtree_core::JointLimits;

use crate::error::TimingError;
use crate::geometry::{GeometricPath, Segment};
use crate::limits::check_limits;
use crate::path::JointPath;
use crate::trajectory::{Piece, Trajectory};

/// The baseline: the polyline through `path`'s waypoints, the robot at rest at every
/// waypoint, and on each segment a synchronised trapezoidal (or triangular) speed profile.
///
/// On a segment with unit direction d, the joints move together along the straight line, so
/// the path speed is limited to min vᵢ/|dᵢ| and the path acceleration to min aᵢ/|dᵢ|: the
/// joint that binds reaches its limit exactly, the others stay below theirs. Repeated
/// waypoints are skipped; a single waypoint gives a zero-duration trajectory.
///
/// Guarantees: every joint within its velocity and acceleration limits at every time (up to
/// floating-point rounding), exact rest at every waypoint, exact positions at the ends.
///
/// ```
/// use fieldtree_timing::{JointPath, rate_limits, trapezoidal};
///
/// // 1 rad at 1 rad/s and 1 rad/s²: a triangle, 1 s up and 1 s down.
/// let path = JointPath::from_states(&[[0.0], [1.0]])?;
/// let limits = rate_limits(&[1.0], &[1.0])?;
/// assert!((trapezoidal(&path, &limits)?.duration() - 2.0).abs() < 1e-12);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::LimitDimension`] when the limits do not match the path's joint count,
/// [`TimingError::InvalidLimit`] for an infinite velocity or acceleration limit.
pub fn trapezoidal(path: &JointPath, limits: &JointLimits) -> Result<Trajectory, TimingError> {
    check_limits(limits, path.joint_count())?;
    let geometry = GeometricPath::polyline(path);
    let mut pieces = Vec::with_capacity(3 * geometry.segment_count());
    for (index, segment) in geometry.segments().enumerate() {
        // A polyline has only lines.
        if let Segment::Line {
            direction, length, ..
        } = segment
        {
            let (speed_limit, acceleration_limit) = line_limits(direction, limits);
            push_trapezoid(&mut pieces, index, length, speed_limit, acceleration_limit);
        }
    }
    Ok(Trajectory::from_pieces(geometry, pieces))
}

/// Path speed and path acceleration limits on a straight line with unit `direction`.
pub(crate) fn line_limits(direction: &[f64], limits: &JointLimits) -> (f64, f64) {
    let mut speed = f64::INFINITY;
    let mut acceleration = f64::INFINITY;
    for (d, limit) in direction.iter().zip(limits.joints()) {
        let d = d.abs();
        if d > 0.0 {
            speed = speed.min(limit.velocity / d);
            acceleration = acceleration.min(limit.acceleration / d);
        }
    }
    (speed, acceleration)
}

fn push_trapezoid(
    pieces: &mut Vec<Piece>,
    segment: usize,
    length: f64,
    speed_limit: f64,
    acceleration_limit: f64,
) {
    let ramp_length = speed_limit * speed_limit / (2.0 * acceleration_limit);
    let (peak_speed, cruise_length) = if 2.0 * ramp_length <= length {
        (speed_limit, length - 2.0 * ramp_length)
    } else {
        ((length * acceleration_limit).sqrt(), 0.0)
    };
    let ramp_time = peak_speed / acceleration_limit;
    let ramp_length = 0.5 * peak_speed * ramp_time;
    pieces.push(Piece {
        segment,
        s_start: 0.0,
        s_end: ramp_length,
        speed_start: 0.0,
        speed_end: peak_speed,
        path_acceleration: acceleration_limit,
        path_jerk: 0.0,
        duration: ramp_time,
    });
    if cruise_length > 0.0 {
        pieces.push(Piece {
            segment,
            s_start: ramp_length,
            s_end: ramp_length + cruise_length,
            speed_start: peak_speed,
            speed_end: peak_speed,
            path_acceleration: 0.0,
            path_jerk: 0.0,
            duration: cruise_length / peak_speed,
        });
    }
    pieces.push(Piece {
        segment,
        s_start: length - ramp_length,
        s_end: length,
        speed_start: peak_speed,
        speed_end: 0.0,
        path_acceleration: -acceleration_limit,
        path_jerk: 0.0,
        duration: ramp_time,
    });
}
