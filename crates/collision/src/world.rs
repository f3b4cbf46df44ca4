//! A bounded world of convex obstacles, and the queries planners ask of it.

use fieldtree_core::{
    Bounds, Clearance, MotionCheck, MotionValidity, PointValidity, PotentialField, Repulsion,
    RepulsionSource, RepulsiveField, StateSpace, vector,
};

use crate::convex3::Convex3;
use crate::obstacle::{ConvexObstacle, box_distance_squared, boxes_meet};
use crate::polygon2::Polygon2;

/// Bounds and the obstacles inside them.
///
/// Built from a validated spec ([`crate::WorldSpec2`], [`crate::WorldSpec3`]), so
/// every obstacle is a proper convex set and the hot queries return plain
/// `bool` or `f64`. The broad phase is each obstacle's bounding box, kept in a
/// contiguous array: a query runs the exact test only on obstacles whose
/// box it reaches.
#[derive(Debug, Clone)]
pub struct World<const N: usize, O> {
    bounds: Bounds<N>,
    boxes: Vec<Bounds<N>>,
    obstacles: Vec<O>,
    names: Vec<String>,
}

/// A 2-D world of convex polygons.
pub type World2 = World<2, Polygon2>;
/// A 3-D world of boxes and convex hulls.
pub type World3 = World<3, Convex3>;

/// The obstacle nearest to a point, from [`World::nearest_obstacle`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearestObstacle<const N: usize> {
    /// Index into [`World::obstacles`].
    pub id: usize,
    /// The nearest point of that obstacle's boundary.
    pub point: [f64; N],
    /// Distance from the query to `point`; 0 when the query is inside.
    pub distance: f64,
    /// Whether the query point is inside the obstacle.
    pub inside: bool,
}

impl<const N: usize, O: ConvexObstacle<N>> World<N, O> {
    /// A world from already-valid obstacles and their names.
    pub(crate) fn from_parts(bounds: Bounds<N>, obstacles: Vec<O>, names: Vec<String>) -> Self {
        let boxes = obstacles.iter().map(|o| *o.aabb()).collect();
        Self {
            bounds,
            boxes,
            obstacles,
            names,
        }
    }

    /// The obstacles, in the order they were given.
    pub fn obstacles(&self) -> &[O] {
        &self.obstacles
    }

    /// Each obstacle's name: its `label`, or `obstacles[i]` without one.
    pub fn obstacle_names(&self) -> &[String] {
        &self.names
    }

    /// Fraction of the bounds' area (2-D) or volume (3-D) covered by obstacles,
    /// clipped to the bounds only through their measure; obstacles are assumed
    /// not to overlap each other, which [`crate::WorldSpec2`] does not check.
    pub fn occupancy(&self) -> f64 {
        self.obstacles.iter().map(|o| o.measure()).sum::<f64>() / self.bounds.volume()
    }

    /// Index of the first obstacle containing `q`, if any.
    pub fn obstacle_at(&self, q: &[f64; N]) -> Option<usize> {
        (0..self.obstacles.len())
            .find(|&i| self.boxes[i].contains(q) && self.obstacles[i].contains(q))
    }

    /// The nearest obstacle to `q`, with its nearest boundary point; `None` in
    /// a world without obstacles.
    pub fn nearest_obstacle(&self, q: &[f64; N]) -> Option<NearestObstacle<N>> {
        let mut best: Option<NearestObstacle<N>> = None;
        let mut best_d2 = f64::INFINITY;
        for (i, o) in self.obstacles.iter().enumerate() {
            if box_distance_squared(&self.boxes[i], q) > best_d2 {
                continue;
            }
            let (point, inside) = o.nearest_boundary_point(q);
            let d2 = if inside {
                0.0
            } else {
                vector::dot(&vector::sub(q, &point), &vector::sub(q, &point))
            };
            if d2 < best_d2 || best.is_none() {
                best_d2 = d2;
                best = Some(NearestObstacle {
                    id: i,
                    point,
                    distance: d2.sqrt(),
                    inside,
                });
            }
        }
        best
    }

    fn centre_repulsion(&self, q: &[f64; N], field: &RepulsiveField) -> Repulsion<N> {
        let mut out = Repulsion::NONE;
        for o in &self.obstacles {
            let away = vector::sub(q, o.centre());
            let d = vector::norm(&away);
            if d >= o.circumradius() || d == 0.0 {
                continue;
            }
            let gamma = field.magnitude_at(d);
            out.force = vector::add_scaled(&out.force, &away, gamma / d);
            out.closest = out.closest.min(d);
            out.acting += 1;
        }
        out
    }

    fn surface_repulsion(&self, q: &[f64; N], field: &RepulsiveField) -> Repulsion<N> {
        let mut out = Repulsion::NONE;
        let reach2 = field.influence * field.influence;
        for (i, o) in self.obstacles.iter().enumerate() {
            if box_distance_squared(&self.boxes[i], q) >= reach2 {
                continue;
            }
            let (point, inside) = o.nearest_boundary_point(q);
            let outward = vector::sub(q, &point);
            let rho = vector::norm(&outward);
            let (direction, magnitude, closest) = if inside || rho == 0.0 {
                // Inside (or on the boundary): push toward the nearest boundary
                // point, which is the shortest way out.
                let mut way_out = vector::sub(&point, q);
                let mut len = vector::norm(&way_out);
                if len == 0.0 {
                    way_out = vector::sub(q, o.centre());
                    len = vector::norm(&way_out);
                }
                if len == 0.0 {
                    continue;
                }
                (
                    vector::scale(&way_out, 1.0 / len),
                    Repulsion::<N>::inside_magnitude(field),
                    0.0,
                )
            } else if rho < field.influence {
                (
                    vector::scale(&outward, 1.0 / rho),
                    field.magnitude_at(rho),
                    rho,
                )
            } else {
                continue;
            };
            out.force = vector::add_scaled(&out.force, &direction, magnitude);
            out.closest = out.closest.min(closest);
            out.acting += 1;
        }
        out
    }
}

impl<const N: usize, O> StateSpace<N> for World<N, O> {
    fn bounds(&self) -> &Bounds<N> {
        &self.bounds
    }
}

impl<const N: usize, O: ConvexObstacle<N>> PointValidity<N> for World<N, O> {
    /// Inside the bounds and outside every obstacle.
    #[inline]
    fn point_valid(&self, q: &[f64; N]) -> bool {
        self.bounds.contains(q) && self.obstacle_at(q).is_none()
    }
}

impl<const N: usize, O: ConvexObstacle<N>> MotionValidity<N> for World<N, O> {
    /// The segment against every shape it reaches, analytically: exact.
    #[inline]
    fn motion_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        // The bounds are convex, so a segment is inside them iff its ends are.
        if !(self.bounds.contains(a) && self.bounds.contains(b)) {
            return false;
        }
        // The segment's own box once, with plain comparisons (no NaN reaches
        // here: the bounds refuse it), not `f64::min`'s NaN handling per
        // obstacle.
        let mut lo = *a;
        let mut hi = *b;
        for i in 0..N {
            if b[i] < a[i] {
                (lo[i], hi[i]) = (b[i], a[i]);
            }
        }
        !self
            .boxes
            .iter()
            .zip(&self.obstacles)
            .any(|(bx, o)| boxes_meet(bx, &lo, &hi) && o.intersects_segment(a, b))
    }

    fn motion_check(&self) -> MotionCheck {
        MotionCheck::Exact
    }
}

impl<const N: usize, O: ConvexObstacle<N>> Clearance<N> for World<N, O> {
    fn clearance(&self, q: &[f64; N]) -> f64 {
        self.nearest_obstacle(q)
            .map_or(f64::INFINITY, |n| n.distance)
    }

    fn motion_clearance(&self, a: &[f64; N], b: &[f64; N]) -> f64 {
        let mut best = f64::INFINITY;
        for (bx, o) in self.boxes.iter().zip(&self.obstacles) {
            // Every point of the segment lies within half its length of an
            // end, so this bounds the segment-to-obstacle distance from below.
            let lower = box_distance_squared(bx, a)
                .min(box_distance_squared(bx, b))
                .sqrt()
                - 0.5 * vector::distance(a, b);
            if lower >= best {
                continue;
            }
            best = best.min(o.segment_distance(a, b));
        }
        best
    }
}

impl<const N: usize, O: ConvexObstacle<N>> PotentialField<N> for World<N, O> {
    fn repulsion(&self, q: &[f64; N], field: &RepulsiveField) -> Repulsion<N> {
        match field.source {
            RepulsionSource::Centre => self.centre_repulsion(q, field),
            RepulsionSource::Surface => self.surface_repulsion(q, field),
        }
    }
}
