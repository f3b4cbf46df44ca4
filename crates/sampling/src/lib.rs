//! Seeded samplers for sampling-based planners.
//!
//! - [`UniformSampler`]: uniform in a box.
//! - [`GoalBiasedSampler`]: the goal itself with probability `GOAL_SAMPLE_RATE`,
//!   uniform otherwise.
//! - [`AttractiveBias`]: moves a raw sample toward the goal, either by the
//!   paper's inverse-square pull (eqs 3–9) or by Algorithm 3's normalised step
//!   along the sum of the attractive and repulsive forces.
//!
//! Every draw comes from the RNG the caller passes in; nothing here owns or
//! seeds one, so a run is reproduced by reseeding the caller's
//! `rand_chacha::ChaCha8Rng`.
//!
//! # Example
//! ```
//! use fieldtree_core::Bounds;
//! use fieldtree_sampling::{GoalBiasedSampler, Sampler};
//! use rand_chacha::ChaCha8Rng;
//! use rand::SeedableRng;
//!
//! let bounds = Bounds::new([0.0, 0.0], [1000.0, 1000.0]);
//! let sampler = GoalBiasedSampler::new(bounds, [950.0, 950.0], 0.15);
//! let mut a = ChaCha8Rng::seed_from_u64(7);
//! let mut b = ChaCha8Rng::seed_from_u64(7);
//! let q = sampler.sample(&mut a);
//! assert_eq!(q, sampler.sample(&mut b), "same seed, same sample");
//! assert!(bounds.contains(&q));
//! ```
#![warn(missing_docs)]

mod bias;

pub use bias::{AttractiveBias, BiasKind, attractive_force};

use fieldtree_core::Bounds;
use rand::{Rng, RngExt};

/// Draws states for a planner.
pub trait Sampler<const N: usize> {
    /// One sample, drawn from `rng`.
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> [f64; N];
}

/// Uniform samples in a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformSampler<const N: usize> {
    bounds: Bounds<N>,
}

impl<const N: usize> UniformSampler<N> {
    /// Samples uniformly in `bounds`.
    pub fn new(bounds: Bounds<N>) -> Self {
        Self { bounds }
    }
}

impl<const N: usize> Sampler<N> for UniformSampler<N> {
    #[inline]
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> [f64; N] {
        std::array::from_fn(|i| {
            let (lo, hi) = (self.bounds.lower[i], self.bounds.upper[i]);
            lo + (hi - lo) * rng.random::<f64>()
        })
    }
}

/// The goal with probability `goal_rate`, otherwise a uniform sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalBiasedSampler<const N: usize> {
    uniform: UniformSampler<N>,
    goal: [f64; N],
    goal_rate: f64,
}

impl<const N: usize> GoalBiasedSampler<N> {
    /// `goal_rate` is clamped to `[0, 1]`; callers validate it first.
    pub fn new(bounds: Bounds<N>, goal: [f64; N], goal_rate: f64) -> Self {
        Self {
            uniform: UniformSampler::new(bounds),
            goal,
            goal_rate: goal_rate.clamp(0.0, 1.0),
        }
    }

    /// One sample, and whether it is the goal.
    #[inline]
    pub fn sample_tagged<R: Rng + ?Sized>(&self, rng: &mut R) -> ([f64; N], bool) {
        // Always draw the coin first so the stream's layout does not depend on
        // the outcome of earlier draws.
        if rng.random::<f64>() < self.goal_rate {
            (self.goal, true)
        } else {
            (self.uniform.sample(rng), false)
        }
    }
}

impl<const N: usize> Sampler<N> for GoalBiasedSampler<N> {
    #[inline]
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> [f64; N] {
        self.sample_tagged(rng).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn uniform_samples_fill_the_box_evenly() {
        let s = UniformSampler::new(Bounds::new([0.0, 10.0], [1.0, 30.0]));
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let n = 40_000;
        let mut mean = [0.0; 2];
        let mut low_quarter = 0;
        for _ in 0..n {
            let q = s.sample(&mut rng);
            assert!(q[0] >= 0.0 && q[0] <= 1.0 && q[1] >= 10.0 && q[1] <= 30.0);
            mean[0] += q[0] / n as f64;
            mean[1] += q[1] / n as f64;
            low_quarter += usize::from(q[0] < 0.25);
        }
        // Standard errors: 0.29/√n ≈ 0.0014 and 5.8/√n ≈ 0.029.
        assert!((mean[0] - 0.5).abs() < 0.01, "{mean:?}");
        assert!((mean[1] - 20.0).abs() < 0.15, "{mean:?}");
        let frac = low_quarter as f64 / n as f64;
        assert!((frac - 0.25).abs() < 0.01, "{frac}");
    }

    #[test]
    fn goal_is_drawn_at_the_goal_rate() {
        let s = GoalBiasedSampler::new(Bounds::new([0.0, 0.0], [1.0, 1.0]), [0.9, 0.9], 0.15);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let n = 20_000;
        let goals = (0..n).filter(|_| s.sample_tagged(&mut rng).1).count();
        let rate = goals as f64 / n as f64;
        // Standard error √(0.15·0.85/n) ≈ 0.0025.
        assert!((rate - 0.15).abs() < 0.01, "{rate}");
    }

    #[test]
    fn different_seeds_give_different_streams() {
        let s = UniformSampler::new(Bounds::new([0.0; 3], [1.0; 3]));
        let a = s.sample(&mut ChaCha8Rng::seed_from_u64(1));
        let b = s.sample(&mut ChaCha8Rng::seed_from_u64(2));
        assert_ne!(a, b);
    }
}
