//! Joints of a serial chain and their limits.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::KinematicsError;

/// How a joint moves its child frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, bounded by the position limits.
    Revolute,
    /// Rotation about the axis without position limits.
    Continuous,
    /// Translation along the axis.
    Prismatic,
}

/// Limits of one joint, in radians (revolute) or metres (prismatic), per
/// second and per second squared. An absent limit is `f64::INFINITY`
/// (lower position: `-f64::INFINITY`), never zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position.
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest speed magnitude.
    pub velocity: f64,
    /// Largest acceleration magnitude.
    pub acceleration: f64,
}

impl JointLimits {
    /// No limit on position, speed or acceleration.
    pub const UNLIMITED: JointLimits = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        acceleration: f64::INFINITY,
    };

    /// Whether `value` lies in `[lower, upper]`.
    pub fn contains(&self, value: f64) -> bool {
        value >= self.lower && value <= self.upper
    }

    /// `value` moved into `[lower, upper]`.
    pub fn clamp(&self, value: f64) -> f64 {
        value.max(self.lower).min(self.upper)
    }

    /// Rejects NaN anywhere, `lower > upper`, and non-positive speed or
    /// acceleration bounds.
    pub(crate) fn validate(&self, joint: &str) -> Result<(), KinematicsError> {
        for (field, value) in [("lower limit", self.lower), ("upper limit", self.upper)] {
            if value.is_nan() {
                return Err(KinematicsError::NonFinite {
                    owner: format!("joint {joint}"),
                    field,
                    value,
                });
            }
        }
        if self.lower > self.upper {
            return Err(KinematicsError::InvalidValue {
                owner: format!("joint {joint}"),
                field: "lower limit",
                value: self.lower,
                reason: "above the upper limit",
            });
        }
        for (field, value) in [
            ("velocity limit", self.velocity),
            ("acceleration limit", self.acceleration),
        ] {
            if value.is_nan() || value <= 0.0 {
                return Err(KinematicsError::InvalidValue {
                    owner: format!("joint {joint}"),
                    field,
                    value,
                    reason: "must be positive (use infinity for no limit)",
                });
            }
        }
        Ok(())
    }
}

/// One actuated joint of a [`crate::Chain`].
///
/// The joint's frame, after the motion, is
/// `previous_joint_frame * origin * motion(axis, value + offset)`, where the
/// previous joint frame is the chain base for the first joint. Fixed joints
/// of a URDF are folded into `origin`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name, from the URDF or generated (`joint1`, ...) for DH chains.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Pose of the joint frame before motion, in the previous joint frame.
    pub origin: Isometry3<f64>,
    /// Unit axis of motion in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Added to the joint value before the motion is applied (the DH
    /// `theta` or `d` offset); zero for URDF joints.
    pub offset: f64,
    /// Position, speed and acceleration limits.
    pub limits: JointLimits,
}

impl Joint {
    /// The motion the joint applies for `value`.
    #[inline(always)]
    pub fn motion(&self, value: f64) -> Isometry3<f64> {
        let v = value + self.offset;
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => {
                let (sin, cos) = (0.5 * v).sin_cos();
                let a = self.axis.as_ref();
                let rotation = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
                    cos,
                    a.x * sin,
                    a.y * sin,
                    a.z * sin,
                ));
                Isometry3::from_parts(Translation3::identity(), rotation)
            }
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(self.axis.as_ref() * v),
                UnitQuaternion::identity(),
            ),
        }
    }

    /// Whether the joint rotates (revolute or continuous).
    pub fn is_rotational(&self) -> bool {
        !matches!(self.kind, JointKind::Prismatic)
    }
}
