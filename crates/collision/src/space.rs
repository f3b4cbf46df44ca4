//! State spaces: where a planner's states live and how far apart they are.

use crate::vector;

/// An axis-aligned box `[lower, upper]` in `N` dimensions: a workspace's extent
/// or a manipulator's joint limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds<const N: usize> {
    /// Lower corner (inclusive).
    pub lower: [f64; N],
    /// Upper corner (inclusive).
    pub upper: [f64; N],
}

impl<const N: usize> Bounds<N> {
    /// Bounds from two corners. Callers validate finiteness and order
    /// (see [`crate::WorldSpec2`]); this constructor does not.
    pub const fn new(lower: [f64; N], upper: [f64; N]) -> Self {
        Self { lower, upper }
    }

    /// Whether `q` lies inside the closed box.
    #[inline]
    pub fn contains(&self, q: &[f64; N]) -> bool {
        (0..N).all(|i| q[i] >= self.lower[i] && q[i] <= self.upper[i])
    }

    /// The box's side lengths.
    pub fn extent(&self) -> [f64; N] {
        vector::sub(&self.upper, &self.lower)
    }

    /// The box's volume (area in 2-D).
    pub fn volume(&self) -> f64 {
        self.extent().iter().product()
    }

    /// `q` moved to the nearest point of the box.
    #[inline]
    pub fn clamp(&self, q: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| q[i].clamp(self.lower[i], self.upper[i]))
    }
}

/// A space of `N`-dimensional states with a metric and straight-line motions.
///
/// The defaults are Euclidean, which is what the paper's 2-D and 3-D
/// workspaces use and what a joint space with unit joint weights uses.
/// A space with wrap-around joints or weighted joints overrides both methods.
pub trait StateSpace<const N: usize> {
    /// The extent states are sampled from.
    fn bounds(&self) -> &Bounds<N>;

    /// Distance between two states.
    #[inline]
    fn distance(&self, a: &[f64; N], b: &[f64; N]) -> f64 {
        vector::distance(a, b)
    }

    /// The state a fraction `t ∈ [0, 1]` of the way from `a` to `b`.
    #[inline]
    fn interpolate(&self, a: &[f64; N], b: &[f64; N], t: f64) -> [f64; N] {
        vector::lerp(a, b, t)
    }
}
