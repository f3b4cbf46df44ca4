//! The robot model: a kinematic chain, the shapes of its links and the link
//! pairs whose contact is checked.

use std::path::Path;

use fieldtree_core::JointLimits;
use fieldtree_kinematics::{Chain, CollisionGeometry, CollisionShape, JointKind};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::error::ArmError;
use crate::geometry::V3;
use crate::srdf;

/// The geometry of one collision shape, in its carrier frame (the frame of
/// the joint that moves it, or the chain base for links fixed to it).
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeKind {
    /// The points within `radius` of the segment `p0`–`p1` (a sphere when
    /// `p0 == p1`). Reassembled from a URDF `<cylinder>` with a `<sphere>` of
    /// the same radius on each end, or from a lone `<sphere>` or `<capsule>`.
    Capsule {
        /// One end of the axis segment, metres.
        p0: [f64; 3],
        /// The other end.
        p1: [f64; 3],
        /// Radius, metres.
        radius: f64,
    },
    /// A solid cylinder along the local z of `pose`, centred on its origin.
    Cylinder {
        /// Pose of the cylinder frame in the carrier frame.
        pose: Isometry3<f64>,
        /// Radius, metres.
        radius: f64,
        /// Half of the length, metres.
        half_length: f64,
    },
    /// A box centred on the origin of `pose`.
    Box {
        /// Pose of the box frame in the carrier frame.
        pose: Isometry3<f64>,
        /// Half extents, metres.
        half: [f64; 3],
    },
    /// A convex hull (from a mesh).
    Hull {
        /// Hull vertices in the carrier frame.
        points: Vec<[f64; 3]>,
    },
}

/// One collision shape of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkShape {
    /// Index of the link in [`Chain::links`].
    pub link: usize,
    /// The joint whose frame carries the shape (`None`: the chain base).
    pub carrier: Option<usize>,
    /// The geometry, in the carrier frame.
    pub kind: ShapeKind,
}

impl LinkShape {
    /// Points whose convex hull, swollen by the returned radius, contains
    /// the shape (carrier frame): what motion bounds are computed from.
    pub(crate) fn support(&self) -> (Vec<V3>, f64) {
        match &self.kind {
            ShapeKind::Capsule { p0, p1, radius } => (vec![*p0, *p1], *radius),
            ShapeKind::Cylinder {
                pose,
                radius,
                half_length,
            } => {
                let a = pose * Point3::new(0.0, 0.0, -half_length);
                let b = pose * Point3::new(0.0, 0.0, *half_length);
                (vec![a.coords.into(), b.coords.into()], *radius)
            }
            ShapeKind::Box { pose, half } => {
                let corners = (0..8)
                    .map(|k| {
                        let p = Point3::new(
                            if k & 1 == 0 { -half[0] } else { half[0] },
                            if k & 2 == 0 { -half[1] } else { half[1] },
                            if k & 4 == 0 { -half[2] } else { half[2] },
                        );
                        (pose * p).coords.into()
                    })
                    .collect();
                (corners, 0.0)
            }
            ShapeKind::Hull { points } => (points.clone(), 0.0),
        }
    }
}

/// A serial robot for collision checking: its chain (from URDF, through
/// `fieldtree-kinematics`), the shapes of every link, the link pairs whose
/// contact is checked and the joint limits.
#[derive(Debug, Clone)]
pub struct RobotModel {
    chain: Chain,
    shapes: Vec<LinkShape>,
    checked: Vec<(usize, usize)>,
    disabled: Vec<(usize, usize)>,
    limits: JointLimits,
}

/// The C5's URDF, `robots/jaka_c5.urdf`, embedded at build time.
pub const JAKA_C5_URDF: &str = include_str!("../../../robots/jaka_c5.urdf");
/// The C5's allowed self-contacts, `robots/jaka_c5.srdf`, embedded at build time.
pub const JAKA_C5_SRDF: &str = include_str!("../../../robots/jaka_c5.srdf");

const CAPSULE_TOLERANCE: f64 = 1e-6;

fn array(v: &Vector3<f64>) -> V3 {
    [v.x, v.y, v.z]
}

/// Reassembles `<cylinder>` + two end `<sphere>`s into capsules; other
/// shapes pass through, all expressed in the link frame.
fn link_shapes(shapes: &[CollisionShape]) -> Vec<ShapeKind> {
    let mut used = vec![false; shapes.len()];
    let mut out = Vec::new();
    for (i, shape) in shapes.iter().enumerate() {
        let CollisionGeometry::Cylinder { radius, length } = shape.geometry else {
            continue;
        };
        let end = |sign: f64| shape.origin * Point3::new(0.0, 0.0, sign * 0.5 * length);
        let ends = [end(-1.0), end(1.0)];
        let mut found = [None, None];
        for (e, point) in ends.iter().enumerate() {
            found[e] = shapes.iter().enumerate().position(|(j, other)| {
                !used[j]
                    && matches!(other.geometry, CollisionGeometry::Sphere { radius: r } if (r - radius).abs() < 1e-12)
                    && (other.origin.translation.vector - point.coords).norm() < CAPSULE_TOLERANCE
            });
        }
        if let [Some(a), Some(b)] = found
            && a != b
        {
            used[i] = true;
            used[a] = true;
            used[b] = true;
            out.push(ShapeKind::Capsule {
                p0: array(&shapes[a].origin.translation.vector),
                p1: array(&shapes[b].origin.translation.vector),
                radius,
            });
        }
    }
    for (i, shape) in shapes.iter().enumerate() {
        if used[i] {
            continue;
        }
        let kind = match &shape.geometry {
            CollisionGeometry::Sphere { radius } => {
                let c = array(&shape.origin.translation.vector);
                ShapeKind::Capsule {
                    p0: c,
                    p1: c,
                    radius: *radius,
                }
            }
            CollisionGeometry::Capsule { radius, length } => {
                let a = shape.origin * Point3::new(0.0, 0.0, -0.5 * length);
                let b = shape.origin * Point3::new(0.0, 0.0, 0.5 * length);
                ShapeKind::Capsule {
                    p0: array(&a.coords),
                    p1: array(&b.coords),
                    radius: *radius,
                }
            }
            CollisionGeometry::Cylinder { radius, length } => ShapeKind::Cylinder {
                pose: shape.origin,
                radius: *radius,
                half_length: 0.5 * length,
            },
            CollisionGeometry::Box { size } => ShapeKind::Box {
                pose: shape.origin,
                half: array(&(size * 0.5)),
            },
            CollisionGeometry::ConvexMesh { vertices, .. } => ShapeKind::Hull {
                points: vertices
                    .iter()
                    .map(|p| array(&(shape.origin * p).coords))
                    .collect(),
            },
        };
        out.push(kind);
    }
    out
}

fn transform(kind: ShapeKind, by: &Isometry3<f64>) -> ShapeKind {
    let point = |p: V3| array(&(by * Point3::from(p)).coords);
    match kind {
        ShapeKind::Capsule { p0, p1, radius } => ShapeKind::Capsule {
            p0: point(p0),
            p1: point(p1),
            radius,
        },
        ShapeKind::Cylinder {
            pose,
            radius,
            half_length,
        } => ShapeKind::Cylinder {
            pose: by * pose,
            radius,
            half_length,
        },
        ShapeKind::Box { pose, half } => ShapeKind::Box {
            pose: by * pose,
            half,
        },
        ShapeKind::Hull { points } => ShapeKind::Hull {
            points: points.into_iter().map(point).collect(),
        },
    }
}

impl RobotModel {
    /// The JAKA C5 from `robots/jaka_c5.urdf` and `robots/jaka_c5.srdf`
    /// (embedded), chain `base_link` → `link6`.
    ///
    /// # Errors
    /// Only if the embedded files are broken, which the tests rule out.
    pub fn jaka_c5() -> Result<Self, ArmError> {
        Self::from_urdf_srdf_str(
            JAKA_C5_URDF,
            "robots/jaka_c5.urdf",
            JAKA_C5_SRDF,
            "robots/jaka_c5.srdf",
            Some("base_link"),
            Some("link6"),
        )
    }

    /// A model from a URDF file and an SRDF file (its `<disable_collisions>`).
    ///
    /// # Errors
    /// As [`RobotModel::from_urdf_srdf_str`]; an unreadable file is
    /// [`ArmError::Srdf`] (line 0) or [`ArmError::Kinematics`].
    pub fn from_files(
        urdf: impl AsRef<Path>,
        srdf: impl AsRef<Path>,
        base_link: Option<&str>,
        tip_link: Option<&str>,
    ) -> Result<Self, ArmError> {
        let urdf = urdf.as_ref();
        let srdf = srdf.as_ref();
        let urdf_name = urdf.display().to_string();
        let chain = Chain::from_urdf_file(urdf, base_link, tip_link).map_err(|source| {
            ArmError::Kinematics {
                file: urdf_name.clone(),
                source,
            }
        })?;
        let srdf_name = srdf.display().to_string();
        let text = std::fs::read_to_string(srdf).map_err(|e| ArmError::Srdf {
            file: srdf_name.clone(),
            line: 0,
            message: e.to_string(),
        })?;
        Self::new(chain, &urdf_name, &text, &srdf_name)
    }

    /// A model from URDF and SRDF text; `urdf_name` and `srdf_name` are what
    /// errors call them.
    ///
    /// # Errors
    /// [`ArmError::Kinematics`] for a URDF the chain cannot be built from,
    /// [`ArmError::NoCollisionShape`] for a chain link without a shape,
    /// [`ArmError::Srdf`] or [`ArmError::UnknownLink`] for the SRDF.
    ///
    /// # Example
    /// ```
    /// use fieldtree_arm::RobotModel;
    /// let urdf = r#"<robot name="r">
    ///   <link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    ///   <link name="b"/>
    ///   <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    ///     <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    /// </robot>"#;
    /// let error = RobotModel::from_urdf_srdf_str(urdf, "r.urdf", "<robot/>", "r.srdf", None, None)
    ///     .unwrap_err();
    /// assert_eq!(error.to_string(), "r.urdf: link b has no collision shape");
    /// ```
    pub fn from_urdf_srdf_str(
        urdf: &str,
        urdf_name: &str,
        srdf: &str,
        srdf_name: &str,
        base_link: Option<&str>,
        tip_link: Option<&str>,
    ) -> Result<Self, ArmError> {
        let chain = Chain::from_urdf_str(urdf, base_link, tip_link, None).map_err(|source| {
            ArmError::Kinematics {
                file: urdf_name.to_string(),
                source,
            }
        })?;
        Self::new(chain, urdf_name, srdf, srdf_name)
    }

    fn new(chain: Chain, urdf_name: &str, srdf: &str, srdf_name: &str) -> Result<Self, ArmError> {
        let mut shapes = Vec::new();
        for (l, link) in chain.links().iter().enumerate() {
            if link.collision.is_empty() {
                return Err(ArmError::NoCollisionShape {
                    file: urdf_name.to_string(),
                    link: link.name.clone(),
                });
            }
            for kind in link_shapes(&link.collision) {
                shapes.push(LinkShape {
                    link: l,
                    carrier: link.parent_joint,
                    kind: transform(kind, &link.offset),
                });
            }
        }
        let index = |name: &str| chain.links().iter().position(|l| l.name == name);
        let mut disabled = Vec::new();
        for pair in srdf::disabled_pairs(srdf, srdf_name)? {
            let unknown = |attribute, link: &str| ArmError::UnknownLink {
                file: srdf_name.to_string(),
                line: pair.line,
                attribute,
                link: link.to_string(),
            };
            let a = index(&pair.link1).ok_or_else(|| unknown("link1", &pair.link1))?;
            let b = index(&pair.link2).ok_or_else(|| unknown("link2", &pair.link2))?;
            disabled.push((a.min(b), a.max(b)));
        }
        let n = chain.links().len();
        let mut checked = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                let rigid = chain.links()[a].parent_joint == chain.links()[b].parent_joint;
                if !rigid && !disabled.contains(&(a, b)) {
                    checked.push((a, b));
                }
            }
        }
        // One source for the robot's limits: the chain read them from the URDF.
        let limits = chain.joint_limits().clone();
        Ok(Self {
            chain,
            shapes,
            checked,
            disabled,
            limits,
        })
    }

    /// The kinematic chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Every collision shape, base link first.
    pub fn shapes(&self) -> &[LinkShape] {
        &self.shapes
    }

    /// The link pairs (indices into [`Chain::links`], lower first) whose
    /// contact is checked: every pair not disabled by the SRDF and not
    /// carried by the same joint.
    pub fn checked_pairs(&self) -> &[(usize, usize)] {
        &self.checked
    }

    /// The link pairs the SRDF disables.
    pub fn disabled_pairs(&self) -> &[(usize, usize)] {
        &self.disabled
    }

    /// The joint limits, as read from the URDF.
    pub fn limits(&self) -> &JointLimits {
        &self.limits
    }

    /// Name of link `index`.
    pub fn link_name(&self, index: usize) -> &str {
        &self.chain.links()[index].name
    }

    pub(crate) fn revolute_only(&self) -> Option<usize> {
        self.chain
            .joints()
            .iter()
            .position(|j| j.kind == JointKind::Prismatic)
    }
}
