//! Validated joint-space waypoint paths: the input every other step starts from.

use crate::error::{TimingError, fmt_value};
use crate::slices::distance;

/// A polyline in joint space: at least one waypoint, all with the same joint count, every
/// coordinate finite (radians for revolute joints).
///
/// The waypoints live in one flat `Vec<f64>`, waypoint k at `k · joint_count`, and are
/// handed out as `&[f64]`: a planner's `[f64; N]` states go in without a per-waypoint
/// vector, and come out as slices that compare with them directly. The constructors are
/// the only way in, so every function taking a `JointPath` can rely on these facts without
/// re-checking them.
///
/// ```
/// use fieldtree_timing::JointPath;
///
/// let states = [[0.0, 0.0], [1.0, 0.5]];
/// let path = JointPath::from_states(&states)?;
/// assert_eq!(path.joint_count(), 2);
/// assert_eq!(path.end(), states[1]);
/// assert!((path.length() - 1.25_f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    joint_count: usize,
    /// Waypoint k is `values[k * joint_count..(k + 1) * joint_count]`.
    values: Vec<f64>,
}

impl JointPath {
    /// A path through fixed-size states, the planners' `[f64; N]`.
    ///
    /// # Errors
    /// As [`JointPath::from_rows`] (rows of one length cannot mismatch).
    pub fn from_states<const N: usize>(states: &[[f64; N]]) -> Result<Self, TimingError> {
        Self::from_rows(states)
    }

    /// A path through rows of plain numbers, one row a waypoint: `&[Vec<f64>]`,
    /// `&[&[f64]]` or `&[[f64; N]]`.
    ///
    /// ```
    /// use fieldtree_timing::JointPath;
    /// let path = JointPath::from_rows(&[vec![0.0, 1.0], vec![0.5, 1.0]])?;
    /// assert_eq!(path.waypoint_count(), 2);
    /// assert_eq!(path.waypoint(1), Some(&[0.5, 1.0][..]));
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    ///
    /// # Errors
    /// [`TimingError::EmptyPath`], [`TimingError::ZeroJoints`],
    /// [`TimingError::WaypointDimension`] or [`TimingError::NonFiniteWaypoint`], naming the
    /// first offending waypoint and joint.
    pub fn from_rows<R: AsRef<[f64]>>(rows: &[R]) -> Result<Self, TimingError> {
        let expected = rows.first().ok_or(TimingError::EmptyPath)?.as_ref().len();
        if expected == 0 {
            return Err(TimingError::ZeroJoints { field: "waypoint" });
        }
        let mut values = Vec::with_capacity(expected * rows.len());
        for (waypoint, row) in rows.iter().enumerate() {
            let q = row.as_ref();
            if q.len() != expected {
                return Err(TimingError::WaypointDimension {
                    waypoint,
                    expected,
                    found: q.len(),
                });
            }
            values.extend_from_slice(q);
        }
        Self::from_flat(expected, values)
    }

    /// A path from waypoints already laid out one after another, `joint_count` values each.
    ///
    /// ```
    /// use fieldtree_timing::JointPath;
    /// let path = JointPath::from_flat(2, vec![0.0, 1.0, 0.5, 1.0])?;
    /// assert_eq!(path.start(), [0.0, 1.0]);
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    ///
    /// # Errors
    /// [`TimingError::ZeroJoints`] for `joint_count = 0`, [`TimingError::EmptyPath`] for no
    /// values, [`TimingError::WaypointDimension`] when the last waypoint is incomplete,
    /// [`TimingError::NonFiniteWaypoint`] naming the first NaN or infinity.
    pub fn from_flat(joint_count: usize, values: Vec<f64>) -> Result<Self, TimingError> {
        if joint_count == 0 {
            return Err(TimingError::ZeroJoints {
                field: "joint_count",
            });
        }
        if values.is_empty() {
            return Err(TimingError::EmptyPath);
        }
        if !values.len().is_multiple_of(joint_count) {
            return Err(TimingError::WaypointDimension {
                waypoint: values.len() / joint_count,
                expected: joint_count,
                found: values.len() % joint_count,
            });
        }
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(TimingError::NonFiniteWaypoint {
                waypoint: index / joint_count,
                joint: index % joint_count,
                value: fmt_value(values[index]),
            });
        }
        Ok(Self {
            joint_count,
            values,
        })
    }

    /// The waypoints, in order, each `joint_count` values long.
    pub fn waypoints(&self) -> std::slice::ChunksExact<'_, f64> {
        self.values.chunks_exact(self.joint_count)
    }

    /// Waypoint `index`, or `None` past the end.
    pub fn waypoint(&self, index: usize) -> Option<&[f64]> {
        let n = self.joint_count;
        self.values.get(index * n..(index + 1) * n)
    }

    /// Number of waypoints (at least one).
    pub fn waypoint_count(&self) -> usize {
        self.values.len() / self.joint_count
    }

    /// Every coordinate, waypoint after waypoint.
    pub fn as_flat(&self) -> &[f64] {
        &self.values
    }

    /// Number of joints of every waypoint.
    pub fn joint_count(&self) -> usize {
        self.joint_count
    }

    /// Sum of the Euclidean joint-space lengths of the segments.
    pub fn length(&self) -> f64 {
        let mut waypoints = self.waypoints();
        let Some(mut previous) = waypoints.next() else {
            return 0.0;
        };
        let mut length = 0.0;
        for q in waypoints {
            length += distance(previous, q);
            previous = q;
        }
        length
    }

    /// First waypoint.
    pub fn start(&self) -> &[f64] {
        &self.values[..self.joint_count]
    }

    /// Last waypoint.
    pub fn end(&self) -> &[f64] {
        &self.values[self.values.len() - self.joint_count..]
    }

    /// Consumes the path, returning its coordinates, waypoint after waypoint.
    pub fn into_flat(self) -> Vec<f64> {
        self.values
    }

    /// Wraps waypoints already known to be valid (finite, complete, non-empty).
    pub(crate) fn from_valid_flat(joint_count: usize, values: Vec<f64>) -> Self {
        debug_assert!(
            joint_count > 0 && !values.is_empty() && values.len().is_multiple_of(joint_count)
        );
        Self {
            joint_count,
            values,
        }
    }
}
