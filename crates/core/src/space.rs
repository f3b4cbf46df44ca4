//! State spaces: where a planner's states live, how far apart two are, the
//! straight motion between them and how to draw one uniformly.

use rand::{Rng, RngExt};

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

/// A space of `N`-dimensional states with a metric, straight-line motions and
/// uniform sampling (OMPL's `StateSpace` and `StateSampler` in one).
///
/// The defaults are Euclidean, which is what the paper's 2-D and 3-D
/// workspaces use and what a joint space with unit joint weights uses.
/// A space with wrap-around joints or weighted joints overrides the metric and
/// the interpolation together.
///
/// # Example
/// ```
/// use fieldtree_core::{Bounds, BoxSpace, StateSpace};
/// use rand::SeedableRng;
/// let space = BoxSpace(Bounds::new([0.0, 0.0], [10.0, 5.0]));
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let q = space.sample_uniform(&mut rng);
/// assert!(space.bounds().contains(&q));
/// assert_eq!(space.interpolate(&[0.0, 0.0], &[4.0, 2.0], 0.5), [2.0, 1.0]);
/// assert_eq!(space.distance(&[0.0, 0.0], &[3.0, 4.0]), 5.0);
/// ```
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

    /// A state drawn uniformly from [`bounds`](Self::bounds), one draw from
    /// `rng` per coordinate, lowest coordinate first (so a seed fixes it).
    #[inline]
    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [f64; N] {
        let b = self.bounds();
        std::array::from_fn(|i| b.lower[i] + (b.upper[i] - b.lower[i]) * rng.random::<f64>())
    }
}

/// The Euclidean space of a box, for planners, samplers and tests that need a
/// state space and nothing else.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxSpace<const N: usize>(pub Bounds<N>);

impl<const N: usize> StateSpace<N> for BoxSpace<N> {
    fn bounds(&self) -> &Bounds<N> {
        &self.0
    }
}
