//! Convex 3-D obstacles: boxes (axis-aligned or oriented) and convex hulls.

use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{self, PointQuery, Ray, RayCast};
use parry3d_f64::shape::{ConvexPolyhedron, Cuboid, Segment, Shape};

use crate::obstacle::ConvexObstacle;
use fieldtree_core::Bounds;
use fieldtree_core::vector;

#[derive(Debug, Clone)]
enum Solid {
    Cuboid(Cuboid),
    Hull(ConvexPolyhedron),
}

/// A closed convex solid placed in the world.
#[derive(Debug, Clone)]
pub struct Convex3 {
    solid: Solid,
    pose: Pose,
    aabb: Bounds<3>,
    centre: [f64; 3],
    circumradius: f64,
    volume: f64,
}

fn to_vector(p: &[f64; 3]) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

fn to_array(v: Vector) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The rotation of URDF's fixed-axis roll-pitch-yaw: `Rz(yaw) Ry(pitch) Rx(roll)`.
pub(crate) fn rotation_from_rpy(rpy: [f64; 3]) -> Rotation {
    Rotation::from_rotation_z(rpy[2])
        * Rotation::from_rotation_y(rpy[1])
        * Rotation::from_rotation_x(rpy[0])
}

impl Convex3 {
    /// A box of full side lengths `size` centred at `centre`, turned by `rotation`.
    pub(crate) fn oriented_box(centre: [f64; 3], size: [f64; 3], rotation: Rotation) -> Self {
        let half = vector::scale(&size, 0.5);
        let pose = Pose::from_parts(to_vector(&centre), rotation);
        let corners: Vec<[f64; 3]> = (0..8)
            .map(|k| {
                let local = Vector::new(
                    if k & 1 == 0 { -half[0] } else { half[0] },
                    if k & 2 == 0 { -half[1] } else { half[1] },
                    if k & 4 == 0 { -half[2] } else { half[2] },
                );
                to_array(pose * local)
            })
            .collect();
        Self {
            solid: Solid::Cuboid(Cuboid::new(to_vector(&half))),
            pose,
            aabb: aabb_of(&corners),
            centre,
            circumradius: vector::norm(&half),
            volume: size.iter().product(),
        }
    }

    /// The convex hull of `points`, or `None` when it is degenerate
    /// (flat, or fewer than four independent points).
    pub(crate) fn hull(points: &[[f64; 3]]) -> Option<Self> {
        let pts: Vec<Vector> = points.iter().map(to_vector).collect();
        let hull = ConvexPolyhedron::from_convex_hull(&pts)?;
        let mass = hull.mass_properties(1.0);
        let volume = mass.mass();
        if !(volume.is_finite() && volume > 0.0) {
            return None;
        }
        let centre = to_array(mass.local_com);
        let vertices: Vec<[f64; 3]> = hull.points().iter().map(|v| to_array(*v)).collect();
        let circumradius = vertices
            .iter()
            .map(|v| vector::distance(v, &centre))
            .fold(0.0, f64::max);
        Some(Self {
            aabb: aabb_of(&vertices),
            solid: Solid::Hull(hull),
            pose: Pose::IDENTITY,
            centre,
            circumradius,
            volume,
        })
    }

    fn shape(&self) -> &dyn Shape {
        match &self.solid {
            Solid::Cuboid(c) => c,
            Solid::Hull(h) => h,
        }
    }
}

fn aabb_of(points: &[[f64; 3]]) -> Bounds<3> {
    let mut lower = [f64::INFINITY; 3];
    let mut upper = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lower[k] = lower[k].min(p[k]);
            upper[k] = upper[k].max(p[k]);
        }
    }
    Bounds::new(lower, upper)
}

impl ConvexObstacle<3> for Convex3 {
    fn aabb(&self) -> &Bounds<3> {
        &self.aabb
    }

    fn contains(&self, p: &[f64; 3]) -> bool {
        self.shape().contains_point(&self.pose, to_vector(p))
    }

    fn intersects_segment(&self, a: &[f64; 3], b: &[f64; 3]) -> bool {
        // A solid ray cast reports a hit at time 0 when it starts inside, so
        // "hit within [0, 1] along b − a" is exactly "the segment touches".
        let ray = Ray::new(to_vector(a), to_vector(&vector::sub(b, a)));
        let hit = match &self.solid {
            Solid::Cuboid(c) => c.intersects_ray(&self.pose, &ray, 1.0),
            Solid::Hull(h) => h.intersects_ray(&self.pose, &ray, 1.0),
        };
        hit || self.contains(b)
    }

    fn nearest_boundary_point(&self, p: &[f64; 3]) -> ([f64; 3], bool) {
        let proj = match &self.solid {
            Solid::Cuboid(c) => c.project_point(&self.pose, to_vector(p), false),
            Solid::Hull(h) => h.project_point(&self.pose, to_vector(p), false),
        };
        (to_array(proj.point), proj.is_inside)
    }

    fn segment_distance(&self, a: &[f64; 3], b: &[f64; 3]) -> f64 {
        let segment = Segment::new(to_vector(a), to_vector(b));
        match query::distance(&self.pose, self.shape(), &Pose::IDENTITY, &segment) {
            Ok(d) => d.distance.max(0.0),
            // Cuboid and convex polyhedron against a segment are both
            // supported by parry's default dispatcher; fall back to the
            // conservative answer rather than panicking if that ever changes.
            Err(_) => 0.0,
        }
    }

    fn centre(&self) -> &[f64; 3] {
        &self.centre
    }

    fn circumradius(&self) -> f64 {
        self.circumradius
    }

    fn measure(&self) -> f64 {
        self.volume
    }
}
