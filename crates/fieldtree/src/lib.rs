//! fieldtree: manipulator motion planning, from obstacle worlds to planners.
//!
//! This facade re-exports the layered crates, each usable on its own:
//!
//! | module | crate | job |
//! |---|---|---|
//! | [`collision`] | `fieldtree-collision` | worlds, exact validity, clearance, repulsion |
//! | [`sampling`] | `fieldtree-sampling` | seeded samplers and the attractive bias |
//! | [`planners`] | `fieldtree-planners` | RRT, APF, RRT+APF and path metrics |
//! | [`kinematics`] | `fieldtree-kinematics` | DH/URDF chains and the JAKA C5 |
//! | [`timing`] | `fieldtree-timing` | time parameterisation of joint paths |
//!
//! and adds [`Scenario`]: a TOML file in `configs/` that names a world, a
//! problem, the paper's parameters and the planners to compare.
//!
//! # Example
//! ```
//! use fieldtree::{Algorithm, Scenario};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/env_a.toml");
//! let scenario = Scenario::load(path).unwrap();
//! let run = scenario.run(Algorithm::RrtApf, 7);
//! let solution = run.outcome.unwrap();
//! assert_eq!(solution.path.first(), Some(&[50.0, 50.0]));
//! assert_eq!(solution.path.last(), Some(&[950.0, 950.0]));
//! ```
#![warn(missing_docs)]

pub use fieldtree_collision as collision;
pub use fieldtree_kinematics as kinematics;
pub use fieldtree_planners as planners;
pub use fieldtree_sampling as sampling;
pub use fieldtree_timing as timing;

pub mod scenario;

pub use scenario::{
    Algorithm, Claim, Metric, PaperRow, PaperSpec, PathMetrics, RunRecord, Scenario, ScenarioError,
    ScenarioFile,
};
