//! What a world needs to know about one convex obstacle.

use fieldtree_core::Bounds;

/// A closed convex obstacle in `N` dimensions.
///
/// Every query is exact for the shape it describes. Implemented by
/// [`crate::Polygon2`] and [`crate::Convex3`]; [`crate::World`] is generic over it.
pub trait ConvexObstacle<const N: usize> {
    /// The tightest axis-aligned box around the obstacle (the broad phase).
    fn aabb(&self) -> &Bounds<N>;
    /// Whether `p` lies in the closed obstacle.
    fn contains(&self, p: &[f64; N]) -> bool;
    /// Whether the closed segment `[a, b]` touches the obstacle.
    fn intersects_segment(&self, a: &[f64; N], b: &[f64; N]) -> bool;
    /// The nearest point of the obstacle's boundary to `p`, and whether `p`
    /// is inside.
    fn nearest_boundary_point(&self, p: &[f64; N]) -> ([f64; N], bool);
    /// Distance from the segment `[a, b]` to the obstacle (0 when they touch).
    fn segment_distance(&self, a: &[f64; N], b: &[f64; N]) -> f64;
    /// The obstacle's centroid (the paper's "centre").
    fn centre(&self) -> &[f64; N];
    /// The largest vertex-to-centre distance (the paper's threshold `a`).
    fn circumradius(&self) -> f64;
    /// Area in 2-D, volume in 3-D.
    fn measure(&self) -> f64;
}

/// Squared distance from `p` to a box (0 inside): a lower bound on the
/// distance to anything the box encloses.
#[inline]
pub(crate) fn box_distance_squared<const N: usize>(b: &Bounds<N>, p: &[f64; N]) -> f64 {
    (0..N)
        .map(|i| {
            let d = (b.lower[i] - p[i]).max(p[i] - b.upper[i]).max(0.0);
            d * d
        })
        .sum()
}

/// Whether box `b` meets the box from `lo` to `hi` (boundaries included).
#[inline]
pub(crate) fn boxes_meet<const N: usize>(b: &Bounds<N>, lo: &[f64; N], hi: &[f64; N]) -> bool {
    (0..N).all(|i| lo[i] <= b.upper[i] && hi[i] >= b.lower[i])
}
