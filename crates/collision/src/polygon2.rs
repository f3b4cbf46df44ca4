//! Convex polygons: every 2-D obstacle (rectangles, rotated rectangles and the
//! paper's "irregular prisms" seen from above).

use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::{ConvexPolygon, Segment};

use crate::obstacle::ConvexObstacle;
use fieldtree_core::Bounds;
use fieldtree_core::vector;

/// A closed convex polygon with its edges pre-digested for exact segment tests.
#[derive(Debug, Clone)]
pub struct Polygon2 {
    /// Counter-clockwise vertices.
    vertices: Vec<[f64; 2]>,
    /// Outward unit normals `n` and offsets `c`, one per edge: inside is `n·x ≤ c`.
    half_planes: Vec<([f64; 2], f64)>,
    aabb: Bounds<2>,
    centre: [f64; 2],
    circumradius: f64,
    area: f64,
    shape: ConvexPolygon,
}

impl Polygon2 {
    /// A polygon from vertices that are already known to be strictly convex,
    /// in counter-clockwise order. [`crate::WorldSpec2`] checks that before
    /// calling this; `None` if parry rejects the polygon as degenerate.
    pub(crate) fn from_ccw_convex(vertices: Vec<[f64; 2]>) -> Option<Self> {
        let n = vertices.len();
        let mut half_planes = Vec::with_capacity(n);
        for i in 0..n {
            let p = vertices[i];
            let q = vertices[(i + 1) % n];
            let e = vector::sub(&q, &p);
            let len = vector::norm(&e);
            // CCW order: the outward normal is the edge turned clockwise.
            let normal = [e[1] / len, -e[0] / len];
            half_planes.push((normal, vector::dot(&normal, &p)));
        }
        let mut lower = [f64::INFINITY; 2];
        let mut upper = [f64::NEG_INFINITY; 2];
        for v in &vertices {
            for k in 0..2 {
                lower[k] = lower[k].min(v[k]);
                upper[k] = upper[k].max(v[k]);
            }
        }
        let (area, centre) = area_and_centroid(&vertices);
        let circumradius = vertices
            .iter()
            .map(|v| vector::distance(v, &centre))
            .fold(0.0, f64::max);
        let points: Vec<Vector> = vertices.iter().map(|v| Vector::new(v[0], v[1])).collect();
        let shape = ConvexPolygon::from_convex_polyline_unmodified(points)?;
        Some(Self {
            vertices,
            half_planes,
            aabb: Bounds::new(lower, upper),
            centre,
            circumradius,
            area,
            shape,
        })
    }

    /// The polygon's vertices, counter-clockwise.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// The polygon as a parry shape, for queries fieldtree does not wrap.
    pub fn shape(&self) -> &ConvexPolygon {
        &self.shape
    }
}

/// Shoelace area and centroid of a counter-clockwise polygon.
pub(crate) fn area_and_centroid(vertices: &[[f64; 2]]) -> (f64, [f64; 2]) {
    let n = vertices.len();
    let (mut twice_area, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let [x0, y0] = vertices[i];
        let [x1, y1] = vertices[(i + 1) % n];
        let cross = x0 * y1 - x1 * y0;
        twice_area += cross;
        cx += (x0 + x1) * cross;
        cy += (y0 + y1) * cross;
    }
    let area = 0.5 * twice_area;
    (area, [cx / (6.0 * area), cy / (6.0 * area)])
}

impl ConvexObstacle<2> for Polygon2 {
    fn aabb(&self) -> &Bounds<2> {
        &self.aabb
    }

    #[inline]
    fn contains(&self, p: &[f64; 2]) -> bool {
        self.half_planes
            .iter()
            .all(|(n, c)| n[0] * p[0] + n[1] * p[1] <= *c)
    }

    /// Separating axes, without a division: the segment misses the polygon
    /// iff both its ends lie strictly outside one edge's half-plane, or every
    /// vertex lies strictly on one side of the segment's line. (If the line
    /// crosses the polygon but the segment stops short of it, the edge where
    /// the line enters, on the side of the segment, has the whole segment
    /// strictly outside it; if the line misses, the vertices are on one
    /// side; a segment meeting the polygon passes both tests.) Cyrus–Beck
    /// clipping answers the same with a division per edge, whose latency
    /// was most of an exact motion check on Environment A.
    #[inline]
    fn intersects_segment(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
        for (n, c) in &self.half_planes {
            if n[0] * a[0] + n[1] * a[1] > *c && n[0] * b[0] + n[1] * b[1] > *c {
                return false;
            }
        }
        let d = [b[0] - a[0], b[1] - a[1]];
        let (mut below, mut above) = (false, false);
        for v in &self.vertices {
            let side = d[0] * (v[1] - a[1]) - d[1] * (v[0] - a[0]);
            below |= side <= 0.0;
            above |= side >= 0.0;
        }
        below && above
    }

    /// On the half-planes directly: the repulsive field asks this for every
    /// sample near an obstacle, and with parry's general projection here
    /// RRT+APF on Environment A ran 1.7 × slower (docs/performance.md).
    #[inline]
    fn nearest_boundary_point(&self, p: &[f64; 2]) -> ([f64; 2], bool) {
        let n = self.vertices.len();
        let mut deepest = (f64::NEG_INFINITY, 0);
        let mut best = (f64::INFINITY, *p);
        for (i, (normal, c)) in self.half_planes.iter().enumerate() {
            let excess = normal[0] * p[0] + normal[1] * p[1] - c;
            if excess > deepest.0 {
                deepest = (excess, i);
            }
            // Only edges the point is in front of can hold the nearest point
            // of an outside point.
            if excess > 0.0 {
                let (a, b) = (&self.vertices[i], &self.vertices[(i + 1) % n]);
                let q = vector::closest_on_segment(p, a, b);
                let d2 = (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
                if d2 < best.0 {
                    best = (d2, q);
                }
            }
        }
        if deepest.0 <= 0.0 {
            // Inside: the nearest boundary point is on the least-violated edge.
            let (excess, i) = deepest;
            let normal = self.half_planes[i].0;
            ([p[0] - excess * normal[0], p[1] - excess * normal[1]], true)
        } else {
            (best.1, false)
        }
    }

    fn segment_distance(&self, a: &[f64; 2], b: &[f64; 2]) -> f64 {
        let segment = Segment::new(Vector::new(a[0], a[1]), Vector::new(b[0], b[1]));
        match query::distance(&Pose::IDENTITY, &self.shape, &Pose::IDENTITY, &segment) {
            Ok(d) => d.distance.max(0.0),
            // Polygon against segment is in parry's default dispatcher; answer
            // conservatively rather than panic should that ever change.
            Err(_) => 0.0,
        }
    }

    fn centre(&self) -> &[f64; 2] {
        &self.centre
    }

    fn circumradius(&self) -> f64 {
        self.circumradius
    }

    fn measure(&self) -> f64 {
        self.area
    }
}
