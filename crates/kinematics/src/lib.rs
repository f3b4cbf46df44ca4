//! Serial kinematic chains for manipulator motion planning: chains built from
//! Denavit–Hartenberg tables (standard and modified) or from URDF, forward
//! kinematics of every link frame in one pass, the geometric Jacobian,
//! numerical (damped least squares) and analytical inverse kinematics, and
//! the JAKA C5 model of the RRT+APF paper.
//!
//! Units everywhere: metres, radians, seconds. Poses are
//! [`nalgebra::Isometry3<f64>`] in the chain base frame.
//!
//! # Example: load the C5, compute a pose, solve IK
//! ```
//! use fieldtree_kinematics::analytical::C5Solver;
//! use fieldtree_kinematics::jaka_c5;
//! use fieldtree_kinematics::numerical::{NumericalIk, NumericalIkOptions};
//! use rand::SeedableRng;
//!
//! // The URDF model, with collision geometry for every link.
//! let c5 = jaka_c5::urdf_chain()?;
//! let q = [0.3, 1.1, -0.8, 0.4, 1.0, -0.2];
//!
//! // Every link frame in one pass, and the flange pose.
//! let mut frames = c5.new_frames();
//! c5.forward_kinematics(&q, &mut frames)?;
//! let flange = *frames.tip();
//!
//! // Closed form: all branches, or the one nearest a configuration.
//! let solver = C5Solver::jaka_c5();
//! for candidate in solver.solve(&flange)?.iter() {
//!     let reached = c5.tip_pose(candidate)?;
//!     assert!((reached.translation.vector - flange.translation.vector).norm() < 1e-9);
//! }
//! let nearest = solver.solve_nearest(&flange, &q)?;
//! assert!(nearest.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
//!
//! // Numerical: damped least squares from a start, seeded restarts.
//! let mut ik = NumericalIk::new(&c5, NumericalIkOptions::default());
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let solution = ik.solve(&c5, &flange, &[0.0, 1.0, -0.5, 0.0, 1.0, 0.0], &mut rng)?;
//! assert!(solution.position_error < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod analytical;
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
pub use fieldtree_core::{JointLimit, JointLimits};
pub use geometry::{CollisionGeometry, CollisionShape};
pub use joint::{Joint, JointKind};
pub use urdf::MAX_URDF_DEPTH;
