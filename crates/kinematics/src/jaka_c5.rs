//! The JAKA C5 six-axis cobot: Table 4 of the RRT+APF paper read in the
//! modified (Craig) DH convention, and the URDF written from it. The URDF is
//! the one source of the C5's joint limits: the DH model reads them from it.
//!
//! Why modified and not the standard matrix the paper prints: see
//! `docs/kinematics.md` and the test `table4_is_modified_dh`.

use std::f64::consts::PI;
use std::sync::OnceLock;

use fieldtree_core::{JointLimit, JointLimits};

use crate::chain::Chain;
use crate::dh::{DhConvention, DhRow};
use crate::error::KinematicsError;

/// `d1`: base to shoulder height along joint 1 (Table 4: 118.40 mm).
pub const D1: f64 = 0.118_40;
/// `a2`: upper arm, joint 2 axis to joint 3 axis (Table 4: 430.83 mm).
pub const A2: f64 = 0.430_83;
/// `a3`: forearm, joint 3 axis to joint 4 axis (Table 4: 368.95 mm).
pub const A3: f64 = 0.368_95;
/// `d4`: offset along the parallel axes 2–4 (Table 4: −114.19 mm).
pub const D4: f64 = -0.114_19;
/// `d5`: joint 4 axis to the joint 6 axis, along joint 5 (Table 4: 113.78 mm).
pub const D5: f64 = 0.113_78;
/// `d6`: joint 5 axis to the flange, along joint 6 (Table 4: 106.66 mm).
pub const D6: f64 = 0.106_66;

/// The C5's joint limits, joints 1–6, read from [`URDF`]: the one place they
/// are written (`robots/jaka_c5.urdf`; where each number comes from is in
/// `robots/jaka_c5.md`). Parsed once per process.
///
/// # Example
/// ```
/// let limits = fieldtree_kinematics::jaka_c5::joint_limits();
/// assert_eq!(limits.len(), 6);
/// let joint2 = limits.joints()[1];
/// assert_eq!((joint2.lower, joint2.upper), (-1.48, 4.62));
/// assert_eq!(joint2.velocity, 3.14);
/// ```
pub fn joint_limits() -> JointLimits {
    static LIMITS: OnceLock<JointLimits> = OnceLock::new();
    LIMITS
        .get_or_init(|| match urdf_chain() {
            Ok(chain) => chain.joint_limits().clone(),
            // The file is compiled in and loaded by the tests
            // (`c5_urdf_and_dh_model_agree_on_every_frame`), so this arm is
            // unreachable; it is spelled out to keep `expect` out of library
            // code.
            Err(error) => unreachable!("robots/jaka_c5.urdf does not load: {error}"),
        })
        .clone()
}

/// Table 4 as DH rows `(a, α, d)` in metres and radians, in the order the
/// paper prints them (which is the modified convention's `a(i-1)`, `α(i-1)`,
/// `di`), each with its joint's limits from [`joint_limits`].
pub fn table4_rows() -> [DhRow; 6] {
    let raw = [
        (0.0, 0.0, D1),
        (0.0, PI / 2.0, 0.0),
        (A2, 0.0, 0.0),
        (A3, 0.0, D4),
        (0.0, PI / 2.0, D5),
        (0.0, -PI / 2.0, D6),
    ];
    let limits = joint_limits();
    let mut rows = [DhRow::revolute(0.0, 0.0, 0.0, JointLimit::UNLIMITED); 6];
    for (i, (a, alpha, d)) in raw.into_iter().enumerate() {
        rows[i] = DhRow::revolute(a, alpha, d, limits.joints()[i]);
    }
    rows
}

/// Table 4 read in the given convention. Only [`DhConvention::Modified`]
/// gives the real C5; the standard reading is kept for the test that shows
/// why.
///
/// # Errors
/// None in practice (the table is a constant); the signature follows
/// [`Chain::from_dh`].
pub fn table4_chain(convention: DhConvention) -> Result<Chain, KinematicsError> {
    Chain::from_dh("jaka_c5", convention, &table4_rows())
}

/// The C5 as a modified-DH chain with its joint limits (from [`URDF`]): `base_link`,
/// `link1`…`link6` (the flange). No collision geometry; for that use
/// [`urdf_chain`].
///
/// # Example
/// ```
/// let c5 = fieldtree_kinematics::jaka_c5::chain();
/// let flange = c5.tip_pose(&[0.0; 6])?;
/// // Stretched out along x at the zero pose: a2 + a3 in front of the base.
/// assert!((flange.translation.x - 0.79978).abs() < 1e-12);
/// # Ok::<(), fieldtree_kinematics::KinematicsError>(())
/// ```
pub fn chain() -> Chain {
    match table4_chain(DhConvention::Modified) {
        Ok(chain) => chain,
        // The table is a compile-time constant checked by the tests, so this
        // arm is unreachable; it is spelled out to keep `expect` out of
        // library code.
        Err(error) => unreachable!("the C5 DH table is invalid: {error}"),
    }
}

/// The text of `robots/jaka_c5.urdf`, embedded at build time.
pub const URDF: &str = include_str!("../../../robots/jaka_c5.urdf");

/// The C5 loaded from [`URDF`], with collision geometry, chain
/// `base_link` → `link6`.
///
/// # Errors
/// Only if the embedded file is broken, which the tests rule out.
///
/// # Example
/// ```
/// let c5 = fieldtree_kinematics::jaka_c5::urdf_chain()?;
/// assert_eq!(c5.dof(), 6);
/// assert!(c5.links().iter().skip(1).all(|link| !link.collision.is_empty()));
/// # Ok::<(), fieldtree_kinematics::KinematicsError>(())
/// ```
pub fn urdf_chain() -> Result<Chain, KinematicsError> {
    Chain::from_urdf_str(URDF, Some("base_link"), Some("link6"), None)
}
