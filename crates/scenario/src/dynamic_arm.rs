//! The arm's part of a dynamic scenario: a 6-joint robot (the JAKA C5)
//! among fixed and moving boxes, planned in joint space with the arm's
//! certified checker against the obstacles of each window of time, and
//! [`audit_arm`], an independent dense check of the executed motion.
//!
//! The audit shares no code with what it checks (the arm crate's fused FK,
//! capsule kernels and motion certificate, the collision crate's moving
//! world and sweeps): its own forward kinematics (4×4 modified-DH matrices
//! from Table 4's numbers), each link's collision capsules as the URDF
//! writes them (a `<cylinder>` between two `<sphere>`s of its radius is
//! that capsule), its own segment–box distance (golden-section search of
//! a convex function of one variable), and the obstacles' shapes and
//! paths as the scenario file wrote them, moved by its own arithmetic.

use std::path::Path;

use fieldtree_arm::JointSpaceChecker;
use fieldtree_collision::{
    BoundsSpec3, MovableShape, MovingObstacleSpec3, MovingWorld3, MovingWorldSpec3, ObstacleSpec3,
    PointValidity, WorldSpec3,
};
use fieldtree_kinematics::{Chain, CollisionGeometry};
use fieldtree_planners::{DynamicRrt, Execution, ReplanningTree};
use serde::Deserialize;

use crate::error::FieldIssue;
use crate::schema::ProblemSpec;
use crate::world::{checked_joints, load_robot, parse, world_issue};

/// `[world]` of kind `arm` in a dynamic scenario: the static arm world's
/// fields (no `support`: a dynamic run measures no clearance) plus `moving`.
/// The fields are repeated rather than flattened from [`ArmWorldSpec`]
/// because serde's `flatten` ignores `deny_unknown_fields`, and a misspelt
/// key must stay an error; the robot is loaded by the same code.
///
/// [`ArmWorldSpec`]: crate::ArmWorldSpec
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicArmWorldSpec {
    /// The robot's URDF, relative to the scenario file's folder.
    pub robot: String,
    /// Its SRDF, same folder rule.
    pub srdf: String,
    /// The chain's first link; absent: the URDF's root.
    #[serde(default)]
    pub base_link: Option<String>,
    /// The chain's last link; absent: the URDF's only leaf.
    #[serde(default)]
    pub tip_link: Option<String>,
    /// The workspace, metres, base frame.
    pub bounds: BoundsSpec3,
    /// Obstacles that never move (the table among them).
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec3>,
    /// Obstacles on scripted paths: `[t, dx, dy, dz]` rows, seconds and metres.
    #[serde(default)]
    pub moving: Vec<MovingObstacleSpec3>,
}

/// A built arm world with moving obstacles, its start and goal, and the
/// audit's own reading of the robot.
#[derive(Debug)]
pub struct ArmDynamic {
    /// The world as written (the audit reads this, not the built world).
    pub spec: MovingWorldSpec3,
    /// The built moving world (the planner's side).
    pub world: MovingWorld3,
    /// The robot among the fixed obstacles; each window's checker is the
    /// same model among that window's obstacles.
    pub checker: JointSpaceChecker<6>,
    /// Start configuration, radians.
    pub start: [f64; 6],
    /// Goal configuration, radians.
    pub goal: [f64; 6],
    /// The audit's robot.
    pub audit: ArmAudit,
    /// The replanner's tree holding the goal alone (each run starts from a copy).
    pub(crate) tree: ReplanningTree<6>,
}

impl ArmDynamic {
    /// The checker for the window `[t0, t1]`: the robot among every
    /// position every obstacle takes in it.
    ///
    /// # Errors
    /// The arm crate's, should a swept shape not build.
    pub fn checker_over(
        &self,
        t0: f64,
        t1: f64,
    ) -> Result<JointSpaceChecker<6>, fieldtree_arm::ArmError> {
        JointSpaceChecker::new(self.checker.model().clone(), &self.world.spec_swept(t0, t1))
    }
}

fn shape_name(o: &ObstacleSpec3) -> String {
    o.label()
        .map_or_else(|| "(unlabelled)".to_owned(), |l| format!("{l:?}"))
}

/// Builds `[world]` of kind `arm` (without `kind`) and checks `[problem]`.
pub(crate) fn build(
    table: toml::Table,
    problem: &ProblemSpec,
    folder: &Path,
    planner: &DynamicRrt,
) -> Result<ArmDynamic, FieldIssue> {
    let spec: DynamicArmWorldSpec = parse(&table)?;
    let model = load_robot(
        folder,
        &spec.robot,
        &spec.srdf,
        spec.base_link.as_deref(),
        spec.tip_link.as_deref(),
    )?;
    let moving_spec = MovingWorldSpec3 {
        bounds: spec.bounds,
        obstacles: spec.obstacles.clone(),
        moving: spec.moving.clone(),
    };
    let world = moving_spec.build().map_err(world_issue)?;
    // The audit measures boxes; a hull would need a distance of its own.
    let hulls = spec
        .obstacles
        .iter()
        .enumerate()
        .map(|(k, o)| (format!("world.obstacles[{k}]"), o))
        .chain(
            spec.moving
                .iter()
                .enumerate()
                .map(|(i, m)| (format!("world.moving[{i}].obstacle"), &m.obstacle)),
        );
    for (field, o) in hulls {
        if matches!(o, ObstacleSpec3::ConvexHull { .. }) {
            return Err(FieldIssue::value(
                field,
                shape_name(o),
                "a dynamic arm scenario takes `box` and `oriented_box` obstacles (the audit measures boxes)",
            ));
        }
    }
    let fixed = WorldSpec3 {
        bounds: spec.bounds,
        obstacles: spec.obstacles.clone(),
    };
    let checker = JointSpaceChecker::<6>::new(model.clone(), &fixed)
        .map_err(|e| FieldIssue::value("world", "(robot and obstacles)", e.to_string()))?;
    let start = checked_joints("problem.start", &problem.start, &checker)?;
    if let Some(pose) = &problem.goal_pose {
        return Err(FieldIssue::value(
            "problem.goal_pose",
            format!("{pose:?}"),
            "a dynamic arm scenario takes the goal's joint values: give `problem.goal`",
        ));
    }
    let Some(goal) = &problem.goal else {
        return Err(FieldIssue::value(
            "problem.goal",
            "(missing)",
            "give the goal's joint values",
        ));
    };
    let goal = checked_joints("problem.goal", goal, &checker)?;
    // Each moving obstacle alone: over its whole path it must keep off the
    // links fixed to the base (which cannot step aside; the arm's checker
    // refuses such a world), and at t = 0 it must not sit on the robot.
    for (i, (shape, path)) in world.moving().iter().enumerate() {
        let field = format!("world.moving[{i}].obstacle");
        let offsets = path.window(0.0, path.times()[path.times().len() - 1]);
        let pieces: Vec<ObstacleSpec3> = if offsets.len() == 1 {
            vec![shape.translated(&offsets[0])]
        } else {
            offsets
                .windows(2)
                .map(|w| shape.swept(&w[0], &w[1]))
                .collect()
        };
        let sweep = WorldSpec3 {
            bounds: spec.bounds,
            obstacles: pieces,
        };
        JointSpaceChecker::<6>::new(model.clone(), &sweep).map_err(|e| {
            FieldIssue::value(
                &field,
                shape_name(shape),
                format!("its path sweeps into the robot's base: {e}"),
            )
        })?;
        let at_zero = WorldSpec3 {
            bounds: spec.bounds,
            obstacles: vec![shape.translated(&path.offset_at(0.0))],
        };
        let alone = JointSpaceChecker::<6>::new(model.clone(), &at_zero)
            .map_err(|e| FieldIssue::value(&field, shape_name(shape), e.to_string()))?;
        if !alone.point_valid(&start) {
            let why = alone
                .check_configuration("problem.start", &start)
                .err()
                .map_or_else(String::new, |e| format!(" ({e})"));
            return Err(FieldIssue::value(
                &field,
                shape_name(shape),
                format!("starts on the robot: it touches the arm at problem.start at t = 0{why}"),
            ));
        }
    }
    // The audit reads the same file on its own (load_robot found it).
    let audit = ArmAudit::from_urdf(
        &folder.join(&spec.robot),
        spec.base_link.as_deref(),
        spec.tip_link.as_deref(),
    )
    .map_err(|reason| FieldIssue::value("world.robot", format!("{:?}", spec.robot), reason))?;
    Ok(ArmDynamic {
        spec: moving_spec,
        world,
        checker,
        start,
        goal,
        audit,
        tree: crate::dynamic::goal_tree(planner, goal)?,
    })
}

type V3 = [f64; 3];
type M4 = [[f64; 4]; 4];

/// The robot as the audit reads it: Table 4's modified-DH rows for its own
/// FK, and each link's capsules (in the link frame) from the URDF.
#[derive(Debug, Clone)]
pub struct ArmAudit {
    /// `(α(i−1), a(i−1), d_i, θ offset)` per joint.
    dh: [(f64, f64, f64, f64); 6],
    /// Per chain link: the joint it moves with, its offset from that
    /// joint's frame, its capsules `(p0, p1, r)` in its own frame.
    links: Vec<AuditLink>,
    /// Joint limits `(lower, upper)`.
    limits: [(f64, f64); 6],
}

#[derive(Debug, Clone)]
struct AuditLink {
    name: String,
    joint: Option<usize>,
    offset: M4,
    capsules: Vec<(V3, V3, f64)>,
}

fn matrix_of(iso: &nalgebra::Isometry3<f64>) -> M4 {
    let h = iso.to_homogeneous();
    std::array::from_fn(|i| std::array::from_fn(|j| h[(i, j)]))
}

fn mul(a: &M4, b: &M4) -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

fn apply(m: &M4, p: &V3) -> V3 {
    std::array::from_fn(|i| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3])
}

const IDENTITY: M4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// Craig's link transform: `Rx(α) Tx(a) Rz(θ) Tz(d)`.
fn craig(alpha: f64, a: f64, theta: f64, d: f64) -> M4 {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    [
        [ct, -st, 0.0, a],
        [st * ca, ct * ca, -sa, -sa * d],
        [st * sa, ct * sa, ca, ca * d],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

impl ArmAudit {
    /// Reads the URDF's collision elements and checks that the audit's own
    /// FK (the C5's Table 4) places every link frame where the URDF does.
    ///
    /// # Errors
    /// A sentence: the URDF does not load, a collision element the audit
    /// cannot measure (a box or a mesh), or a robot that is not the C5.
    pub fn from_urdf(
        urdf: &Path,
        base_link: Option<&str>,
        tip_link: Option<&str>,
    ) -> Result<Self, String> {
        let chain = Chain::from_urdf_file(urdf, base_link, tip_link).map_err(|e| e.to_string())?;
        if chain.dof() != 6 {
            return Err(format!(
                "the arm audit computes the JAKA C5's FK (Table 4); this chain has {} joints",
                chain.dof()
            ));
        }
        let rows = fieldtree_kinematics::jaka_c5::table4_rows();
        let dh =
            std::array::from_fn(|i| (rows[i].alpha, rows[i].a, rows[i].d, rows[i].theta_offset));
        let mut links = Vec::new();
        for link in chain.links() {
            let mut capsules = Vec::new();
            for shape in &link.collision {
                let origin = matrix_of(&shape.origin);
                let along = |h: f64| apply(&origin, &[0.0, 0.0, h]);
                match &shape.geometry {
                    CollisionGeometry::Sphere { radius } => {
                        capsules.push((along(0.0), along(0.0), *radius));
                    }
                    // A cylinder is inside the capsule of its axis and
                    // radius, and equal to it with the end spheres the C5's
                    // URDF writes beside it; alone (the base disc) the
                    // capsule is larger than the shape: a conservative audit.
                    CollisionGeometry::Cylinder { radius, length }
                    | CollisionGeometry::Capsule { radius, length } => {
                        capsules.push((along(-0.5 * length), along(0.5 * length), *radius));
                    }
                    CollisionGeometry::Box { .. } | CollisionGeometry::ConvexMesh { .. } => {
                        return Err(format!(
                            "link {}: the arm audit measures spheres, cylinders and capsules only",
                            link.name
                        ));
                    }
                }
            }
            links.push(AuditLink {
                name: link.name.clone(),
                joint: link.parent_joint,
                offset: matrix_of(&link.offset),
                capsules,
            });
        }
        let limits = std::array::from_fn(|i| {
            let l = chain.joint_limits().joints()[i];
            (l.lower, l.upper)
        });
        let audit = Self { dh, links, limits };
        // The audit's FK against the URDF's, link by link, at spread-out
        // configurations.
        let mut frames = chain.new_frames();
        for k in 0..16 {
            let q: [f64; 6] = std::array::from_fn(|i| {
                let (lo, hi) = audit.limits[i];
                let s = ((k * 7 + i * 3) % 16) as f64 / 15.0;
                lo.max(-4.0) + s * (hi.min(4.0) - lo.max(-4.0))
            });
            chain
                .forward_kinematics(&q, &mut frames)
                .map_err(|e| e.to_string())?;
            let ours = audit.link_frames(&q);
            for (l, (theirs, ours)) in frames.links().iter().zip(&ours).enumerate() {
                let theirs = matrix_of(theirs);
                let gap = (0..3)
                    .flat_map(|i| (0..4).map(move |j| (i, j)))
                    .map(|(i, j)| (theirs[i][j] - ours[i][j]).abs())
                    .fold(0.0, f64::max);
                if gap > 1e-9 {
                    return Err(format!(
                        "the arm audit computes the JAKA C5's FK from Table 4, and link {} is {gap:.3e} away from where this URDF puts it: the audit knows the C5 only",
                        audit.links[l].name
                    ));
                }
            }
        }
        Ok(audit)
    }

    /// Every link frame at `q`, in the chain's link order.
    fn link_frames(&self, q: &[f64; 6]) -> Vec<M4> {
        let mut joint = [IDENTITY; 6];
        let mut at = IDENTITY;
        for (i, (alpha, a, d, offset)) in self.dh.iter().enumerate() {
            at = mul(&at, &craig(*alpha, *a, q[i] + offset, *d));
            joint[i] = at;
        }
        self.links
            .iter()
            .map(|l| match l.joint {
                None => l.offset,
                Some(j) => mul(&joint[j], &l.offset),
            })
            .collect()
    }
}

/// Where the audit found the robot in an obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmHit {
    /// Simulated time, seconds.
    pub time: f64,
    /// The configuration then.
    pub q: [f64; 6],
    /// What touched what (`link3 in "slider"`, or a joint outside its limits).
    pub what: String,
}

/// A box as the audit measures it: centre, axes (columns of its rotation),
/// half sizes.
struct AuditBox {
    centre: V3,
    axes: [V3; 3],
    half: V3,
}

fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl AuditBox {
    /// The box as written, moved by `d`.
    fn of(o: &ObstacleSpec3, d: &V3) -> Self {
        match o {
            ObstacleSpec3::Box { min, max, .. } => Self {
                centre: std::array::from_fn(|k| 0.5 * (min[k] + max[k]) + d[k]),
                axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                half: std::array::from_fn(|k| 0.5 * (max[k] - min[k])),
            },
            ObstacleSpec3::OrientedBox {
                center,
                size,
                rpy_deg,
                ..
            } => {
                // R = Rz(yaw) Ry(pitch) Rx(roll), fixed-axis roll-pitch-yaw.
                let [r, p, y] = rpy_deg.map(f64::to_radians);
                let (sr, cr) = r.sin_cos();
                let (sp, cp) = p.sin_cos();
                let (sy, cy) = y.sin_cos();
                let m = [
                    [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                    [-sp, cp * sr, cp * cr],
                ];
                Self {
                    centre: std::array::from_fn(|k| center[k] + d[k]),
                    axes: std::array::from_fn(|c| [m[0][c], m[1][c], m[2][c]]),
                    half: std::array::from_fn(|k| 0.5 * size[k]),
                }
            }
            // Refused when the file is loaded; measured by its points'
            // bounding box should one come here (conservative).
            ObstacleSpec3::ConvexHull { points, .. } => {
                let lo: V3 = std::array::from_fn(|k| {
                    points.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min)
                });
                let hi: V3 = std::array::from_fn(|k| {
                    points
                        .iter()
                        .map(|p| p[k])
                        .fold(f64::NEG_INFINITY, f64::max)
                });
                Self::of(
                    &ObstacleSpec3::Box {
                        min: lo,
                        max: hi,
                        label: None,
                    },
                    d,
                )
            }
        }
    }

    fn point_distance(&self, p: &V3) -> f64 {
        let rel: V3 = std::array::from_fn(|k| p[k] - self.centre[k]);
        let mut s = 0.0;
        for k in 0..3 {
            let e = (dot(&rel, &self.axes[k]).abs() - self.half[k]).max(0.0);
            s += e * e;
        }
        s.sqrt()
    }

    /// Whether the capsule `(a, b, r)` touches the box (distance ≤ r).
    fn touches(&self, a: &V3, b: &V3, r: f64) -> bool {
        let mid: V3 = std::array::from_fn(|k| 0.5 * (a[k] + b[k]));
        let half_length = 0.5 * (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
        // Every point of the segment is within half its length of the middle.
        if self.point_distance(&mid) - half_length > r {
            return false;
        }
        let at = |t: f64| -> V3 { std::array::from_fn(|k| a[k] + t * (b[k] - a[k])) };
        // The distance from a point moving on a line to a convex set is
        // convex in the parameter: golden-section search finds its minimum.
        let f = |t: f64| self.point_distance(&at(t));
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (0.0, 1.0);
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..60 {
            if f1 < f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = f(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = f(x2);
            }
        }
        f1.min(f2).min(f(0.0)).min(f(1.0)) <= r
    }
}

/// The offset a path as written gives at time `t`, by its own arithmetic.
fn written_offset3(rows: &[Vec<f64>], repeat: bool, t: f64) -> V3 {
    let last = rows[rows.len() - 1][0];
    let t = if repeat && last > 0.0 {
        t - last * (t / last).floor()
    } else {
        t.clamp(0.0, last)
    };
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if t >= a[0] && t <= b[0] {
            let s = (t - a[0]) / (b[0] - a[0]);
            return std::array::from_fn(|k| a[k + 1] + s * (b[k + 1] - a[k + 1]));
        }
    }
    let r = &rows[rows.len() - 1];
    [r[1], r[2], r[3]]
}

/// The first instant, at every `step` seconds and at every waypoint of the
/// motion, that the robot is outside its joint limits or a link touches an
/// obstacle at its position then; `None` when it never is.
///
/// Links fixed to the base are checked against the moving obstacles only:
/// against a fixed obstacle their distance never changes (the arm's checker
/// refuses a world where it is zero). Between two samples a joint moves at
/// most the robot's speed times `step`, an obstacle its own speed times
/// `step`.
pub fn audit_arm(
    audit: &ArmAudit,
    spec: &MovingWorldSpec3,
    execution: &Execution<6>,
    step: f64,
) -> Option<ArmHit> {
    let end = execution.end_time();
    let count = (end / step).ceil() as usize;
    let samples = (0..=count)
        .map(|k| (k as f64 * step).min(end))
        .chain(execution.motion.iter().map(|m| m.0));
    let fixed: Vec<(String, AuditBox)> = spec
        .obstacles
        .iter()
        .map(|o| (shape_name(o), AuditBox::of(o, &[0.0; 3])))
        .collect();
    let mut first: Option<ArmHit> = None;
    for t in samples {
        if first.as_ref().is_some_and(|h| h.time <= t) {
            continue;
        }
        let q = execution.state_at(t);
        let hit = |what: String| ArmHit { time: t, q, what };
        if let Some(j) = (0..6).find(|&j| {
            let (lo, hi) = audit.limits[j];
            !(q[j] >= lo && q[j] <= hi)
        }) {
            first = Some(hit(format!("joint {} outside its limits", j + 1)));
            continue;
        }
        let moving: Vec<(String, AuditBox)> = spec
            .moving
            .iter()
            .map(|m| {
                let d = written_offset3(&m.path, m.repeat, t);
                (shape_name(&m.obstacle), AuditBox::of(&m.obstacle, &d))
            })
            .collect();
        let frames = audit.link_frames(&q);
        'links: for (link, frame) in audit.links.iter().zip(&frames) {
            let boxes = moving
                .iter()
                .chain(fixed.iter().filter(|_| link.joint.is_some()));
            for (name, b) in boxes {
                for (p0, p1, r) in &link.capsules {
                    if b.touches(&apply(frame, p0), &apply(frame, p1), *r) {
                        first = Some(hit(format!("{} in {name}", link.name)));
                        break 'links;
                    }
                }
            }
        }
    }
    first
}

#[cfg(test)]
mod tests {
    use super::*;

    fn audit() -> ArmAudit {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/jaka_c5.urdf");
        ArmAudit::from_urdf(Path::new(urdf), Some("base_link"), Some("link6")).unwrap()
    }

    #[test]
    fn the_audits_fk_agrees_with_the_c5s_and_its_capsules_are_the_urdfs() {
        let a = audit();
        assert_eq!(a.links.len(), 7);
        // The base disc, the cable boss (cylinder + two spheres), then the
        // moving links' capsules.
        assert!(a.links[1..].iter().all(|l| !l.capsules.is_empty()));
        let flange = fieldtree_kinematics::jaka_c5::chain()
            .tip_pose(&[0.3, 1.2, -0.7, 0.5, 1.1, -2.0])
            .unwrap();
        let ours = a.link_frames(&[0.3, 1.2, -0.7, 0.5, 1.1, -2.0])[6];
        let t = flange.translation.vector;
        assert!(
            (ours[0][3] - t.x).abs() + (ours[1][3] - t.y).abs() + (ours[2][3] - t.z).abs() < 1e-12
        );
    }

    #[test]
    fn a_box_swung_into_sees_the_link_and_a_far_box_sees_nothing() {
        let a = audit();
        // Stretched out along x at the zero pose: the forearm passes over
        // x ≈ 0.6 at the shoulder's height.
        let motion = Execution {
            motion: vec![(0.0, [0.0; 6]), (1.0, [0.0; 6])],
            plans: Vec::new(),
            arrival: None,
            travelled: 0.0,
        };
        let spec = |z: f64| -> MovingWorldSpec3 {
            toml::from_str(&format!(
                r#"
                bounds = {{ min = [-1.5, -1.5, -0.1], max = [1.5, 1.5, 1.5] }}
                [[moving]]
                obstacle = {{ shape = "box", label = "slider", min = [0.55, -0.6, {z}], max = [0.65, -0.4, {}] }}
                path = [[0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 1.0, 0.0]]
                "#,
                z + 0.1
            ))
            .unwrap()
        };
        // The slider reaches y = 0 (its far side) at t = 0.4 s, then crosses
        // the arm; at 1 m up it passes far above.
        let hit = audit_arm(&a, &spec(0.1), &motion, 1e-3).expect("the slider hits the arm");
        assert!(hit.what.ends_with("in \"slider\""), "{hit:?}");
        assert!(hit.time > 0.2 && hit.time < 0.45, "{hit:?}");
        assert_eq!(audit_arm(&a, &spec(1.0), &motion, 1e-3), None);
    }

    #[test]
    fn an_oriented_box_is_measured_turned() {
        // A thin plate turned 45° about z: a point on its diagonal is inside,
        // one at its unturned corner is not.
        let plate = ObstacleSpec3::OrientedBox {
            center: [0.0; 3],
            size: [1.0, 0.1, 0.1],
            rpy_deg: [0.0, 0.0, 45.0],
            label: None,
        };
        let b = AuditBox::of(&plate, &[0.0; 3]);
        let s = 0.45 / 2f64.sqrt();
        assert!(b.point_distance(&[s, s, 0.0]) == 0.0);
        assert!(b.point_distance(&[0.45, 0.0, 0.0]) > 0.2);
        assert!(b.touches(&[s, s, 1.0], &[s, s, -1.0], 0.0));
        assert!(!b.touches(&[0.45, -0.2, 0.0], &[0.45, 0.2, 0.0], 0.01));
    }
}
