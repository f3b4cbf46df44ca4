//! The one error type of the crate: every variant names the offending field and value.

use thiserror::Error;

/// Why a timing operation refused its input or could not finish.
///
/// Every variant carries enough to reproduce the failure: the field, the index of the
/// waypoint or joint, and the rejected value.
///
/// ```
/// use fieldtree_timing::{JointPath, TimingError};
///
/// let err = JointPath::from_states(&[[0.0, f64::NAN]]).unwrap_err();
/// assert_eq!(err, TimingError::NonFiniteWaypoint { waypoint: 0, joint: 1, value: f64::NAN.to_string() });
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TimingError {
    /// A path was given no waypoints at all.
    #[error("path has no waypoints")]
    EmptyPath,
    /// A waypoint (or limit vector) has zero joints.
    #[error("{field} has zero joints")]
    ZeroJoints {
        /// Which input had no joints.
        field: &'static str,
    },
    /// A waypoint's length differs from the first waypoint's.
    #[error("waypoint {waypoint} has {found} joints, expected {expected}")]
    WaypointDimension {
        /// Index of the offending waypoint.
        waypoint: usize,
        /// Joint count of waypoint 0.
        expected: usize,
        /// Joint count of the offending waypoint.
        found: usize,
    },
    /// A waypoint coordinate is NaN or infinite.
    #[error("waypoint {waypoint} joint {joint} is not finite: {value}")]
    NonFiniteWaypoint {
        /// Index of the offending waypoint.
        waypoint: usize,
        /// Joint index inside the waypoint.
        joint: usize,
        /// The rejected value, formatted (NaN does not compare equal to itself).
        value: String,
    },
    /// The joint limits (or a limit list) have a different joint count from the path's.
    #[error("{field} limits have {found} joints, the path has {expected}")]
    LimitDimension {
        /// `"joint"` for a [`fieldtree_core::JointLimits`], `"acceleration"` for
        /// [`crate::rate_limits`]' second list.
        field: &'static str,
        /// The path's joint count.
        expected: usize,
        /// The limit vector's length.
        found: usize,
    },
    /// A velocity or acceleration limit is zero, negative or not finite: timing needs a
    /// finite rate limit on every joint.
    #[error("{field} limit of joint {joint} must be finite and > 0, got {value}")]
    InvalidLimit {
        /// `"velocity"` or `"acceleration"`.
        field: &'static str,
        /// Joint index.
        joint: usize,
        /// The rejected value, formatted.
        value: String,
    },
    /// [`fieldtree_core::JointLimits::new`] rejected a limit (NaN, lower above upper, or a
    /// rate that is not above zero), naming the joint, field and value.
    #[error(transparent)]
    Limits(#[from] fieldtree_core::LimitError),
    /// A scalar parameter is out of its documented range.
    #[error("parameter {field} = {value} is out of range: {expected}")]
    InvalidParameter {
        /// Parameter name, as in the options struct.
        field: &'static str,
        /// The rejected value, formatted.
        value: String,
        /// The accepted range, in words.
        expected: &'static str,
    },
    /// A segment of the input path already fails the caller's motion validity check, so no
    /// post-processing can be trusted to keep the path valid.
    #[error("input path segment {segment} (waypoint {segment} to {next}) fails the motion validity check", next = segment + 1)]
    InvalidInputSegment {
        /// Index of the segment's first waypoint.
        segment: usize,
    },
    /// Joint names given for export do not match the trajectory.
    #[error("{found} joint names given for a {expected}-joint trajectory")]
    JointNameCount {
        /// The trajectory's joint count.
        expected: usize,
        /// Number of names given.
        found: usize,
    },
    /// The time-optimal solver met a numerical state it cannot continue from.
    #[error("time parameterisation failed at grid point {grid_point}: {reason}")]
    Numerical {
        /// Index of the grid point along the path.
        grid_point: usize,
        /// What went wrong.
        reason: &'static str,
    },
    /// Serialising a trajectory failed.
    #[error("export failed: {0}")]
    Export(String),
}

/// Formats a float for an error message; NaN and infinities keep their names.
pub(crate) fn fmt_value(value: f64) -> String {
    value.to_string()
}
