//! fieldtree: manipulator motion planning, from obstacle worlds to timed
//! trajectories. This facade only re-exports the layered crates, each usable
//! on its own:
//!
//! | module | crate | job |
//! |---|---|---|
//! | [`core`] | `fieldtree-core` | the seams: state space, point and motion validity, clearance, potential field, the planner contract, joint limits |
//! | [`collision`] | `fieldtree-collision` | 2-D and 3-D worlds of convex obstacles: exact validity, clearance, repulsion |
//! | [`sampling`] | `fieldtree-sampling` | seeded samplers and the attractive bias |
//! | [`planners`] | `fieldtree-planners` | RRT, APF, RRT+APF and path metrics |
//! | [`kinematics`] | `fieldtree-kinematics` | DH/URDF chains and the JAKA C5 |
//! | [`timing`] | `fieldtree-timing` | shortening, blending and time parameterisation |
//! | [`scenario`] | `fieldtree-scenario` | scenario files, the planner registry, variants, claims, the run loop |
//!
//! # Example
//! ```
//! use fieldtree::scenario::Scenario;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/env_b.toml");
//! let scenario = Scenario::load(path).unwrap();
//! assert_eq!(scenario.base().planners.len(), 3);
//! assert!(scenario.case(Some("paper_literal")).is_some());
//! ```
#![warn(missing_docs)]

pub use fieldtree_collision as collision;
pub use fieldtree_core as core;
pub use fieldtree_kinematics as kinematics;
pub use fieldtree_planners as planners;
pub use fieldtree_sampling as sampling;
pub use fieldtree_scenario as scenario;
pub use fieldtree_timing as timing;
