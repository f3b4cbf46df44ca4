//! Serial kinematic chains for manipulator motion planning: chains built from
//! Denavit–Hartenberg tables (standard and modified) or from URDF, forward
//! kinematics of every link frame in one pass, the geometric Jacobian,
//! numerical (damped least squares) and analytical inverse kinematics, and
//! the JAKA C5 model of the RRT+APF paper.
//!
//! Units everywhere: metres, radians, seconds. Poses are
//! [`nalgebra::Isometry3<f64>`] in the chain base frame.
//!
//! # Example: load the C5 and compute a pose
//! ```
//! use fieldtree_kinematics::jaka_c5;
//!
//! let c5 = jaka_c5::urdf_chain()?;
//! let flange = c5.tip_pose(&[0.3, 1.1, -0.8, 0.4, 1.0, -0.2])?;
//! assert!(flange.translation.vector.norm() < 1.0);
//! # Ok::<(), fieldtree_kinematics::KinematicsError>(())
//! ```
#![warn(missing_docs)]

mod chain;
mod dh;
mod error;
mod geometry;
pub mod jaka_c5;
mod joint;
pub mod numerical;
mod urdf;

pub use chain::{Chain, ChainFrames, Link};
pub use dh::{DhConvention, DhJointKind, DhRow};
pub use error::KinematicsError;
pub use geometry::{CollisionGeometry, CollisionShape};
pub use joint::{Joint, JointKind, JointLimits};
