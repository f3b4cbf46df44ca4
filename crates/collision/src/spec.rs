//! Serializable world descriptions and their validation.
//!
//! A spec is what a scenario file says; [`WorldSpec2::build`] turns it into a
//! [`World2`] or says exactly which field is wrong. Nothing past this point
//! re-checks shapes, so hot queries never fail.

use serde::{Deserialize, Serialize};

use crate::convex3::{Convex3, rotation_from_rpy};
use crate::error::WorldError;
use crate::obstacle::ConvexObstacle;
use crate::polygon2::{Polygon2, area_and_centroid};
use crate::world::{World2, World3};
use fieldtree_core::Bounds;

/// An axis-aligned extent, `min` to `max`, in 2-D.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec2 {
    /// Lower corner.
    pub min: [f64; 2],
    /// Upper corner.
    pub max: [f64; 2],
}

/// An axis-aligned extent, `min` to `max`, in 3-D.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec3 {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

/// One 2-D obstacle as a scenario file writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleSpec2 {
    /// An axis-aligned rectangle.
    Rect {
        /// Lower-left corner.
        min: [f64; 2],
        /// Upper-right corner.
        max: [f64; 2],
        /// A name for reports and figures.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        label: Option<String>,
    },
    /// A rectangle of side lengths `size` turned by `angle_deg` about `center`.
    RotatedRect {
        /// Centre.
        center: [f64; 2],
        /// Full side lengths before rotation.
        size: [f64; 2],
        /// Counter-clockwise rotation, degrees.
        angle_deg: f64,
        /// A name for reports and figures.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        label: Option<String>,
    },
    /// A convex polygon, vertices in either winding order.
    ConvexPolygon {
        /// At least three vertices, strictly convex.
        vertices: Vec<[f64; 2]>,
        /// A name for reports and figures.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        label: Option<String>,
    },
}

/// One 3-D obstacle as a scenario file writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleSpec3 {
    /// An axis-aligned box.
    Box {
        /// Lower corner.
        min: [f64; 3],
        /// Upper corner.
        max: [f64; 3],
        /// A name for reports and figures.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        label: Option<String>,
    },
    /// A box of full side lengths `size` about `center`, turned by URDF-style
    /// fixed-axis roll, pitch, yaw (degrees).
    OrientedBox {
        /// Centre.
        center: [f64; 3],
        /// Full side lengths.
        size: [f64; 3],
        /// Roll, pitch, yaw in degrees.
        rpy_deg: [f64; 3],
        /// A name for reports and figures.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        label: Option<String>,
    },
    /// The convex hull of at least four non-coplanar points.
    ConvexHull {
        /// The points.
        points: Vec<[f64; 3]>,
        /// A name for reports and figures.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        label: Option<String>,
    },
}

/// A 2-D world as a scenario file writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec2 {
    /// The workspace extent.
    pub bounds: BoundsSpec2,
    /// The obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec2>,
}

/// A 3-D world as a scenario file writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec3 {
    /// The workspace extent.
    pub bounds: BoundsSpec3,
    /// The obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec3>,
}

fn fmt_points<const N: usize>(points: &[[f64; N]]) -> String {
    format!("{points:?}")
}

fn finite<const N: usize>(field: &str, p: &[f64; N]) -> Result<(), WorldError> {
    if p.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(WorldError::new(
            field,
            format!("{p:?}"),
            "every coordinate must be a finite number",
        ))
    }
}

fn build_bounds<const N: usize>(min: [f64; N], max: [f64; N]) -> Result<Bounds<N>, WorldError> {
    finite("bounds.min", &min)?;
    finite("bounds.max", &max)?;
    if (0..N).any(|i| min[i] >= max[i]) {
        return Err(WorldError::new(
            "bounds",
            format!("min = {min:?}, max = {max:?}"),
            "min must be below max on every axis",
        ));
    }
    Ok(Bounds::new(min, max))
}

fn check_inside_bounds<const N: usize, O: ConvexObstacle<N>>(
    field: &str,
    o: &O,
    bounds: &Bounds<N>,
    value: impl FnOnce() -> String,
) -> Result<(), WorldError> {
    let b = o.aabb();
    let overlaps = (0..N).all(|i| b.lower[i] < bounds.upper[i] && b.upper[i] > bounds.lower[i]);
    if overlaps {
        Ok(())
    } else {
        Err(WorldError::new(
            field,
            value(),
            "the obstacle lies wholly outside the bounds",
        ))
    }
}

/// Counter-clockwise vertices of a strictly convex, simple polygon, or why not.
fn convex_ccw(vertices: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, &'static str> {
    let n = vertices.len();
    if n < 3 {
        return Err("a polygon needs at least three vertices");
    }
    let (area, _) = area_and_centroid(vertices);
    if area == 0.0 || area.is_nan() {
        return Err("the polygon has zero area");
    }
    let mut ccw = vertices.to_vec();
    if area < 0.0 {
        ccw.reverse();
    }
    let mut turning = 0.0;
    for i in 0..n {
        let a = ccw[i];
        let b = ccw[(i + 1) % n];
        let c = ccw[(i + 2) % n];
        let e1 = [b[0] - a[0], b[1] - a[1]];
        let e2 = [c[0] - b[0], c[1] - b[1]];
        if e1 == [0.0, 0.0] {
            return Err("the polygon repeats a vertex");
        }
        let cross = e1[0] * e2[1] - e1[1] * e2[0];
        // Scale-aware tolerance: three vertices on one line are a degenerate
        // corner, not a convex one.
        let tol = 1e-12 * (e1[0].hypot(e1[1]) * e2[0].hypot(e2[1]));
        if cross <= tol {
            return Err("the polygon is not strictly convex (a reflex or straight corner)");
        }
        turning += cross.atan2(e1[0] * e2[0] + e1[1] * e2[1]);
    }
    // A star polygon turns left at every corner too, but winds more than once.
    if (turning - std::f64::consts::TAU).abs() > 1e-6 {
        return Err("the polygon crosses itself");
    }
    Ok(ccw)
}

impl ObstacleSpec2 {
    /// The obstacle's label, if it has one.
    pub fn label(&self) -> Option<&str> {
        match self {
            Self::Rect { label, .. }
            | Self::RotatedRect { label, .. }
            | Self::ConvexPolygon { label, .. } => label.as_deref(),
        }
    }

    /// The obstacle as counter-clockwise polygon vertices, unvalidated.
    pub fn polygon_vertices(&self) -> Vec<[f64; 2]> {
        match self {
            Self::Rect { min, max, .. } => vec![
                [min[0], min[1]],
                [max[0], min[1]],
                [max[0], max[1]],
                [min[0], max[1]],
            ],
            Self::RotatedRect {
                center,
                size,
                angle_deg,
                ..
            } => {
                let (s, c) = angle_deg.to_radians().sin_cos();
                let (hx, hy) = (0.5 * size[0], 0.5 * size[1]);
                [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
                    .iter()
                    .map(|&(x, y)| [center[0] + c * x - s * y, center[1] + s * x + c * y])
                    .collect()
            }
            Self::ConvexPolygon { vertices, .. } => vertices.clone(),
        }
    }

    fn build(&self, field: &str) -> Result<Polygon2, WorldError> {
        match self {
            Self::Rect { min, max, .. } => {
                finite(&format!("{field}.min"), min)?;
                finite(&format!("{field}.max"), max)?;
                if min[0] >= max[0] || min[1] >= max[1] {
                    return Err(WorldError::new(
                        field,
                        format!("min = {min:?}, max = {max:?}"),
                        "a rectangle needs min below max on both axes (zero area is degenerate)",
                    ));
                }
            }
            Self::RotatedRect {
                center,
                size,
                angle_deg,
                ..
            } => {
                finite(&format!("{field}.center"), center)?;
                finite(&format!("{field}.size"), size)?;
                finite(&format!("{field}.angle_deg"), &[*angle_deg])?;
                if !(size[0] > 0.0 && size[1] > 0.0) {
                    return Err(WorldError::new(
                        format!("{field}.size"),
                        format!("{size:?}"),
                        "both side lengths must be positive",
                    ));
                }
            }
            Self::ConvexPolygon { vertices, .. } => {
                for (i, v) in vertices.iter().enumerate() {
                    finite(&format!("{field}.vertices[{i}]"), v)?;
                }
            }
        }
        let vertices = self.polygon_vertices();
        let ccw = convex_ccw(&vertices).map_err(|reason| {
            WorldError::new(format!("{field}.vertices"), fmt_points(&vertices), reason)
        })?;
        Polygon2::from_ccw_convex(ccw).ok_or_else(|| {
            WorldError::new(
                format!("{field}.vertices"),
                fmt_points(&vertices),
                "degenerate polygon",
            )
        })
    }
}

impl WorldSpec2 {
    /// Validates the spec and builds the world.
    ///
    /// # Errors
    /// A [`WorldError`] naming the first bad field (`bounds`, or
    /// `obstacles[i].…`), its value, and what is wrong with it.
    ///
    /// # Example
    /// ```
    /// use fieldtree_collision::{Clearance, MotionValidity, PointValidity, PotentialField, WorldSpec2};
    /// let spec: WorldSpec2 = toml::from_str(r#"
    ///     bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
    ///     [[obstacles]]
    ///     shape = "rect"
    ///     min = [40.0, 40.0]
    ///     max = [60.0, 60.0]
    /// "#).unwrap();
    /// let world = spec.build().unwrap();
    /// assert!(!world.motion_valid(&[10.0, 50.0], &[90.0, 50.0]));
    /// assert!(world.motion_valid(&[10.0, 10.0], &[90.0, 10.0]));
    /// assert_eq!(world.clearance(&[50.0, 30.0]), 10.0);
    /// ```
    pub fn build(&self) -> Result<World2, WorldError> {
        let bounds = build_bounds(self.bounds.min, self.bounds.max)?;
        let mut obstacles = Vec::with_capacity(self.obstacles.len());
        let mut names = Vec::with_capacity(self.obstacles.len());
        for (i, spec) in self.obstacles.iter().enumerate() {
            let field = format!("obstacles[{i}]");
            let polygon = spec.build(&field)?;
            check_inside_bounds(&field, &polygon, &bounds, || fmt_points(polygon.vertices()))?;
            names.push(spec.label().map_or(field, str::to_owned));
            obstacles.push(polygon);
        }
        Ok(World2::from_parts(bounds, obstacles, names))
    }
}

impl ObstacleSpec3 {
    /// The obstacle's label, if it has one.
    pub fn label(&self) -> Option<&str> {
        match self {
            Self::Box { label, .. }
            | Self::OrientedBox { label, .. }
            | Self::ConvexHull { label, .. } => label.as_deref(),
        }
    }

    fn build(&self, field: &str) -> Result<Convex3, WorldError> {
        match self {
            Self::Box { min, max, .. } => {
                finite(&format!("{field}.min"), min)?;
                finite(&format!("{field}.max"), max)?;
                if (0..3).any(|k| min[k] >= max[k]) {
                    return Err(WorldError::new(
                        field,
                        format!("min = {min:?}, max = {max:?}"),
                        "a box needs min below max on every axis (zero volume is degenerate)",
                    ));
                }
                let centre = std::array::from_fn(|k| 0.5 * (min[k] + max[k]));
                let size = std::array::from_fn(|k| max[k] - min[k]);
                Ok(Convex3::oriented_box(
                    centre,
                    size,
                    rotation_from_rpy([0.0; 3]),
                ))
            }
            Self::OrientedBox {
                center,
                size,
                rpy_deg,
                ..
            } => {
                finite(&format!("{field}.center"), center)?;
                finite(&format!("{field}.size"), size)?;
                finite(&format!("{field}.rpy_deg"), rpy_deg)?;
                if !size.iter().all(|s| *s > 0.0) {
                    return Err(WorldError::new(
                        format!("{field}.size"),
                        format!("{size:?}"),
                        "every side length must be positive",
                    ));
                }
                let rpy = rpy_deg.map(f64::to_radians);
                Ok(Convex3::oriented_box(
                    *center,
                    *size,
                    rotation_from_rpy(rpy),
                ))
            }
            Self::ConvexHull { points, .. } => {
                for (i, p) in points.iter().enumerate() {
                    finite(&format!("{field}.points[{i}]"), p)?;
                }
                if points.len() < 4 {
                    return Err(WorldError::new(
                        format!("{field}.points"),
                        fmt_points(points),
                        "a convex hull needs at least four points",
                    ));
                }
                Convex3::hull(points).ok_or_else(|| {
                    WorldError::new(
                        format!("{field}.points"),
                        fmt_points(points),
                        "the points are coplanar: the hull has no volume",
                    )
                })
            }
        }
    }
}

impl WorldSpec3 {
    /// Validates the spec and builds the world.
    ///
    /// # Errors
    /// A [`WorldError`] naming the first bad field, its value and the reason.
    ///
    /// # Example
    /// ```
    /// use fieldtree_collision::{Clearance, MotionValidity, PointValidity, PotentialField, WorldSpec3};
    /// let spec: WorldSpec3 = toml::from_str(r#"
    ///     bounds = { min = [-1.0, -1.0, 0.0], max = [1.0, 1.0, 1.0] }
    ///     [[obstacles]]
    ///     shape = "box"
    ///     min = [0.2, -0.5, 0.0]
    ///     max = [0.3, 0.5, 0.6]
    /// "#).unwrap();
    /// let world = spec.build().unwrap();
    /// assert!(!world.motion_valid(&[0.0, 0.0, 0.3], &[0.5, 0.0, 0.3]));
    /// assert!(world.motion_valid(&[0.0, 0.0, 0.7], &[0.5, 0.0, 0.7]));
    /// ```
    pub fn build(&self) -> Result<World3, WorldError> {
        let bounds = build_bounds(self.bounds.min, self.bounds.max)?;
        let mut obstacles = Vec::with_capacity(self.obstacles.len());
        let mut names = Vec::with_capacity(self.obstacles.len());
        for (i, spec) in self.obstacles.iter().enumerate() {
            let field = format!("obstacles[{i}]");
            let solid = spec.build(&field)?;
            check_inside_bounds(&field, &solid, &bounds, || format!("{spec:?}"))?;
            names.push(spec.label().map_or(field, str::to_owned));
            obstacles.push(solid);
        }
        Ok(World3::from_parts(bounds, obstacles, names))
    }
}
