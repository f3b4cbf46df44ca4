//! Small vector helpers on `[f64; N]`, the state type used throughout fieldtree.
//!
//! Plain arrays keep states `Copy`, stack-allocated and free of any one linear
//! algebra crate, so the same planner code serves 2-D, 3-D and joint spaces.

/// `a - b`.
#[inline]
pub fn sub<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| a[i] - b[i])
}

/// `a + b`.
#[inline]
pub fn add<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| a[i] + b[i])
}

/// `s * a`.
#[inline]
pub fn scale<const N: usize>(a: &[f64; N], s: f64) -> [f64; N] {
    std::array::from_fn(|i| a[i] * s)
}

/// `a + s * d`.
#[inline]
pub fn add_scaled<const N: usize>(a: &[f64; N], d: &[f64; N], s: f64) -> [f64; N] {
    std::array::from_fn(|i| a[i] + s * d[i])
}

/// Dot product.
#[inline]
pub fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    (0..N).map(|i| a[i] * b[i]).sum()
}

/// Euclidean norm.
#[inline]
pub fn norm<const N: usize>(a: &[f64; N]) -> f64 {
    dot(a, a).sqrt()
}

/// Euclidean distance between two points.
#[inline]
pub fn distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    norm(&sub(a, b))
}

/// Linear interpolation `a + t (b - a)`.
#[inline]
pub fn lerp<const N: usize>(a: &[f64; N], b: &[f64; N], t: f64) -> [f64; N] {
    std::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
}

/// Whether every component is finite (neither NaN nor infinite).
#[inline]
pub fn is_finite<const N: usize>(a: &[f64; N]) -> bool {
    a.iter().all(|x| x.is_finite())
}

/// The point of the closed segment `[a, b]` nearest to `p`.
#[inline]
pub fn closest_on_segment<const N: usize>(p: &[f64; N], a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    let ab = sub(b, a);
    let len2 = dot(&ab, &ab);
    let t = if len2 > 0.0 {
        (dot(&sub(p, a), &ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    lerp(a, b, t)
}

/// Distance from point `p` to the closed segment `[a, b]`.
#[inline]
pub fn point_segment_distance<const N: usize>(p: &[f64; N], a: &[f64; N], b: &[f64; N]) -> f64 {
    distance(p, &closest_on_segment(p, a, b))
}
