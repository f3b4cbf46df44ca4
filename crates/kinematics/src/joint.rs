//! Joints of a serial chain, and the check of their limits.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use fieldtree_core::JointLimit;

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

/// Rejects what [`JointLimit::first_invalid`] rejects (NaN anywhere,
/// `lower > upper`, a rate limit that is not above zero), naming the joint
/// and the field in this crate's error type.
pub(crate) fn validate_limit(limit: &JointLimit, joint: &str) -> Result<(), KinematicsError> {
    let Some((field, value)) = limit.first_invalid() else {
        return Ok(());
    };
    let owner = format!("joint {joint}");
    let field = match field {
        "lower" => "lower limit",
        "upper" => "upper limit",
        "velocity" => "velocity limit",
        "acceleration" => "acceleration limit",
        _ => "jerk limit",
    };
    Err(match field {
        "lower limit" | "upper limit" if value.is_nan() => KinematicsError::NonFinite {
            owner,
            field,
            value,
        },
        "lower limit" | "upper limit" => KinematicsError::InvalidValue {
            owner,
            field,
            value,
            reason: "above the upper limit",
        },
        _ => KinematicsError::InvalidValue {
            owner,
            field,
            value,
            reason: "must be positive (use infinity for no limit)",
        },
    })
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
    /// Position, speed, acceleration and jerk limits.
    pub limits: JointLimit,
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
