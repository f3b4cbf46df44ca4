//! World kinds: what `[world]` describes, built and checked once.

use std::fmt;
use std::path::{Path, PathBuf};

use fieldtree_arm::{JointSpaceChecker, RobotModel};
use fieldtree_collision::{
    BoundsSpec3, ObstacleSpec3, PointValidity, StateSpace, World2, World3, WorldSpec2,
};
use fieldtree_collision::{WorldError, WorldSpec3};
use serde::Deserialize;
use serde::de::DeserializeOwned;

use crate::arm_world::ArmWorld;
use crate::error::FieldIssue;
use crate::schema::ProblemSpec;

/// What `world.kind` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WorldKind {
    /// A point in a 2-D map of convex polygons (the paper's section 3).
    Plane,
    /// A point in 3-D among boxes and convex hulls.
    Space,
    /// A robot arm from a URDF in robots/, obstacles in its base frame.
    Arm,
}

impl WorldKind {
    /// Every kind, in the order errors list them.
    pub const ALL: [WorldKind; 3] = [Self::Plane, Self::Space, Self::Arm];

    /// The name scenario files use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Plane => "plane",
            Self::Space => "space",
            Self::Arm => "arm",
        }
    }
}

impl fmt::Display for WorldKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// `[world]` of kind `arm`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmWorldSpec {
    /// The robot's URDF, relative to the scenario file's folder.
    pub robot: String,
    /// Its SRDF (the link pairs whose contact is not checked), same folder rule.
    pub srdf: String,
    /// The chain's first link; absent: the URDF's root.
    #[serde(default)]
    pub base_link: Option<String>,
    /// The chain's last link; absent: the URDF's only leaf.
    #[serde(default)]
    pub tip_link: Option<String>,
    /// The workspace the obstacles live in, metres, base frame.
    pub bounds: BoundsSpec3,
    /// Obstacles in the robot's base frame, metres (the table among them).
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec3>,
    /// Labels of the obstacles the robot stands on (the table): checked
    /// for collision like any other, left out of clearance and the
    /// repulsive field (see [`ArmWorld`]).
    #[serde(default)]
    pub support: Vec<String>,
}

/// A built, checked world with its start and goal.
#[derive(Debug, Clone)]
pub enum BuiltWorld {
    /// `kind = "plane"`.
    Plane {
        /// The map.
        world: World2,
        /// Start.
        start: [f64; 2],
        /// Goal.
        goal: [f64; 2],
    },
    /// `kind = "space"`.
    Space {
        /// The workspace.
        world: World3,
        /// Start.
        start: [f64; 3],
        /// Goal.
        goal: [f64; 3],
    },
    /// `kind = "arm"`: a 6-joint robot's joint space among obstacles.
    Arm {
        /// The robot among its obstacles.
        world: Box<ArmWorld>,
        /// Start configuration, radians.
        start: [f64; 6],
        /// Goal configuration, radians.
        goal: [f64; 6],
    },
}

impl BuiltWorld {
    /// Which kind.
    pub fn kind(&self) -> WorldKind {
        match self {
            Self::Plane { .. } => WorldKind::Plane,
            Self::Space { .. } => WorldKind::Space,
            Self::Arm { .. } => WorldKind::Arm,
        }
    }
}

pub(crate) fn parse<T: DeserializeOwned>(table: &toml::Table) -> Result<T, FieldIssue> {
    toml::Value::Table(table.clone())
        .try_into()
        .map_err(|e: toml::de::Error| FieldIssue::Schema {
            table: "world".into(),
            message: e.message().trim_end().to_owned(),
        })
}

pub(crate) fn world_issue(e: WorldError) -> FieldIssue {
    let e = e.within("world");
    FieldIssue::value(e.field, e.value, e.reason)
}

/// The robot of an arm world: its URDF and SRDF resolved against `folder`
/// (the scenario file's), each error naming `world.robot` or `world.srdf`.
pub(crate) fn load_robot(
    folder: &Path,
    robot: &str,
    srdf: &str,
    base_link: Option<&str>,
    tip_link: Option<&str>,
) -> Result<RobotModel, FieldIssue> {
    let urdf = existing_file(folder, "world.robot", robot)?;
    let srdf_path = existing_file(folder, "world.srdf", srdf)?;
    RobotModel::from_files(&urdf, &srdf_path, base_link, tip_link)
        .map_err(|e| FieldIssue::value("world.robot", format!("{robot:?}"), e.to_string()))
}

/// `name` resolved against `folder`, if it is a file.
fn existing_file(folder: &Path, field: &str, name: &str) -> Result<PathBuf, FieldIssue> {
    let path = folder.join(name);
    if !path.is_file() {
        return Err(FieldIssue::value(
            field,
            format!("{name:?}"),
            format!("no such file ({})", path.display()),
        ));
    }
    Ok(path)
}

/// Builds `[world]` and checks `[problem]` against it. A robot's files are
/// resolved against `folder` (the scenario file's).
pub(crate) fn build(
    table: &toml::Table,
    problem: &ProblemSpec,
    folder: &Path,
) -> Result<BuiltWorld, FieldIssue> {
    let mut rest = table.clone();
    let kind = match rest.remove("kind") {
        None => {
            return Err(FieldIssue::value(
                "world.kind",
                "(missing)",
                "say which kind of world: \"plane\", \"space\" or \"arm\"",
            ));
        }
        Some(toml::Value::String(s)) => WorldKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                FieldIssue::value(
                    "world.kind",
                    format!("{s:?}"),
                    "unknown world kind: expected \"plane\", \"space\" or \"arm\"",
                )
            })?,
        Some(other) => {
            return Err(FieldIssue::value(
                "world.kind",
                other,
                "must be a string: \"plane\", \"space\" or \"arm\"",
            ));
        }
    };
    match kind {
        WorldKind::Plane => {
            let world = parse::<WorldSpec2>(&rest)?.build().map_err(world_issue)?;
            let (start, goal) = endpoints::<2, _>(problem, &world)?;
            Ok(BuiltWorld::Plane { world, start, goal })
        }
        WorldKind::Space => {
            let world = parse::<WorldSpec3>(&rest)?.build().map_err(world_issue)?;
            let (start, goal) = endpoints::<3, _>(problem, &world)?;
            Ok(BuiltWorld::Space { world, start, goal })
        }
        WorldKind::Arm => {
            let spec: ArmWorldSpec = parse(&rest)?;
            let model = load_robot(
                folder,
                &spec.robot,
                &spec.srdf,
                spec.base_link.as_deref(),
                spec.tip_link.as_deref(),
            )?;
            for (k, name) in spec.support.iter().enumerate() {
                if !spec
                    .obstacles
                    .iter()
                    .any(|o| o.label() == Some(name.as_str()))
                {
                    return Err(FieldIssue::value(
                        format!("world.support[{k}]"),
                        format!("{name:?}"),
                        "names no obstacle: give the `label` of one of world.obstacles",
                    ));
                }
                if spec.support[..k].contains(name) {
                    return Err(FieldIssue::value(
                        format!("world.support[{k}]"),
                        format!("{name:?}"),
                        "named twice",
                    ));
                }
            }
            let field_obstacles = WorldSpec3 {
                bounds: spec.bounds,
                obstacles: spec
                    .obstacles
                    .iter()
                    .filter(|o| {
                        !o.label()
                            .is_some_and(|l| spec.support.iter().any(|s| s == l))
                    })
                    .cloned()
                    .collect(),
            };
            let obstacles = WorldSpec3 {
                bounds: spec.bounds,
                obstacles: spec.obstacles,
            };
            // Checks the obstacles' shapes first, so their errors name the field.
            let tool_space = obstacles.build().map_err(world_issue)?;
            let arm = |obstacles: &WorldSpec3| {
                JointSpaceChecker::<6>::new(model.clone(), obstacles)
                    .map_err(|e| FieldIssue::value("world", "(robot and obstacles)", e.to_string()))
            };
            let checker = arm(&obstacles)?;
            let field = match spec.support.is_empty() {
                true => None,
                false => Some(arm(&field_obstacles)?),
            };
            let (start, goal) = configurations(problem, &checker)?;
            Ok(BuiltWorld::Arm {
                world: Box::new(ArmWorld::new(checker, field, spec.support, tool_space)),
                start,
                goal,
            })
        }
    }
}

/// Start and goal of an arm: six finite joint values each, inside the
/// joint limits and free of collision (the error names the joint and bound,
/// or the link and what it touches).
fn configurations(
    problem: &ProblemSpec,
    checker: &JointSpaceChecker<6>,
) -> Result<([f64; 6], [f64; 6]), FieldIssue> {
    let goal = match (&problem.goal, &problem.goal_pose) {
        (Some(_), Some(_)) => {
            return Err(FieldIssue::value(
                "problem.goal_pose",
                "(with problem.goal)",
                "give the goal once: joint values (`goal`) or a tool pose (`goal_pose`)",
            ));
        }
        (None, None) => {
            return Err(FieldIssue::value(
                "problem.goal",
                "(missing)",
                "give the goal's joint values, or `goal_pose` for a tool pose solved by IK",
            ));
        }
        (Some(goal), None) => goal.clone(),
        (None, Some(pose)) => {
            let start = checked_joints("problem.start", &problem.start, checker)?;
            goal_configuration(pose, &start, checker)?.to_vec()
        }
    };
    let goal = &goal;
    Ok((
        checked_joints("problem.start", &problem.start, checker)?,
        checked_joints("problem.goal", goal, checker)?,
    ))
}

/// Six joint values, within the limits and free of collision.
pub(crate) fn checked_joints(
    field: &str,
    q: &[f64],
    checker: &JointSpaceChecker<6>,
) -> Result<[f64; 6], FieldIssue> {
    let value = format!("{q:?}");
    if q.len() != 6 {
        return Err(FieldIssue::value(
            field,
            value,
            format!("expected 6 joint values, found {}", q.len()),
        ));
    }
    let q: [f64; 6] = std::array::from_fn(|i| q[i]);
    checker
        .check_configuration(field, &q)
        .map_err(|e| FieldIssue::value(field, &value, e.to_string()))?;
    Ok(q)
}

/// How close, metres and radians, a configuration's tool pose must come to
/// a target to count as solving it (the analytical solver reaches 1e-12).
const POSE_TOLERANCE: f64 = 1e-6;

/// Whether `q`, within `chain`'s limits, puts its tip on `target` (within
/// [`POSE_TOLERANCE`]): every IK answer is verified this way, since the
/// analytical solver is the C5's and the chain may be another robot's.
pub(crate) fn reaches_pose(
    chain: &fieldtree_kinematics::Chain,
    q: &[f64; 6],
    target: &nalgebra::Isometry3<f64>,
) -> bool {
    chain.tip_pose(q).is_ok_and(|p| {
        (p.translation.vector - target.translation.vector).norm() <= POSE_TOLERANCE
            && p.rotation.angle_to(&target.rotation) <= POSE_TOLERANCE
    })
}

/// The goal configuration for a tool pose: of the IK solutions within the
/// joint limits and free of collision, the one nearest `start` (Euclidean
/// over the joints, each joint's whole-turn representative nearest the
/// start's). The C5's analytical solver gives every branch; a robot it does
/// not fit gets the numerical solver, from the start and then from seeded
/// random configurations.
fn goal_configuration(
    pose: &crate::schema::PoseSpec,
    start: &[f64; 6],
    checker: &JointSpaceChecker<6>,
) -> Result<[f64; 6], FieldIssue> {
    use fieldtree_kinematics::analytical::C5Solver;
    use fieldtree_kinematics::numerical::{NumericalIk, NumericalIkOptions};
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};
    use rand::SeedableRng;

    for (field, v) in [
        ("problem.goal_pose.position", &pose.position),
        ("problem.goal_pose.rpy", &pose.rpy),
    ] {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(FieldIssue::value(
                field,
                format!("{v:?}"),
                "every value must be a finite number",
            ));
        }
    }
    let [x, y, z] = pose.position;
    let [roll, pitch, yaw] = pose.rpy;
    let target = Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    );
    let value = format!("position {:?}, rpy {:?}", pose.position, pose.rpy);
    let chain = checker.model().chain();
    let reaches = |q: &[f64; 6]| reaches_pose(chain, q, &target);
    let mut candidates: Vec<[f64; 6]> = Vec::new();
    let solver = C5Solver::jaka_c5();
    let analytical = solver.solve(&target);
    if let Ok(all) = &analytical {
        candidates.extend(all.iter().copied());
    }
    if let Ok(q) = solver.solve_nearest(&target, start) {
        candidates.push(q);
    }
    candidates.retain(|q| reaches(q));
    if candidates.is_empty() {
        let mut ik = NumericalIk::new(chain, NumericalIkOptions::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        match ik.solve(chain, &target, start, &mut rng) {
            Ok(solution) => {
                let q: [f64; 6] = std::array::from_fn(|i| solution.joints[i]);
                if reaches(&q) {
                    candidates.push(q);
                }
            }
            Err(e) => {
                let why = match &analytical {
                    Err(a) => format!("out of reach ({a}; numerical IK: {e})"),
                    Ok(_) => format!("out of reach (numerical IK: {e})"),
                };
                return Err(FieldIssue::value("problem.goal_pose", value, why));
            }
        }
    }
    let distance = |q: &[f64; 6]| fieldtree_core::vector::distance(q, start);
    candidates.sort_by(|a, b| distance(a).total_cmp(&distance(b)));
    let mut first_refusal = None;
    for q in &candidates {
        match checker.check_configuration("problem.goal_pose", q) {
            Ok(()) => return Ok(*q),
            Err(e) => {
                first_refusal.get_or_insert_with(|| e.to_string());
            }
        }
    }
    Err(FieldIssue::value(
        "problem.goal_pose",
        value,
        match first_refusal {
            Some(why) => format!(
                "no IK solution is free of collision ({} tried; the nearest to the start, {why})",
                candidates.len()
            ),
            None => "no IK solution within the joint limits".to_owned(),
        },
    ))
}

/// Start and goal of a point world: `N` finite coordinates each, in the
/// bounds and outside every obstacle.
fn endpoints<const N: usize, W>(
    problem: &ProblemSpec,
    world: &fieldtree_collision::World<N, W>,
) -> Result<([f64; N], [f64; N]), FieldIssue>
where
    W: fieldtree_collision::ConvexObstacle<N>,
{
    if let Some(pose) = &problem.goal_pose {
        return Err(FieldIssue::value(
            "problem.goal_pose",
            format!("{pose:?}"),
            "a goal pose needs an arm world; give `problem.goal` as coordinates",
        ));
    }
    let Some(goal) = &problem.goal else {
        return Err(FieldIssue::value(
            "problem.goal",
            "(missing)",
            "give the goal's coordinates",
        ));
    };
    let mut out = [[0.0; N]; 2];
    for (k, (field, q)) in [("problem.start", &problem.start), ("problem.goal", goal)]
        .into_iter()
        .enumerate()
    {
        let value = format!("{q:?}");
        if q.len() != N {
            return Err(FieldIssue::value(
                field,
                value,
                format!("expected {N} coordinates, found {}", q.len()),
            ));
        }
        let q: [f64; N] = std::array::from_fn(|i| q[i]);
        if !q.iter().all(|x| x.is_finite()) {
            return Err(FieldIssue::value(
                field,
                value,
                "every coordinate must be a finite number",
            ));
        }
        if !world.bounds().contains(&q) {
            return Err(FieldIssue::value(field, value, "outside world.bounds"));
        }
        if !world.point_valid(&q) {
            let id = world.obstacle_at(&q).unwrap_or(0);
            let reason = format!("inside obstacle {}", world.obstacle_names()[id]);
            return Err(FieldIssue::value(field, value, reason));
        }
        out[k] = q;
    }
    Ok((out[0], out[1]))
}
