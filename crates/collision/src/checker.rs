//! The validity-checker seam between worlds and planners.

use crate::field::{Repulsion, RepulsiveField};
use crate::space::StateSpace;

/// Answers whether states and straight motions are collision-free, and how
/// far from collision they are.
///
/// Implemented by [`crate::World2`] and [`crate::World3`]; a joint-space checker
/// for an arm implements the same trait, so planners never know which it has.
/// States outside [`StateSpace::bounds`] are invalid.
pub trait ValidityChecker<const N: usize>: StateSpace<N> {
    /// Whether `q` is inside the bounds and outside every obstacle.
    /// Obstacles are closed sets: a point on a boundary is in collision.
    fn point_valid(&self, q: &[f64; N]) -> bool;

    /// Whether every point of the straight segment from `a` to `b` is valid.
    /// Exact, not sampled.
    fn segment_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool;

    /// Distance from `q` to the nearest obstacle (0 when inside one), or
    /// `+∞` in a world without obstacles. Bounds are not obstacles.
    fn clearance(&self, q: &[f64; N]) -> f64;

    /// Distance from the segment `[a, b]` to the nearest obstacle (0 when it
    /// touches one).
    fn segment_clearance(&self, a: &[f64; N], b: &[f64; N]) -> f64;

    /// The summed repulsion of `field` on `q`.
    fn repulsion(&self, q: &[f64; N], field: &RepulsiveField) -> Repulsion<N>;
}
