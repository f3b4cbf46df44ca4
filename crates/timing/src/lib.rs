//! From a planner's waypoints to a smooth, time-parameterised joint trajectory.
//!
//! The steps, each usable on its own and all on plain nalgebra types (f64, radians,
//! seconds):
//!
//! 1. **Shorten**: [`shortcut`] (randomised, seeded, against a caller's motion check) and
//!    [`remove_collinear`].
//! 2. **Smooth**: [`blend_corners`] replaces corners by circular arcs within a deviation
//!    bound and re-checks the result against the same motion check.
//! 3. **Time**: [`time_optimal`] (reachability analysis along the path), the
//!    [`trapezoidal`] baseline (stop at every waypoint) or the jerk-limited [`s_curve`]
//!    baseline.
//! 4. **Use**: sample the [`Trajectory`] at any time or at the 8 ms control period, export
//!    it with [`to_csv`] / [`to_json`], measure it with [`trajectory_metrics`].
//!
//! ```
//! use fieldtree_timing::*;
//! use nalgebra::DVector;
//!
//! let path = JointPath::from_rows(&[vec![0.0, 0.0], vec![1.0, 0.2], vec![1.2, 1.0]])?;
//! let limits = JointLimits::new(DVector::from_element(2, 1.0), DVector::from_element(2, 3.0))?;
//! let free_space = |_: &DVector<f64>, _: &DVector<f64>| true;
//! let blended = blend_corners(&path, BlendOptions::with_max_deviation(0.05), free_space)?;
//! let trajectory = time_optimal(&blended, &limits, TimeOptimalOptions::default())?;
//! let ticks = trajectory.sample_at_period(DEFAULT_CONTROL_PERIOD)?;
//! assert_eq!(ticks.last().unwrap().1.position, *path.end());
//! # Ok::<(), TimingError>(())
//! ```
#![warn(missing_docs)]

mod blend;
mod bounds;
mod error;
mod export;
mod geometry;
mod limits;
mod metrics;
mod path;
mod s_curve;
mod shorten;
mod time_optimal;
mod trajectory;
mod trapezoidal;

pub use blend::{BlendOptions, blend_corners};
pub use error::TimingError;
pub use export::{to_csv, to_json};
pub use geometry::{GeometricPath, Segment};
pub use limits::JointLimits;
pub use metrics::{ABRUPT_ANGLE, ABRUPT_WINDOW, TrajectoryMetrics, trajectory_metrics};
pub use path::JointPath;
pub use s_curve::s_curve;
pub use shorten::{ShortcutOptions, remove_collinear, shortcut};
pub use time_optimal::{TimeOptimalOptions, time_optimal};
pub use trajectory::{DEFAULT_CONTROL_PERIOD, JointState, Trajectory};
pub use trapezoidal::trapezoidal;
