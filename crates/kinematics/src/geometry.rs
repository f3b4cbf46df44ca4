//! Collision geometry attached to links, carried for the collision crate.

use std::path::PathBuf;

use nalgebra::{Isometry3, Point3, Vector3};

/// The shape of one collision element, in URDF terms. Cylinders and capsules
/// run along the local z axis and are centred on the origin; the sizes are
/// the URDF's (full box sizes, full cylinder length).
#[derive(Debug, Clone, PartialEq)]
pub enum CollisionGeometry {
    /// Axis-aligned box with full edge lengths (URDF `size`).
    Box {
        /// Full edge lengths along x, y, z in metres.
        size: Vector3<f64>,
    },
    /// Cylinder along local z.
    Cylinder {
        /// Radius in metres.
        radius: f64,
        /// Full length in metres.
        length: f64,
    },
    /// Capsule along local z: a cylinder of `length` with hemispherical caps.
    Capsule {
        /// Radius in metres.
        radius: f64,
        /// Length of the cylindrical part (between the cap centres) in metres.
        length: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius in metres.
        radius: f64,
    },
    /// The convex hull of a mesh file, already scaled.
    ConvexMesh {
        /// The resolved file the hull was computed from.
        path: PathBuf,
        /// Hull vertices in the collision element's frame.
        vertices: Vec<Point3<f64>>,
        /// Hull triangles, as indices into `vertices`.
        triangles: Vec<[u32; 3]>,
    },
}

impl CollisionGeometry {
    /// Half extents of the box, the form parry's `Cuboid::new` takes.
    pub fn box_half_extents(&self) -> Option<Vector3<f64>> {
        match self {
            CollisionGeometry::Box { size } => Some(size * 0.5),
            _ => None,
        }
    }
}

/// One collision element of a link: a shape and where it sits in the link
/// frame.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionShape {
    /// Pose of the shape's own frame in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape.
    pub geometry: CollisionGeometry,
}
