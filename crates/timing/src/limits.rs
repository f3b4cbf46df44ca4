//! Per-joint kinematic limits, validated once so the solvers never see a zero or NaN limit.

use nalgebra::DVector;

use crate::error::{TimingError, fmt_value};

/// Symmetric per-joint limits: |q̇ᵢ| ≤ `velocity[i]` (rad/s) and |q̈ᵢ| ≤ `acceleration[i]`
/// (rad/s²). Every entry is finite and strictly positive.
///
/// ```
/// use fieldtree_timing::{JointLimits, TimingError};
/// use nalgebra::DVector;
///
/// let limits = JointLimits::new(DVector::from_vec(vec![1.0, 2.0]), DVector::from_vec(vec![4.0, 4.0]))?;
/// assert_eq!(limits.joint_count(), 2);
///
/// let bad = JointLimits::new(DVector::from_vec(vec![1.0, 0.0]), DVector::from_vec(vec![4.0, 4.0]));
/// assert!(matches!(bad, Err(TimingError::InvalidLimit { field: "velocity", joint: 1, .. })));
/// # Ok::<(), TimingError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    velocity: DVector<f64>,
    acceleration: DVector<f64>,
}

impl JointLimits {
    /// Validates and wraps the limit vectors.
    ///
    /// # Errors
    /// [`TimingError::ZeroJoints`] for empty vectors, [`TimingError::LimitDimension`] when the
    /// two lengths differ, [`TimingError::InvalidLimit`] for a zero, negative or non-finite
    /// entry.
    pub fn new(velocity: DVector<f64>, acceleration: DVector<f64>) -> Result<Self, TimingError> {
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
        check_positive("velocity", &velocity)?;
        check_positive("acceleration", &acceleration)?;
        Ok(Self {
            velocity,
            acceleration,
        })
    }

    /// Velocity limits, rad/s.
    pub fn velocity(&self) -> &DVector<f64> {
        &self.velocity
    }

    /// Acceleration limits, rad/s².
    pub fn acceleration(&self) -> &DVector<f64> {
        &self.acceleration
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.velocity.len()
    }

    /// Checks that these limits fit a path with `joint_count` joints.
    pub(crate) fn check_joint_count(&self, joint_count: usize) -> Result<(), TimingError> {
        if self.velocity.len() != joint_count {
            return Err(TimingError::LimitDimension {
                field: "velocity",
                expected: joint_count,
                found: self.velocity.len(),
            });
        }
        Ok(())
    }
}

pub(crate) fn check_positive(
    field: &'static str,
    values: &DVector<f64>,
) -> Result<(), TimingError> {
    match values
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && **v > 0.0))
    {
        Some((joint, value)) => Err(TimingError::InvalidLimit {
            field,
            joint,
            value: fmt_value(*value),
        }),
        None => Ok(()),
    }
}
