//! Repulsive potential fields around obstacles (paper eqs 2 and 10–15): the
//! optional seam a potential-field planner needs beyond validity.

use serde::{Deserialize, Serialize};

/// Which point of an obstacle its repulsion is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RepulsionSource {
    /// The paper's section 2.4 (eqs 10–15): the obstacle acts on points closer
    /// to its centre than its circumradius `a` (the vertex-to-centre
    /// distance), with magnitude `γ = k / d²`, `d` the distance to the centre.
    ///
    /// The paper's eq 12 writes the direction as `(centre − q)/d`, which pulls
    /// the node *toward* the obstacle; its text says the node is pushed away,
    /// so fieldtree uses `(q − centre)/d`. See docs/decisions.md.
    Centre,
    /// The negative gradient of eq 2 measured from the nearest boundary point:
    /// magnitude `k (1/ρ − 1/ρ₀) / ρ²` for surface distance `ρ < ρ₀`
    /// (the influence distance), directed from the boundary to the point.
    /// Unlike [`Centre`](Self::Centre) it sees the flank of a long or irregular
    /// obstacle as strongly as its corners.
    Surface,
}

/// A repulsive field: where it is measured from, its gain and its reach.
///
/// Gains are defined in *field units* (the paper's units), distances in world
/// units; `unit` converts between them (world length per field unit). This is
/// what lets Table 1's `K_REP = 1.5`, `INFLUENCE_DIST = 1.2` drive a
/// 1000 px map with `unit = 100 px`: the formulas are evaluated in field units
/// and their results handed back in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RepulsiveField {
    /// Measured from the centre (paper) or the surface.
    pub source: RepulsionSource,
    /// The repulsive gain `k` (`K_REP`), in field units.
    pub gain: f64,
    /// The influence distance `ρ₀` (`INFLUENCE_DIST`), in world units;
    /// used by [`RepulsionSource::Surface`] only.
    pub influence: f64,
    /// World length of one field unit (for example 100 px).
    pub unit: f64,
}

impl RepulsiveField {
    /// The field's magnitude, in world units, at distance `d` (world units)
    /// from its source. Zero beyond the field's reach for the surface source;
    /// the centre source's reach is per obstacle and is applied by the caller.
    #[inline]
    pub fn magnitude_at(&self, d: f64) -> f64 {
        let d_f = d / self.unit;
        let magnitude_f = match self.source {
            RepulsionSource::Centre => self.gain / (d_f * d_f),
            RepulsionSource::Surface => {
                let d0_f = self.influence / self.unit;
                if d >= self.influence {
                    0.0
                } else {
                    self.gain * (1.0 / d_f - 1.0 / d0_f) / (d_f * d_f)
                }
            }
        };
        magnitude_f * self.unit
    }
}

/// The summed repulsion on one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Repulsion<const N: usize> {
    /// The resultant force, as a displacement in world units. Zero when no
    /// obstacle acts. A point inside an obstacle gets a finite force of
    /// [`inside_magnitude`](Self::inside_magnitude) toward the nearest boundary.
    pub force: [f64; N],
    /// The smallest source distance among the acting obstacles (centre
    /// distance or surface distance, per the field's source), or `+∞` when
    /// none acts. `γ > γ'` of section 2.4 is `closest < d'` in this form.
    pub closest: f64,
    /// How many obstacles contributed.
    pub acting: usize,
}

impl<const N: usize> Repulsion<N> {
    /// No obstacle acts.
    pub const NONE: Self = Self {
        force: [0.0; N],
        closest: f64::INFINITY,
        acting: 0,
    };

    /// The magnitude used for a point inside an obstacle, where eq 2 is
    /// infinite: the field's value at 1 % of its influence distance, which is
    /// far larger than anywhere outside yet finite, so a sum stays usable.
    pub fn inside_magnitude(field: &RepulsiveField) -> f64 {
        field.magnitude_at(0.01 * field.influence)
    }
}

/// A world that can say how its obstacles repel a state. Optional: plain
/// sampling planners never ask for it, RRT+APF and APF do.
pub trait PotentialField<const N: usize> {
    /// The summed repulsion of `field` on `q`.
    fn repulsion(&self, q: &[f64; N], field: &RepulsiveField) -> Repulsion<N>;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface() -> RepulsiveField {
        RepulsiveField {
            source: RepulsionSource::Surface,
            gain: 1.5,
            influence: 120.0,
            unit: 100.0,
        }
    }

    #[test]
    fn surface_field_vanishes_at_influence_distance_and_grows_inside_it() {
        let f = surface();
        assert_eq!(f.magnitude_at(120.0), 0.0);
        assert_eq!(f.magnitude_at(500.0), 0.0);
        let near = f.magnitude_at(10.0);
        let far = f.magnitude_at(100.0);
        assert!(near > far && far > 0.0, "{near} {far}");
        // eq 2's gradient in field units at ρ = 0.5: 1.5 (2 − 1/1.2) / 0.25 = 7.0
        let expected = 1.5 * (1.0 / 0.5 - 1.0 / 1.2) / 0.25 * 100.0;
        assert!((f.magnitude_at(50.0) - expected).abs() < 1e-9);
    }

    #[test]
    fn centre_field_is_inverse_square_in_field_units() {
        let f = RepulsiveField {
            source: RepulsionSource::Centre,
            ..surface()
        };
        // γ = k / d² with d = 2 field units → 0.375 field units = 37.5 px
        assert!((f.magnitude_at(200.0) - 37.5).abs() < 1e-12);
    }
}
