//! Chains from Denavit–Hartenberg parameters, in both conventions.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::chain::{Chain, Link};
use crate::error::KinematicsError;
use fieldtree_core::JointLimit;

use crate::joint::{Joint, JointKind};

/// Which Denavit–Hartenberg convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH: `T(i-1, i) = Rz(θi) Tz(di) Tx(ai) Rx(αi)`, the
    /// matrix the RRT+APF paper prints as eq. 17. Joint `i` turns about
    /// `z(i-1)`.
    Standard,
    /// Modified (proximal, Craig) DH: `T(i-1, i) = Rx(α(i-1)) Tx(a(i-1))
    /// Rz(θi) Tz(di)`; row `i` holds `a(i-1)`, `α(i-1)`, `di`, `θi`. Joint `i`
    /// turns about `zi`.
    Modified,
}

/// Whether the row's variable is `θ` (revolute) or `d` (prismatic).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhJointKind {
    /// `θ = q + theta_offset`.
    Revolute,
    /// `d = q + d`.
    Prismatic,
}

/// One row of a DH table, in metres and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Link length `a` (in the modified convention, `a(i-1)`).
    pub a: f64,
    /// Link twist `α` (in the modified convention, `α(i-1)`).
    pub alpha: f64,
    /// Link offset `d` (the constant part for a prismatic row).
    pub d: f64,
    /// Constant added to the joint value for a revolute row (`θ` for a
    /// prismatic row).
    pub theta_offset: f64,
    /// Revolute or prismatic.
    pub kind: DhJointKind,
    /// Limits of the joint variable.
    pub limits: JointLimit,
}

impl DhRow {
    /// Whether every number of row `index` (0-based; errors count from 1,
    /// as tables do) is finite.
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`] naming the row, the field and the value.
    pub(crate) fn check_finite(&self, index: usize) -> Result<(), KinematicsError> {
        for (field, value) in [
            ("a", self.a),
            ("alpha", self.alpha),
            ("d", self.d),
            ("theta_offset", self.theta_offset),
        ] {
            if !value.is_finite() {
                return Err(KinematicsError::NonFinite {
                    owner: format!("DH row {}", index + 1),
                    field,
                    value,
                });
            }
        }
        Ok(())
    }

    /// A revolute row without a θ offset.
    pub fn revolute(a: f64, alpha: f64, d: f64, limits: JointLimit) -> DhRow {
        DhRow {
            a,
            alpha,
            d,
            theta_offset: 0.0,
            kind: DhJointKind::Revolute,
            limits,
        }
    }
}

fn rot_x(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

fn rot_z(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

fn trans(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

impl Chain {
    /// Builds a chain from a DH table. The links are `base_link` (frame 0)
    /// and `link1`…`linkN` (DH frames 1…N), joints `joint1`…`jointN`; the tip
    /// is `linkN`.
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`] naming the row and field for NaN or
    /// infinite parameters; limit errors as in [`Chain::new`].
    ///
    /// # Example
    /// ```
    /// use fieldtree_kinematics::{Chain, DhConvention, DhRow, JointLimit};
    /// // A planar two-link arm, 0.4 m and 0.3 m.
    /// let rows = [
    ///     DhRow::revolute(0.4, 0.0, 0.0, JointLimit::UNLIMITED),
    ///     DhRow::revolute(0.3, 0.0, 0.0, JointLimit::UNLIMITED),
    /// ];
    /// let arm = Chain::from_dh("planar", DhConvention::Standard, &rows)?;
    /// let tip = arm.tip_pose(&[0.0, std::f64::consts::FRAC_PI_2])?;
    /// assert!((tip.translation.vector - nalgebra::Vector3::new(0.4, 0.3, 0.0)).norm() < 1e-12);
    /// # Ok::<(), fieldtree_kinematics::KinematicsError>(())
    /// ```
    pub fn from_dh(
        name: impl Into<String>,
        convention: DhConvention,
        rows: &[DhRow],
    ) -> Result<Chain, KinematicsError> {
        for (i, row) in rows.iter().enumerate() {
            row.check_finite(i)?;
        }
        let mut joints = Vec::with_capacity(rows.len());
        let mut links = Vec::with_capacity(rows.len() + 1);
        links.push(Link {
            name: "base_link".to_string(),
            parent_joint: None,
            offset: Isometry3::identity(),
            collision: Vec::new(),
        });
        // In the standard convention the constant part of row i sits after
        // joint i's motion: it becomes link i's offset and the origin of
        // joint i+1.
        let mut standard_tail = Isometry3::identity();
        for (i, row) in rows.iter().enumerate() {
            let (kind, offset) = match row.kind {
                DhJointKind::Revolute => (JointKind::Revolute, row.theta_offset),
                DhJointKind::Prismatic => (JointKind::Prismatic, row.d),
            };
            let (origin, link_offset) = match (convention, row.kind) {
                (DhConvention::Standard, DhJointKind::Revolute) => {
                    let tail = trans(0.0, 0.0, row.d) * trans(row.a, 0.0, 0.0) * rot_x(row.alpha);
                    (std::mem::replace(&mut standard_tail, tail), tail)
                }
                (DhConvention::Standard, DhJointKind::Prismatic) => {
                    let tail = trans(row.a, 0.0, 0.0) * rot_x(row.alpha);
                    let origin = standard_tail * rot_z(row.theta_offset);
                    standard_tail = tail;
                    (origin, tail)
                }
                (DhConvention::Modified, DhJointKind::Revolute) => (
                    rot_x(row.alpha) * trans(row.a, 0.0, 0.0) * trans(0.0, 0.0, row.d),
                    Isometry3::identity(),
                ),
                (DhConvention::Modified, DhJointKind::Prismatic) => (
                    rot_x(row.alpha) * trans(row.a, 0.0, 0.0) * rot_z(row.theta_offset),
                    Isometry3::identity(),
                ),
            };
            joints.push(Joint {
                name: format!("joint{}", i + 1),
                kind,
                origin,
                axis: Vector3::z_axis(),
                offset,
                limits: row.limits,
            });
            links.push(Link {
                name: format!("link{}", i + 1),
                parent_joint: Some(i),
                offset: link_offset,
                collision: Vec::new(),
            });
        }
        let tip = links.len() - 1;
        Chain::new(name, joints, links, tip)
    }
}
