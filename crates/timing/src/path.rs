//! Validated joint-space waypoint paths: the input every other step starts from.

use nalgebra::DVector;

use crate::error::{TimingError, fmt_value};

/// A polyline in joint space: at least one waypoint, all with the same joint count, every
/// coordinate finite (radians for revolute joints).
///
/// The constructor is the only way in, so every function taking a `JointPath` can rely on
/// these facts without re-checking them.
///
/// ```
/// use fieldtree_timing::JointPath;
/// use nalgebra::DVector;
///
/// let path = JointPath::new(vec![
///     DVector::from_vec(vec![0.0, 0.0]),
///     DVector::from_vec(vec![1.0, 0.5]),
/// ])?;
/// assert_eq!(path.joint_count(), 2);
/// assert!((path.length() - 1.25_f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    waypoints: Vec<DVector<f64>>,
}

impl JointPath {
    /// Validates `waypoints` and wraps them.
    ///
    /// # Errors
    /// [`TimingError::EmptyPath`], [`TimingError::ZeroJoints`],
    /// [`TimingError::WaypointDimension`] or [`TimingError::NonFiniteWaypoint`], naming the
    /// first offending waypoint and joint.
    pub fn new(waypoints: Vec<DVector<f64>>) -> Result<Self, TimingError> {
        let first = waypoints.first().ok_or(TimingError::EmptyPath)?;
        let expected = first.len();
        if expected == 0 {
            return Err(TimingError::ZeroJoints { field: "waypoint" });
        }
        for (waypoint, q) in waypoints.iter().enumerate() {
            if q.len() != expected {
                return Err(TimingError::WaypointDimension {
                    waypoint,
                    expected,
                    found: q.len(),
                });
            }
            if let Some((joint, value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(TimingError::NonFiniteWaypoint {
                    waypoint,
                    joint,
                    value: fmt_value(*value),
                });
            }
        }
        Ok(Self { waypoints })
    }

    /// Builds a path from rows of plain numbers, one row a waypoint.
    ///
    /// ```
    /// use fieldtree_timing::JointPath;
    /// let path = JointPath::from_rows(&[vec![0.0, 1.0], vec![0.5, 1.0]])?;
    /// assert_eq!(path.waypoints().len(), 2);
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    ///
    /// # Errors
    /// As [`JointPath::new`].
    pub fn from_rows(rows: &[Vec<f64>]) -> Result<Self, TimingError> {
        Self::new(rows.iter().map(|r| DVector::from_column_slice(r)).collect())
    }

    /// The waypoints, in order.
    pub fn waypoints(&self) -> &[DVector<f64>] {
        &self.waypoints
    }

    /// Number of joints of every waypoint.
    pub fn joint_count(&self) -> usize {
        self.waypoints[0].len()
    }

    /// Sum of the Euclidean joint-space lengths of the segments.
    pub fn length(&self) -> f64 {
        self.waypoints
            .windows(2)
            .map(|w| (&w[1] - &w[0]).norm())
            .sum()
    }

    /// First waypoint.
    pub fn start(&self) -> &DVector<f64> {
        &self.waypoints[0]
    }

    /// Last waypoint.
    pub fn end(&self) -> &DVector<f64> {
        &self.waypoints[self.waypoints.len() - 1]
    }

    /// Consumes the path, returning its waypoints.
    pub fn into_waypoints(self) -> Vec<DVector<f64>> {
        self.waypoints
    }

    /// Wraps waypoints already known to be valid (same length, finite, non-empty).
    pub(crate) fn from_valid(waypoints: Vec<DVector<f64>>) -> Self {
        debug_assert!(!waypoints.is_empty());
        Self { waypoints }
    }
}
