//! Joint limits: one type for every crate that needs them (kinematics reads
//! them from a URDF, timing obeys them, a joint-space checker bounds by them).

use crate::space::Bounds;

/// Limits of one joint, in radians (revolute) or metres (prismatic), per
/// second, per second squared and per second cubed. An absent limit is
/// `f64::INFINITY` (lower position: `-f64::INFINITY`), never zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Lowest position.
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest speed magnitude.
    pub velocity: f64,
    /// Largest acceleration magnitude.
    pub acceleration: f64,
    /// Largest jerk magnitude.
    pub jerk: f64,
}

impl JointLimit {
    /// No limit on position, speed, acceleration or jerk.
    pub const UNLIMITED: JointLimit = JointLimit {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        acceleration: f64::INFINITY,
        jerk: f64::INFINITY,
    };

    /// Whether `value` lies in `[lower, upper]`.
    #[inline]
    pub fn contains(&self, value: f64) -> bool {
        value >= self.lower && value <= self.upper
    }

    /// `value` moved into `[lower, upper]`.
    #[inline]
    pub fn clamp(&self, value: f64) -> f64 {
        value.max(self.lower).min(self.upper)
    }

    /// The first field that is NaN, has `lower > upper`, or a rate limit that
    /// is not above zero, as `(field, value)`.
    pub fn first_invalid(&self) -> Option<(&'static str, f64)> {
        for (field, value) in [("lower", self.lower), ("upper", self.upper)] {
            if value.is_nan() {
                return Some((field, value));
            }
        }
        if self.lower > self.upper {
            return Some(("lower", self.lower));
        }
        for (field, value) in [
            ("velocity", self.velocity),
            ("acceleration", self.acceleration),
            ("jerk", self.jerk),
        ] {
            if value.is_nan() || value <= 0.0 {
                return Some((field, value));
            }
        }
        None
    }
}

/// The limits of every joint of a robot, joint 0 first: the one source a
/// robot's position bounds, speed and acceleration limits are read from.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    joints: Vec<JointLimit>,
}

/// A joint limit that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("joint {joint}: {field} = {value}: {reason}")]
pub struct LimitError {
    /// 0-based joint index.
    pub joint: usize,
    /// Which limit.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What is wrong.
    pub reason: &'static str,
}

impl JointLimits {
    /// Validates and wraps per-joint limits.
    ///
    /// # Errors
    /// A [`LimitError`] for the first NaN, inverted range or non-positive rate.
    ///
    /// # Example
    /// ```
    /// use fieldtree_core::{JointLimit, JointLimits};
    /// let limits = JointLimits::new(vec![
    ///     JointLimit { lower: -1.0, upper: 1.0, velocity: 2.0, ..JointLimit::UNLIMITED };
    ///     3
    /// ]).unwrap();
    /// assert_eq!(limits.len(), 3);
    /// assert_eq!(limits.position_bounds::<3>().unwrap().upper, [1.0; 3]);
    /// assert!(limits.position_bounds::<2>().is_none(), "wrong joint count");
    /// ```
    pub fn new(joints: Vec<JointLimit>) -> Result<Self, LimitError> {
        for (joint, limit) in joints.iter().enumerate() {
            if let Some((field, value)) = limit.first_invalid() {
                let reason = match field {
                    "lower" | "upper" if !value.is_nan() => "lower limit above upper limit",
                    "lower" | "upper" => "not a number",
                    _ => "must be above zero (infinity for none)",
                };
                return Err(LimitError {
                    joint,
                    field,
                    value,
                    reason,
                });
            }
        }
        Ok(Self { joints })
    }

    /// Per-joint limits.
    pub fn joints(&self) -> &[JointLimit] {
        &self.joints
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Whether there are no joints.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// The position limits as the bounds of an `N`-joint state space, or
    /// `None` when the robot does not have `N` joints.
    pub fn position_bounds<const N: usize>(&self) -> Option<Bounds<N>> {
        (self.joints.len() == N).then(|| {
            Bounds::new(
                std::array::from_fn(|i| self.joints[i].lower),
                std::array::from_fn(|i| self.joints[i].upper),
            )
        })
    }

    /// Whether `q` (one value per joint) is within every position limit.
    pub fn contains(&self, q: &[f64]) -> bool {
        q.len() == self.joints.len() && q.iter().zip(&self.joints).all(|(v, l)| l.contains(*v))
    }
}
