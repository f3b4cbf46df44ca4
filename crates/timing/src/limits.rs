//! Timing's requirements on [`fieldtree_core::JointLimits`], checked at every entry point
//! so the solvers never see an infinite, zero or NaN rate limit.

use fieldtree_core::{JointLimit, JointLimits};

use crate::error::{TimingError, fmt_value};

/// Checks that `limits` fit a path of `joint_count` joints and that every velocity and
/// acceleration limit is finite and > 0: a time law cannot be built on "no limit". Jerk may
/// be infinite (no jerk limit); [`fieldtree_core::JointLimits::new`] has already ruled out
/// NaN and non-positive values.
pub(crate) fn check_limits(limits: &JointLimits, joint_count: usize) -> Result<(), TimingError> {
    if limits.len() != joint_count {
        return Err(TimingError::LimitDimension {
            field: "joint",
            expected: joint_count,
            found: limits.len(),
        });
    }
    for (joint, limit) in limits.joints().iter().enumerate() {
        for (field, value) in [
            ("velocity", limit.velocity),
            ("acceleration", limit.acceleration),
        ] {
            check_rate(field, joint, value)?;
        }
    }
    Ok(())
}

fn check_rate(field: &'static str, joint: usize, value: f64) -> Result<(), TimingError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(TimingError::InvalidLimit {
            field,
            joint,
            value: fmt_value(value),
        })
    }
}

/// Joint limits with the given velocity (rad/s) and acceleration (rad/s²) limits and no
/// position or jerk limit: what timing needs, for callers that have no robot model.
///
/// ```
/// use fieldtree_timing::{TimingError, rate_limits};
///
/// let limits = rate_limits(&[1.0, 2.0], &[4.0, 4.0])?;
/// assert_eq!(limits.len(), 2);
/// assert_eq!(limits.joints()[1].velocity, 2.0);
///
/// let bad = rate_limits(&[1.0, 0.0], &[4.0, 4.0]);
/// assert!(matches!(bad, Err(TimingError::InvalidLimit { field: "velocity", joint: 1, .. })));
/// # Ok::<(), TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::ZeroJoints`] for empty slices, [`TimingError::LimitDimension`] when the two
/// lengths differ, [`TimingError::InvalidLimit`] for a zero, negative or non-finite entry.
pub fn rate_limits(velocity: &[f64], acceleration: &[f64]) -> Result<JointLimits, TimingError> {
    if velocity.is_empty() {
        return Err(TimingError::ZeroJoints {
            field: "velocity limits",
        });
    }
    if acceleration.len() != velocity.len() {
        return Err(TimingError::LimitDimension {
            field: "acceleration",
            expected: velocity.len(),
            found: acceleration.len(),
        });
    }
    for (joint, &value) in velocity.iter().enumerate() {
        check_rate("velocity", joint, value)?;
    }
    for (joint, &value) in acceleration.iter().enumerate() {
        check_rate("acceleration", joint, value)?;
    }
    let joints = velocity
        .iter()
        .zip(acceleration)
        .map(|(&velocity, &acceleration)| JointLimit {
            velocity,
            acceleration,
            ..JointLimit::UNLIMITED
        })
        .collect();
    Ok(JointLimits::new(joints)?)
}
