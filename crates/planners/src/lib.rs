//! The paper's three planners, generic over dimension.
//!
//! - [`Rrt`]: Algorithm 1.
//! - [`Apf`]: Algorithm 2, gradient descent on eqs 1–2, with local minima and
//!   oscillations reported as typed failures.
//! - [`RrtApf`]: Algorithm 3 with section 2.4's repulsive re-selection.
//!
//! Each implements `fieldtree-core`'s [`Planner`] seam: it takes a
//! [`Problem`] (a world, a start and a goal), an RNG and a [`Budget`], and
//! returns a [`Solution`] or a [`PlanError`]. Each asks of the world only what
//! it uses: RRT a state space with point and motion validity, RRT+APF and APF
//! also a [`PotentialField`](fieldtree_core::PotentialField). States are `[f64; N]`: the same code plans in a 2-D map, a
//! 3-D workspace or a 6-D joint space. [`metrics`] defines the quality
//! measures the paper reports.
//!
//! # Example
//! ```
//! use fieldtree_collision::WorldSpec2;
//! use fieldtree_planners::{metrics, Budget, Planner, Problem, Rrt, RrtParams};
//! use rand::SeedableRng;
//! let world = toml::from_str::<WorldSpec2>(r#"
//!     bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
//!     [[obstacles]]
//!     shape = "rect"
//!     min = [30.0, 30.0]
//!     max = [70.0, 70.0]
//! "#).unwrap().build().unwrap();
//! let rrt = Rrt::new(RrtParams { step: 5.0, goal_sample_rate: 0.1, goal_region: 6.0 }).unwrap();
//! let problem = Problem::new(&world, [5.0, 5.0], [95.0, 95.0]);
//! let run = |seed| {
//!     let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
//!     rrt.solve(&problem, &mut rng, &Budget::iterations(10_000)).unwrap()
//! };
//! let solution = run(42);
//! assert_eq!(solution.path, run(42).path, "a seed fixes the path");
//! assert!(metrics::path_length(&solution.path) >= 90.0 * 2f64.sqrt());
//! assert!(metrics::min_clearance(&solution.path, &world) > 0.0);
//! ```
#![warn(missing_docs)]

mod apf;
mod guidance;
mod informed;
pub mod metrics;
mod nearest;
mod rrt;
mod rrt_apf;
mod rrt_connect;
mod rrt_star;
mod tree_search;

pub use apf::{Apf, ApfParams};
pub use fieldtree_core::{
    Budget, Clock, CostSample, ParamError, PlanError, Planner, Problem, SearchStats, Solution, Tree,
};
pub use guidance::{ApfGuidance, Fallback, Guidance, MoveBound, PassageGuard, Unguided};
pub use informed::ProlateHyperspheroid;
pub use nearest::NearestIndex;
pub use rrt::{Rrt, RrtParams};
pub use rrt_apf::{RrtApf, RrtApfParams};
pub use rrt_connect::{RrtConnect, RrtConnectParams};
pub use rrt_star::{AnytimeSolution, InformedRrtStar, RrtStar, RrtStarParams, Termination};
