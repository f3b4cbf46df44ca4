//! A manipulator among obstacles: the robot model (a kinematic chain from
//! URDF, the shapes of its links, the link pairs whose contact is checked)
//! and [`JointSpaceChecker`], which answers the seams of `fieldtree-core`
//! in joint space, so the planners of `fieldtree-planners` plan for an arm
//! unchanged.
//!
//! | seam | here |
//! |---|---|
//! | [`StateSpace`](fieldtree_core::StateSpace) | joint space; bounds = joint position limits |
//! | [`PointValidity`](fieldtree_core::PointValidity) | within limits, no link on an obstacle, no checked link pair in contact |
//! | [`MotionValidity`](fieldtree_core::MotionValidity) | certified conservative ([`CERTIFICATE`], proof in docs/arm.md) |
//! | [`Clearance`](fieldtree_core::Clearance) | metres to the nearest obstacle over all links; names via [`JointSpaceChecker::nearest_obstacle`] |
//! | [`PotentialField`](fieldtree_core::PotentialField) | link repulsion mapped through the Jacobian transpose |
//!
//! The JAKA C5 of `robots/` (capsules fitted to JAKA's meshes, allowed
//! pairs from its SRDF) has a fast path ([`CheckPath::Fast`]): its six
//! frames written out for the C5's DH pattern, fused with the capsule
//! kernels, batched in lanes ([`JointSpaceChecker::point_valid_batch`]),
//! and an f32 screen of eight configurations at once with the exact check
//! behind it ([`JointSpaceChecker::point_valid_each`]).
//! Any other URDF robot takes the generic path (chain FK and parry).
//!
//! Units: metres, radians.
//!
//! # Example
//! ```
//! use fieldtree_arm::{Diagnosis, JointSpaceChecker};
//! use fieldtree_collision::WorldSpec3;
//! use fieldtree_core::{Clearance, MotionValidity, PointValidity};
//!
//! // The C5 on a table, a wall in front of it.
//! let world: WorldSpec3 = toml::from_str(r#"
//!     bounds = { min = [-1.5, -1.5, -0.1], max = [1.5, 1.5, 1.5] }
//!     [[obstacles]]
//!     shape = "box"
//!     min = [-1.0, -1.0, -0.05]
//!     max = [1.0, 1.0, -0.002]
//!     label = "table"
//!     [[obstacles]]
//!     shape = "box"
//!     min = [0.5, -0.3, 0.0]
//!     max = [0.6, 0.3, 0.5]
//!     label = "wall"
//! "#)?;
//! let c5 = JointSpaceChecker::jaka_c5(&world)?;
//!
//! let up = [0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0];
//! assert!(c5.point_valid(&up));
//! // The base stands 2 mm above the table top: that is the nearest obstacle,
//! // but clearance is of the links the joints move, which are farther.
//! let nearest = c5.nearest_obstacle(&up).unwrap();
//! assert_eq!((nearest.link.as_str(), nearest.obstacle.as_str()), ("base_link", "table"));
//! assert!(c5.clearance(&up) > 0.01);
//!
//! // Stretched out along +x, the forearm is in the wall.
//! let ahead = [0.0; 6];
//! assert!(!c5.point_valid(&ahead));
//! match c5.diagnose(&ahead) {
//!     Some(Diagnosis::ObstacleContact { obstacle, .. }) => assert_eq!(obstacle, "wall"),
//!     other => panic!("{other:?}"),
//! }
//! // Turning away from the wall about joint 1 is free; swinging down into it is not.
//! let turned = [std::f64::consts::PI, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0];
//! assert!(c5.motion_valid(&up, &turned));
//! assert!(!c5.motion_valid(&up, &ahead));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod c5;
mod checker;
mod error;
mod geometry;
mod model;
mod obstacles;
mod screen;
pub mod srdf;

pub use checker::{
    CERTIFICATE, CheckPath, Distances, JointSpaceChecker, LANES, MAX_PAIRS, MAX_SHAPES,
    NearestContact,
};
pub use error::{ArmError, Diagnosis};
pub use model::{JAKA_C5_SRDF, JAKA_C5_URDF, LinkShape, RobotModel, ShapeKind};
pub use screen::SCREEN_LANES;
