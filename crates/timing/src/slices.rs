//! Arithmetic on joint vectors given as slices, so no step needs a heap vector per
//! configuration. Every function reads `a.len()` entries; callers pass equal lengths.

/// Σ aᵢ bᵢ.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Euclidean norm.
#[inline]
pub(crate) fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Euclidean distance |a − b|.
#[inline]
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// `out = a + s·d`.
#[inline]
pub(crate) fn add_scaled_into(out: &mut [f64], a: &[f64], d: &[f64], s: f64) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(d) {
        *o = x + s * y;
    }
}

/// `out = (b − a) / |b − a|`, returning |b − a|.
#[inline]
pub(crate) fn direction_into(out: &mut [f64], a: &[f64], b: &[f64]) -> f64 {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = y - x;
    }
    let length = norm(out);
    for o in out.iter_mut() {
        *o /= length;
    }
    length
}

/// `out = (1 − f) a + f b`, exact at both ends.
#[inline]
pub(crate) fn lerp_into(out: &mut [f64], a: &[f64], b: &[f64], f: f64) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x * (1.0 - f) + y * f;
    }
}
