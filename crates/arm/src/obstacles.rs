//! The world's obstacles in the two forms the checker uses: parry shapes
//! (the generic path) and plain oriented boxes (the C5 fast path).

use fieldtree_collision::{ObstacleSpec3, WorldSpec3};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, Shape};

use crate::error::ArmError;
use crate::geometry::{Obb, V3};
use crate::model::ShapeKind;

/// A parry shape and its pose, for one obstacle or one robot shape.
#[derive(Debug, Clone)]
pub(crate) enum Solid {
    Cuboid(Cuboid),
    Hull(ConvexPolyhedron),
    Capsule(Capsule),
    Ball(Ball),
    Cylinder(Cylinder),
}

impl Solid {
    pub fn shape(&self) -> &dyn Shape {
        match self {
            Solid::Cuboid(s) => s,
            Solid::Hull(s) => s,
            Solid::Capsule(s) => s,
            Solid::Ball(s) => s,
            Solid::Cylinder(s) => s,
        }
    }
}

pub(crate) fn pose_of(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

pub(crate) fn vector(p: &V3) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

/// A robot shape as a parry solid and its pose in the carrier frame.
pub(crate) fn robot_solid(kind: &ShapeKind) -> (Solid, Isometry3<f64>) {
    match kind {
        ShapeKind::Capsule { p0, p1, radius } if p0 == p1 => (
            Solid::Ball(Ball::new(*radius)),
            Isometry3::translation(p0[0], p0[1], p0[2]),
        ),
        ShapeKind::Capsule { p0, p1, radius } => (
            Solid::Capsule(Capsule::new(vector(p0), vector(p1), *radius)),
            Isometry3::identity(),
        ),
        ShapeKind::Cylinder {
            pose,
            radius,
            half_length,
        } => (
            // parry's cylinders run along y: turn y onto the URDF's z.
            Solid::Cylinder(Cylinder::new(*half_length, *radius)),
            pose * UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        ),
        ShapeKind::Box { pose, half } => (Solid::Cuboid(Cuboid::new(vector(half))), *pose),
        ShapeKind::Hull { points } => {
            let pts: Vec<Vector> = points.iter().map(vector).collect();
            match ConvexPolyhedron::from_convex_hull(&pts) {
                Some(hull) => (Solid::Hull(hull), Isometry3::identity()),
                // A degenerate mesh hull: bound it by a ball around its points.
                None => {
                    let n = points.len().max(1) as f64;
                    let c = points.iter().fold([0.0; 3], |acc, p| {
                        [acc[0] + p[0] / n, acc[1] + p[1] / n, acc[2] + p[2] / n]
                    });
                    let r = points
                        .iter()
                        .map(|p| crate::geometry::norm(&crate::geometry::sub(p, &c)))
                        .fold(0.0, f64::max);
                    (
                        Solid::Ball(Ball::new(r.max(1e-9))),
                        Isometry3::translation(c[0], c[1], c[2]),
                    )
                }
            }
        }
    }
}

/// The obstacles of a world spec.
#[derive(Debug, Clone)]
pub(crate) struct Obstacles {
    pub names: Vec<String>,
    pub solids: Vec<(Solid, Pose)>,
    /// `Some` for boxes (the fast path's exact kernel).
    pub boxes: Vec<Option<Obb>>,
    /// Bounding sphere (centre, radius) of each obstacle.
    pub spheres: Vec<(V3, f64)>,
    /// World axis-aligned bounding box (min, max) of each obstacle: the fast
    /// path's first, conservative cull.
    pub aabbs: Vec<(V3, V3)>,
}

fn rotation_rpy_deg(rpy_deg: &[f64; 3]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(
        rpy_deg[0].to_radians(),
        rpy_deg[1].to_radians(),
        rpy_deg[2].to_radians(),
    )
}

fn obb(centre: V3, rotation: &UnitQuaternion<f64>, half: V3) -> Obb {
    let m = rotation.to_rotation_matrix();
    let col = |k: usize| [m[(0, k)], m[(1, k)], m[(2, k)]];
    Obb::new(centre, [col(0), col(1), col(2)], half)
}

impl Obstacles {
    /// Validates `spec` through `WorldSpec3::build` and keeps its obstacles.
    pub fn from_spec(spec: &WorldSpec3) -> Result<Self, ArmError> {
        let world = spec.build()?;
        let mut out = Obstacles {
            names: world.obstacle_names().to_vec(),
            solids: Vec::new(),
            boxes: Vec::new(),
            spheres: Vec::new(),
            aabbs: Vec::new(),
        };
        for o in &spec.obstacles {
            let (centre, rotation, half) = match o {
                ObstacleSpec3::Box { min, max, .. } => (
                    std::array::from_fn(|k| 0.5 * (min[k] + max[k])),
                    UnitQuaternion::identity(),
                    std::array::from_fn(|k| 0.5 * (max[k] - min[k])),
                ),
                ObstacleSpec3::OrientedBox {
                    center,
                    size,
                    rpy_deg,
                    ..
                } => (
                    *center,
                    rotation_rpy_deg(rpy_deg),
                    std::array::from_fn(|k| 0.5 * size[k]),
                ),
                ObstacleSpec3::ConvexHull { points, .. } => {
                    let pts: Vec<Vector> = points.iter().map(vector).collect();
                    // WorldSpec3::build accepted it, so the hull exists.
                    let Some(hull) = ConvexPolyhedron::from_convex_hull(&pts) else {
                        return Err(ArmError::World(fieldtree_collision::WorldError {
                            field: "obstacles".into(),
                            value: format!("{points:?}"),
                            reason: "no convex hull".into(),
                        }));
                    };
                    let n = hull.points().len() as f64;
                    let c = hull.points().iter().fold([0.0; 3], |acc, p| {
                        [acc[0] + p.x / n, acc[1] + p.y / n, acc[2] + p.z / n]
                    });
                    let r = hull
                        .points()
                        .iter()
                        .map(|p| crate::geometry::norm(&[p.x - c[0], p.y - c[1], p.z - c[2]]))
                        .fold(0.0, f64::max);
                    let mut lo = [f64::INFINITY; 3];
                    let mut hi = [f64::NEG_INFINITY; 3];
                    for p in hull.points() {
                        for (k, v) in [p.x, p.y, p.z].into_iter().enumerate() {
                            lo[k] = lo[k].min(v);
                            hi[k] = hi[k].max(v);
                        }
                    }
                    out.aabbs.push((lo, hi));
                    out.solids.push((Solid::Hull(hull), Pose::IDENTITY));
                    out.boxes.push(None);
                    out.spheres.push((c, r));
                    continue;
                }
            };
            let iso =
                Isometry3::from_parts(Translation3::new(centre[0], centre[1], centre[2]), rotation);
            out.solids
                .push((Solid::Cuboid(Cuboid::new(vector(&half))), pose_of(&iso)));
            let b = obb(centre, &rotation, half);
            // Half extent along world axis k: sum over box axes of |axis_i[k]| half_i.
            let reach: V3 =
                std::array::from_fn(|k| (0..3).map(|i| b.axes[i][k].abs() * half[i]).sum());
            out.aabbs.push((
                std::array::from_fn(|k| centre[k] - reach[k]),
                std::array::from_fn(|k| centre[k] + reach[k]),
            ));
            out.boxes.push(Some(b));
            out.spheres.push((centre, crate::geometry::norm(&half)));
        }
        Ok(out)
    }

    pub fn len(&self) -> usize {
        self.solids.len()
    }
}
