//! The attractive bias of RRT+APF: a raw sample pulled toward the goal.

use fieldtree_core::{PotentialField, RepulsiveField, StateSpace, vector};
use serde::{Deserialize, Serialize};

/// How a sample is moved toward the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BiasKind {
    /// Section 2.3, eqs 3–9: `q = q_rand + F_g` with `|F_g| = k_g / d²`
    /// (`d` the sample's distance to the goal, in field units), pointing at
    /// the goal. The pull is capped at `d` so a sample near the goal lands
    /// on it instead of being flung past it.
    InverseSquare,
    /// Algorithm 3, line 13: `q_bias = q_rand + step · normalize(F_att + F_rep)`,
    /// with `F_att = k_att (q_goal − q)` (the negative gradient of eq 1) and
    /// `F_rep` the repulsive field at the sample.
    NormalizedStep,
}

/// The negative gradient of eq 1, `k_att (goal − q)`, in world units.
///
/// Eq 1's force is linear in distance, so it reads the same in field and
/// world units once multiplied back by the unit; only its ratio to the
/// repulsive force depends on the unit, and that force is converted by
/// [`RepulsiveField`].
#[inline]
pub fn attractive_force<const N: usize>(q: &[f64; N], goal: &[f64; N], k_att: f64) -> [f64; N] {
    vector::scale(&vector::sub(goal, q), k_att)
}

/// Moves raw samples toward the goal (and, for
/// [`BiasKind::NormalizedStep`], away from nearby obstacles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttractiveBias<const N: usize> {
    /// Which formula.
    pub kind: BiasKind,
    /// The goal the samples are pulled toward.
    pub goal: [f64; N],
    /// `k_g` (eq 3) or `k_att` (eq 1), in field units.
    pub gain: f64,
    /// Length of Algorithm 3's biasing step, in world units.
    pub step: f64,
    /// World length of one field unit.
    pub unit: f64,
    /// The repulsive field added by [`BiasKind::NormalizedStep`]; `None`
    /// uses the attractive force alone.
    pub repulsion: Option<RepulsiveField>,
}

impl<const N: usize> AttractiveBias<N> {
    /// The biased sample for a raw one, kept inside `bounds`.
    ///
    /// # Example
    /// ```
    /// use fieldtree_collision::{Bounds, WorldSpec2};
    /// use fieldtree_sampling::{AttractiveBias, BiasKind};
    /// let world = WorldSpec2 {
    ///     bounds: fieldtree_collision::BoundsSpec2 { min: [0.0, 0.0], max: [1000.0, 1000.0] },
    ///     obstacles: vec![],
    /// }.build().unwrap();
    /// let bias = AttractiveBias {
    ///     kind: BiasKind::NormalizedStep, goal: [950.0, 950.0], gain: 2.0,
    ///     step: 50.0, unit: 100.0, repulsion: None,
    /// };
    /// let q = bias.apply(&[350.0, 950.0], &world);
    /// assert!((q[0] - 400.0).abs() < 1e-9 && (q[1] - 950.0).abs() < 1e-9);
    /// ```
    pub fn apply<W>(&self, q_rand: &[f64; N], checker: &W) -> [f64; N]
    where
        W: StateSpace<N> + PotentialField<N> + ?Sized,
    {
        let moved = match self.kind {
            BiasKind::InverseSquare => self.inverse_square(q_rand),
            BiasKind::NormalizedStep => {
                let mut force = attractive_force(q_rand, &self.goal, self.gain);
                if let Some(field) = &self.repulsion {
                    force = vector::add(&force, &checker.repulsion(q_rand, field).force);
                }
                let len = vector::norm(&force);
                if len > 0.0 && len.is_finite() {
                    vector::add_scaled(q_rand, &force, self.step / len)
                } else {
                    *q_rand
                }
            }
        };
        checker.bounds().clamp(&moved)
    }

    fn inverse_square(&self, q_rand: &[f64; N]) -> [f64; N] {
        let to_goal = vector::sub(&self.goal, q_rand);
        let d = vector::norm(&to_goal);
        if d == 0.0 {
            return *q_rand;
        }
        let d_field = d / self.unit;
        let pull = (self.gain / (d_field * d_field) * self.unit).min(d);
        vector::add_scaled(q_rand, &to_goal, pull / d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fieldtree_collision::{BoundsSpec2, RepulsionSource, WorldSpec2};

    fn open_world() -> fieldtree_collision::World2 {
        WorldSpec2 {
            bounds: BoundsSpec2 {
                min: [0.0, 0.0],
                max: [1000.0, 1000.0],
            },
            obstacles: vec![],
        }
        .build()
        .unwrap()
    }

    #[test]
    fn inverse_square_pull_follows_eq_3() {
        let bias = AttractiveBias {
            kind: BiasKind::InverseSquare,
            goal: [950.0, 950.0],
            gain: 2.0,
            step: 50.0,
            unit: 100.0,
            repulsion: None,
        };
        // d = 300 px = 3 units → F_g = 2/9 units = 22.2 px toward the goal.
        let q = bias.apply(&[650.0, 950.0], &open_world());
        assert!((q[0] - (650.0 + 200.0 / 9.0)).abs() < 1e-9, "{q:?}");
        // Right next to the goal the pull is capped at the distance: no overshoot.
        let q = bias.apply(&[949.0, 950.0], &open_world());
        assert_eq!(q, [950.0, 950.0]);
    }

    #[test]
    fn normalized_step_adds_the_repulsion_of_a_near_obstacle() {
        let world = WorldSpec2 {
            bounds: BoundsSpec2 {
                min: [0.0, 0.0],
                max: [1000.0, 1000.0],
            },
            obstacles: vec![fieldtree_collision::ObstacleSpec2::Rect {
                min: [400.0, 0.0],
                max: [500.0, 480.0],
                label: None,
            }],
        }
        .build()
        .unwrap();
        let field = RepulsiveField {
            source: RepulsionSource::Surface,
            gain: 1.5,
            influence: 120.0,
            unit: 100.0,
        };
        let bias = AttractiveBias {
            kind: BiasKind::NormalizedStep,
            goal: [950.0, 200.0],
            gain: 2.0,
            step: 50.0,
            unit: 100.0,
            repulsion: Some(field),
        };
        let raw = [380.0, 200.0];
        let plain = AttractiveBias {
            repulsion: None,
            ..bias
        }
        .apply(&raw, &world);
        let pushed = bias.apply(&raw, &world);
        assert!(
            (plain[0] - 430.0).abs() < 1e-9,
            "pure attraction steps straight at the goal"
        );
        assert!(
            pushed[0] < plain[0],
            "repulsion from the wall on the right holds the sample back"
        );
        let moved = vector::distance(&raw, &pushed);
        assert!(
            (moved - 50.0).abs() < 1e-9,
            "the step length is kept: {moved}"
        );
    }
}
