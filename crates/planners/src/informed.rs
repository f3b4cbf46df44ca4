//! Uniform samples in a prolate hyperspheroid: the informed set of Informed
//! RRT* (Gammell, Srinivasa & Barfoot 2014), the states through which a path
//! shorter than the current best could pass.

use fieldtree_core::vector;
use rand::{Rng, RngExt};

/// Volume of the unit ball in `n` dimensions, `ζ_n = π^{n/2} / Γ(n/2 + 1)`,
/// by the recurrence `ζ_n = ζ_{n−2} · 2π / n`.
pub(crate) fn unit_ball_volume(n: usize) -> f64 {
    let (mut v, mut k) = if n.is_multiple_of(2) {
        (1.0, 0)
    } else {
        (2.0, 1)
    };
    while k < n {
        k += 2;
        v *= 2.0 * std::f64::consts::PI / k as f64;
    }
    v
}

/// The set `{x : |x − f₁| + |x − f₂| ≤ c}` of an `N`-dimensional Euclidean
/// space: a prolate hyperspheroid with foci `f₁`, `f₂` (start and goal),
/// transverse diameter `c` (the best cost) and conjugate diameters
/// `√(c² − c_min²)`, `c_min = |f₂ − f₁|`.
///
/// [`sample`](Self::sample) draws uniformly from it (Gammell et al. 2014,
/// eq. 8–11): a uniform point of the unit ball, scaled by the radii, rotated
/// so the first axis runs from `f₁` to `f₂`, and moved to the centre.
///
/// # Example
/// ```
/// use fieldtree_planners::ProlateHyperspheroid;
/// use rand::SeedableRng;
/// let e = ProlateHyperspheroid::new([0.0, 0.0, 0.0], [3.0, 4.0, 0.0], 6.0).unwrap();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// for _ in 0..100 {
///     assert!(e.contains(&e.sample(&mut rng)));
/// }
/// assert!(ProlateHyperspheroid::new([0.0, 0.0], [3.0, 4.0], 4.0).is_none(), "c < c_min");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProlateHyperspheroid<const N: usize> {
    foci: [[f64; N]; 2],
    centre: [f64; N],
    /// Unit vector from `f₁` to `f₂` (`e₁` when the foci coincide).
    axis: [f64; N],
    transverse: f64,
    radii: [f64; 2],
    /// `e₁ − axis`, the Householder vector of the rotation (`None`: identity).
    householder: Option<[f64; N]>,
}

impl<const N: usize> ProlateHyperspheroid<N> {
    /// The spheroid of foci `f1`, `f2` and transverse diameter `c`; `None`
    /// when `N` is 0, an input is not finite, or `c` is below `|f₂ − f₁|`.
    pub fn new(f1: [f64; N], f2: [f64; N], c: f64) -> Option<Self> {
        let c_min = vector::distance(&f1, &f2);
        if N == 0 || !c_min.is_finite() || !c.is_finite() || c < c_min {
            return None;
        }
        let mut axis = [0.0; N];
        axis[0] = 1.0;
        if c_min > 0.0 {
            axis = vector::scale(&vector::sub(&f2, &f1), 1.0 / c_min);
        }
        let mut v = axis;
        for x in &mut v {
            *x = -*x;
        }
        v[0] += 1.0;
        let householder = (vector::dot(&v, &v) > 1e-24).then_some(v);
        Some(Self {
            foci: [f1, f2],
            centre: vector::lerp(&f1, &f2, 0.5),
            axis,
            transverse: c,
            radii: [c / 2.0, (c * c - c_min * c_min).max(0.0).sqrt() / 2.0],
            householder,
        })
    }

    /// The transverse diameter (the cost it was built for).
    pub fn transverse_diameter(&self) -> f64 {
        self.transverse
    }

    /// Its volume, `ζ_N · (c/2) · r^{N−1}` with `r` the conjugate radius.
    pub fn volume(&self) -> f64 {
        unit_ball_volume(N) * self.radii[0] * self.radii[1].powi(N as i32 - 1)
    }

    /// Whether `q` lies in the closed spheroid (with a 1e-9 relative slack
    /// for rounding).
    pub fn contains(&self, q: &[f64; N]) -> bool {
        vector::distance(q, &self.foci[0]) + vector::distance(q, &self.foci[1])
            <= self.transverse * (1.0 + 1e-9)
    }

    /// The unit vector of the transverse axis, from the first focus to the
    /// second.
    pub fn axis(&self) -> &[f64; N] {
        &self.axis
    }

    /// The centre, halfway between the foci.
    pub fn centre(&self) -> &[f64; N] {
        &self.centre
    }

    /// A uniform sample of the spheroid, every draw from `rng`.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> [f64; N] {
        let mut x = unit_ball(rng);
        x[0] *= self.radii[0];
        for xi in x.iter_mut().skip(1) {
            *xi *= self.radii[1];
        }
        vector::add(&self.centre, &self.rotate(x))
    }

    /// The rotation taking `e₁` to the axis: a Householder reflection after
    /// a reflection of the second coordinate, so the determinant is +1. Any
    /// orthogonal map sending `e₁` to the axis gives the same distribution,
    /// the scaled ball being symmetric about its first axis.
    #[inline]
    fn rotate(&self, mut x: [f64; N]) -> [f64; N] {
        let Some(v) = &self.householder else {
            return x;
        };
        if N >= 2 {
            x[1] = -x[1];
        }
        let k = 2.0 * vector::dot(v, &x) / vector::dot(v, v);
        vector::add_scaled(&x, v, -k)
    }
}

/// A uniform point of the closed unit `N`-ball: a direction from `N`
/// standard normal draws (Box–Muller, two uniforms per pair) and a radius
/// `u^{1/N}`. Redraws the direction in the (probability-zero) case of a
/// zero vector.
pub(crate) fn unit_ball<const N: usize, R: Rng + ?Sized>(rng: &mut R) -> [f64; N] {
    loop {
        let mut x = [0.0; N];
        let mut i = 0;
        while i < N {
            // 1 − U ∈ (0, 1], so the logarithm is finite.
            let u1 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random();
            let r = (-2.0 * u1.ln()).sqrt();
            let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
            x[i] = r * c;
            if i + 1 < N {
                x[i + 1] = r * s;
            }
            i += 2;
        }
        let norm = vector::norm(&x);
        if norm > 0.0 && norm.is_finite() {
            let radius = rng.random::<f64>().powf(1.0 / N as f64);
            return vector::scale(&x, radius / norm);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn unit_ball_volumes() {
        let pi = std::f64::consts::PI;
        assert_eq!(unit_ball_volume(1), 2.0);
        assert!((unit_ball_volume(2) - pi).abs() < 1e-12);
        assert!((unit_ball_volume(3) - 4.0 / 3.0 * pi).abs() < 1e-12);
        assert!((unit_ball_volume(6) - pi.powi(3) / 6.0).abs() < 1e-12);
    }

    /// Containment, and uniformity checked in the spheroid's own frame: the
    /// sample mapped back to the unit ball must have `P(|y| ≤ s) = s^N` and
    /// `E[y_i] = 0`, `E[y_i²] = 1/(N+2)` on every axis, and in the world
    /// frame the variance along the start–goal axis must be
    /// `(c/2)²/(N+2)`: a wrong rotation fails the last, a non-uniform radius
    /// or direction the first two. Tolerances are 5 standard errors.
    fn check_uniform<const N: usize>(f1: [f64; N], f2: [f64; N], c: f64, seed: u64) {
        let e = ProlateHyperspheroid::new(f1, f2, c).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = 40_000;
        let (a, b) = (e.radii[0], e.radii[1]);
        let mut inner = [0usize; 3];
        let mut mean = [0.0; N];
        let mut second = [0.0; N];
        let mut axial = 0.0;
        for _ in 0..n {
            let q = e.sample(&mut rng);
            assert!(e.contains(&q), "{q:?} outside");
            let d = vector::sub(&q, &e.centre);
            let along = vector::dot(&d, &e.axis);
            axial += along * along;
            // Back to the unit ball: undo the rotation (its inverse is
            // itself without the coordinate flip order: apply H then flip).
            let mut y = d;
            if let Some(v) = &e.householder {
                let k = 2.0 * vector::dot(v, &y) / vector::dot(v, v);
                y = vector::add_scaled(&y, v, -k);
                if N >= 2 {
                    y[1] = -y[1];
                }
            }
            y[0] /= a;
            for yi in y.iter_mut().skip(1) {
                *yi /= b;
            }
            let r = vector::norm(&y);
            assert!(r <= 1.0 + 1e-9);
            for (k, s) in [0.5f64, 0.8, 0.95].iter().enumerate() {
                if r <= *s {
                    inner[k] += 1;
                }
            }
            for i in 0..N {
                mean[i] += y[i];
                second[i] += y[i] * y[i];
            }
        }
        let nf = n as f64;
        for (k, s) in [0.5f64, 0.8, 0.95].iter().enumerate() {
            let p = s.powi(N as i32);
            let got = inner[k] as f64 / nf;
            let tol = 5.0 * (p * (1.0 - p) / nf).sqrt();
            assert!((got - p).abs() < tol, "P(|y|<={s}) = {got}, want {p}");
        }
        let var = 1.0 / (N as f64 + 2.0);
        for i in 0..N {
            let m = mean[i] / nf;
            assert!(m.abs() < 5.0 * (var / nf).sqrt(), "axis {i} mean {m}");
            let v = second[i] / nf;
            assert!(
                (v - var).abs() < 0.03 * var + 5.0 * (2.0 * var * var / nf).sqrt(),
                "axis {i} variance {v}"
            );
        }
        let want = a * a * var;
        let got = axial / nf;
        assert!(
            (got - want).abs() < 0.03 * want,
            "axial variance {got}, want {want}"
        );
    }

    #[test]
    fn samples_are_uniform_in_the_spheroid() {
        check_uniform([50.0, 50.0], [950.0, 950.0], 1400.0, 1);
        check_uniform([10.0, 20.0], [-30.0, 5.0], 60.0, 2);
        check_uniform([0.1, 0.0, 0.3], [0.8, -0.2, 0.3], 1.0, 3);
        check_uniform([0.0; 6], [1.0, -1.0, 0.5, 0.0, 2.0, 1.0], 3.5, 4);
        // Foci on e₁ (identity rotation) and coincident foci (a ball).
        check_uniform([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], 3.0, 5);
        check_uniform([1.0, 1.0], [1.0, 1.0], 2.0, 6);
    }

    #[test]
    fn the_rotation_is_proper_and_maps_e1_to_the_axis() {
        let e = ProlateHyperspheroid::new([0.0, 0.0, 0.0], [1.0, 2.0, -2.0], 5.0).unwrap();
        let r = |x: [f64; 3]| e.rotate(x);
        let cols = [r([1.0, 0.0, 0.0]), r([0.0, 1.0, 0.0]), r([0.0, 0.0, 1.0])];
        for (i, x) in cols[0].iter().enumerate() {
            assert!((x - e.axis[i]).abs() < 1e-12);
        }
        let det = cols[0][0] * (cols[1][1] * cols[2][2] - cols[1][2] * cols[2][1])
            - cols[1][0] * (cols[0][1] * cols[2][2] - cols[0][2] * cols[2][1])
            + cols[2][0] * (cols[0][1] * cols[1][2] - cols[0][2] * cols[1][1]);
        assert!((det - 1.0).abs() < 1e-12, "det {det}");
    }
}
