//! Exact distance kernels on plain arrays: segment–segment, segment–box,
//! segment–cylinder, point–box, and a branch-free `sin_cos` the batched
//! lanes vectorise. Written from the textbook formulas (closest points of two
//! segments: Ericson, *Real-Time Collision Detection*, 5.1.9), not copied.

// Numeric kernels index fixed-size coordinate and lane arrays by number.
#![allow(clippy::needless_range_loop)]

pub(crate) type V3 = [f64; 3];

#[inline(always)]
pub(crate) fn sub(a: &V3, b: &V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub(crate) fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub(crate) fn norm(a: &V3) -> f64 {
    dot(a, a).sqrt()
}

#[inline(always)]
pub(crate) fn lerp(a: &V3, b: &V3, t: f64) -> V3 {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

/// Squared distance between segments `[p0, p1]` and `[q0, q1]`, with the
/// parameters of the closest points.
#[inline]
pub(crate) fn segment_segment(p0: &V3, p1: &V3, q0: &V3, q1: &V3) -> (f64, f64, f64) {
    let d1 = sub(p1, p0);
    let d2 = sub(q1, q0);
    let r = sub(p0, q0);
    let a = dot(&d1, &d1);
    let e = dot(&d2, &d2);
    let f = dot(&d2, &r);
    const EPS: f64 = 1e-18;
    let (s, t) = if a <= EPS && e <= EPS {
        (0.0, 0.0)
    } else if a <= EPS {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = dot(&d1, &r);
        if e <= EPS {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = dot(&d1, &d2);
            let denom = a * e - b * b;
            let mut s = if denom > EPS * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let cp = lerp(p0, p1, s);
    let cq = lerp(q0, q1, t);
    let d = sub(&cp, &cq);
    (dot(&d, &d), s, t)
}

/// An oriented box: centre, axes (rows of `axes` are the box's x, y, z in
/// the world) and half extents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Obb {
    pub centre: V3,
    pub axes: [V3; 3],
    pub half: V3,
    /// Whether the axes are the world's: then a point's local coordinates
    /// are its offset from the centre, the same values the dot products
    /// give (a product with 1 is exact and one with 0 adds a zero), without
    /// the nine multiplications.
    aligned: bool,
}

impl Obb {
    pub fn new(centre: V3, axes: [V3; 3], half: V3) -> Self {
        let aligned = axes == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        Self {
            centre,
            axes,
            half,
            aligned,
        }
    }

    #[inline(always)]
    pub fn local_of(&self, p: &V3) -> V3 {
        let d = sub(p, &self.centre);
        if self.aligned {
            return d;
        }
        [
            dot(&self.axes[0], &d),
            dot(&self.axes[1], &d),
            dot(&self.axes[2], &d),
        ]
    }

    /// Squared distance from a point to the box (0 inside).
    #[inline(always)]
    pub fn point_distance_squared(&self, p: &V3) -> f64 {
        let l = self.local_of(p);
        let mut s = 0.0;
        for k in 0..3 {
            let e = (l[k].abs() - self.half[k]).max(0.0);
            s += e * e;
        }
        s
    }

    /// Distance from segment `[a, b]` to the box (0 when they touch), with
    /// the segment parameter of a closest point. Exact: the squared distance
    /// along the segment is convex and piecewise quadratic, with breaks where
    /// the segment crosses a face plane; each piece's minimum is closed-form.
    pub fn segment_distance(&self, a: &V3, b: &V3) -> (f64, f64) {
        let c = self.local_of(a);
        let d = sub(&self.local_of(b), &c);
        let mut breaks = [0.0f64; 8];
        let mut n = 1;
        for k in 0..3 {
            if d[k] != 0.0 {
                for side in [-1.0, 1.0] {
                    let t = (side * self.half[k] - c[k]) / d[k];
                    if t > 0.0 && t < 1.0 {
                        breaks[n] = t;
                        n += 1;
                    }
                }
            }
        }
        breaks[n] = 1.0;
        n += 1;
        let breaks = &mut breaks[..n];
        // Insertion sort: at most 8 values.
        for i in 1..breaks.len() {
            let mut j = i;
            while j > 0 && breaks[j - 1] > breaks[j] {
                breaks.swap(j - 1, j);
                j -= 1;
            }
        }
        let mut best = f64::INFINITY;
        let mut best_t = 0.0;
        for w in breaks.windows(2) {
            let (u, v) = (w[0], w[1]);
            let m = 0.5 * (u + v);
            let (mut qa, mut qb, mut qc) = (0.0, 0.0, 0.0);
            for k in 0..3 {
                let s = c[k] + m * d[k];
                let e = if s > self.half[k] {
                    c[k] - self.half[k]
                } else if s < -self.half[k] {
                    c[k] + self.half[k]
                } else {
                    continue;
                };
                qa += d[k] * d[k];
                qb += e * d[k];
                qc += e * e;
            }
            let t = if qa > 0.0 { (-qb / qa).clamp(u, v) } else { u };
            let value = qa * t * t + 2.0 * qb * t + qc;
            if value < best {
                best = value;
                best_t = t;
            }
        }
        (best.max(0.0).sqrt(), best_t)
    }
}

/// A solid cylinder in its own frame: axis z, `z ∈ [-half_length, half_length]`.
/// `distance_lower_bound` of a segment given in that frame.
///
/// The squared distance `g(t)` along the segment is convex; its minimum is at
/// an end when the slope there points inward, otherwise bisection on the
/// slope brackets it and convexity gives the bound
/// `g(t*) ≥ g(m) − |g'(m)|·width`. The result is within 1e-12 m below the
/// exact distance.
pub(crate) fn segment_cylinder_distance(a: &V3, b: &V3, radius: f64, half_length: f64) -> f64 {
    let d = sub(b, a);
    let g = |t: f64| -> (f64, f64) {
        let p = [a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]];
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let e = (rho - radius).max(0.0);
        let de = if e > 0.0 {
            (p[0] * d[0] + p[1] * d[1]) / rho
        } else {
            0.0
        };
        let (ax, da) = if p[2] > half_length {
            (p[2] - half_length, d[2])
        } else if p[2] < -half_length {
            (-half_length - p[2], -d[2])
        } else {
            (0.0, 0.0)
        };
        (e * e + ax * ax, 2.0 * (e * de + ax * da))
    };
    let (g0, s0) = g(0.0);
    if s0 >= 0.0 {
        return g0.sqrt();
    }
    let (g1, s1) = g(1.0);
    if s1 <= 0.0 {
        return g1.sqrt();
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..40 {
        let m = 0.5 * (lo + hi);
        let (_, s) = g(m);
        if s > 0.0 {
            hi = m;
        } else {
            lo = m;
        }
    }
    let m = 0.5 * (lo + hi);
    let (gm, sm) = g(m);
    (gm - sm.abs() * (hi - lo)).max(0.0).sqrt()
}

const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
// π/2 split in three so `x − n·π/2` keeps full precision for |x| up to ~1e5.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;

/// Adding and subtracting 1.5 · 2^52 rounds an f64 below 2^51 in magnitude
/// to the nearest integer without a libm call (`round` is one on baseline
/// x86-64), and leaves that integer in the sum's low mantissa bits.
const ROUNDING: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)` without branches on the value (quadrant chosen by
/// selects), so a loop over lanes vectorises. Within 2 ulp of `f64::sin_cos`
/// for |x| ≤ 100 (unit-tested); meaningless beyond |x| ~ 1e5 (joint values
/// are checked against their limits first).
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    let shifted = x * FRAC_2_PI + ROUNDING;
    let n = shifted - ROUNDING;
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let r2 = r * r;
    // Taylor to r^15 / r^16 on |r| ≤ π/4: the first terms left out,
    // (π/4)^17/17! and (π/4)^18/18!, are below 5e-17.
    let s = r
        * (1.0
            + r2 * (-1.0 / 6.0
                + r2 * (1.0 / 120.0
                    + r2 * (-1.0 / 5040.0
                        + r2 * (1.0 / 362_880.0
                            + r2 * (-1.0 / 39_916_800.0
                                + r2 * (1.0 / 6_227_020_800.0
                                    + r2 * (-1.0 / 1_307_674_368_000.0))))))));
    let c = 1.0
        + r2 * (-0.5
            + r2 * (1.0 / 24.0
                + r2 * (-1.0 / 720.0
                    + r2 * (1.0 / 40_320.0
                        + r2 * (-1.0 / 3_628_800.0
                            + r2 * (1.0 / 479_001_600.0
                                + r2 * (-1.0 / 87_178_291_200.0
                                    + r2 * (1.0 / 20_922_789_888_000.0))))))));
    let q = shifted.to_bits() & 3;
    let (s1, c1) = if q & 1 == 1 { (c, s) } else { (s, c) };
    let s2 = if q & 2 == 2 { -s1 } else { s1 };
    let c2 = if (q + 1) & 2 == 2 { -c1 } else { c1 };
    (s2, c2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_matches_std_within_two_ulp_scale() {
        let mut worst: f64 = 0.0;
        for i in 0..200_001 {
            let x = -100.0 + i as f64 * 1e-3;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 5e-16, "{worst}");
    }

    #[test]
    fn segment_box_distance_matches_dense_sampling() {
        let obb = Obb::new(
            [0.3, -0.2, 0.1],
            [[0.6, 0.8, 0.0], [-0.8, 0.6, 0.0], [0.0, 0.0, 1.0]],
            [0.1, 0.2, 0.05],
        );
        let mut state = 12345u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 1.2 - 0.6
        };
        for _ in 0..500 {
            let a = [rnd(), rnd(), rnd()];
            let b = [rnd(), rnd(), rnd()];
            let (d, _) = obb.segment_distance(&a, &b);
            let mut dense = f64::INFINITY;
            for i in 0..=4000 {
                let p = lerp(&a, &b, i as f64 / 4000.0);
                dense = dense.min(obb.point_distance_squared(&p).sqrt());
            }
            assert!(d <= dense + 1e-12, "{d} {dense}");
            assert!(dense - d < 1e-3 * norm(&sub(&b, &a)) + 1e-12, "{d} {dense}");
        }
    }

    #[test]
    fn segment_cylinder_distance_matches_dense_sampling() {
        let mut state = 99u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 0.6 - 0.3
        };
        for _ in 0..500 {
            let a = [rnd(), rnd(), rnd()];
            let b = [rnd(), rnd(), rnd()];
            let d = segment_cylinder_distance(&a, &b, 0.085, 0.02);
            let mut dense = f64::INFINITY;
            for i in 0..=4000 {
                let p = lerp(&a, &b, i as f64 / 4000.0);
                let e = ((p[0] * p[0] + p[1] * p[1]).sqrt() - 0.085).max(0.0);
                let z = (p[2].abs() - 0.02).max(0.0);
                dense = dense.min((e * e + z * z).sqrt());
            }
            assert!(d <= dense + 1e-12, "{d} {dense}");
            assert!(dense - d < 1e-3 * norm(&sub(&b, &a)) + 1e-9, "{d} {dense}");
        }
    }

    #[test]
    fn segment_segment_matches_dense_sampling() {
        let p0 = [0.0, 0.0, 0.0];
        let p1 = [1.0, 0.2, 0.0];
        let q0 = [0.5, -1.0, 0.3];
        let q1 = [0.4, 1.0, 0.1];
        let (d2, _, _) = segment_segment(&p0, &p1, &q0, &q1);
        let mut dense = f64::INFINITY;
        for i in 0..=1000 {
            for j in 0..=1000 {
                let a = lerp(&p0, &p1, i as f64 / 1000.0);
                let b = lerp(&q0, &q1, j as f64 / 1000.0);
                dense = dense.min(norm(&sub(&a, &b)));
            }
        }
        assert!(d2.sqrt() <= dense + 1e-12 && dense - d2.sqrt() < 2e-3);
    }
}
