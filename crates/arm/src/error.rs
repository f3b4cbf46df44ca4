//! Typed errors: every one names the file or field and carries the value.

use fieldtree_collision::WorldError;
use fieldtree_kinematics::KinematicsError;

/// Why a robot model, a checker or a configuration was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ArmError {
    /// The URDF could not be loaded as a chain.
    #[error("{file}: {source}")]
    Kinematics {
        /// The URDF file (or `<string>`).
        file: String,
        /// What the kinematics crate reported.
        source: KinematicsError,
    },
    /// A link of the chain has no `<collision>` element, so it could pass
    /// through anything.
    #[error("{file}: link {link} has no collision shape")]
    NoCollisionShape {
        /// The URDF file.
        file: String,
        /// The link.
        link: String,
    },
    /// The SRDF text is malformed.
    #[error("{file}:{line}: {message}")]
    Srdf {
        /// The SRDF file (or `<string>`).
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A `<disable_collisions>` names a link the chain does not have.
    #[error("{file}:{line}: disable_collisions {attribute}=\"{link}\": no such link in the chain")]
    UnknownLink {
        /// The SRDF file.
        file: String,
        /// 1-based line.
        line: usize,
        /// `link1` or `link2`.
        attribute: &'static str,
        /// The name given.
        link: String,
    },
    /// The robot has more joints, shapes or checked shape pairs than the
    /// fixed-size, allocation-free buffers hold.
    #[error("{what} = {value}: at most {max} supported")]
    TooLarge {
        /// What overflowed.
        what: &'static str,
        /// How many there are.
        value: usize,
        /// The limit.
        max: usize,
    },
    /// The checker's joint count `N` differs from the chain's.
    #[error("the chain has {dof} joints but the checker was built for {expected}")]
    JointCount {
        /// Joints of the chain.
        dof: usize,
        /// The checker's `N`.
        expected: usize,
    },
    /// A joint's position range is not finite, so it cannot bound a sampled
    /// state space.
    #[error("joint {joint}: {bound} limit = {value}: must be finite for a joint-space checker")]
    UnboundedJoint {
        /// The joint.
        joint: String,
        /// `lower` or `upper`.
        bound: &'static str,
        /// The value.
        value: f64,
    },
    /// A joint the certified motion bound does not cover (prismatic).
    #[error(
        "joint {joint} is {kind}: the joint-space checker supports revolute and continuous joints"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its kind.
        kind: &'static str,
    },
    /// The world spec did not build.
    #[error("world: {0}")]
    World(#[from] WorldError),
    /// An obstacle touches or overlaps a shape of the base, which never moves:
    /// every configuration would be in collision.
    #[error(
        "obstacle {obstacle} overlaps base shape {shape} of link {link} (distance {distance} m)"
    )]
    ObstacleOverlapsBase {
        /// The obstacle's name.
        obstacle: String,
        /// The base link.
        link: String,
        /// Index of the shape on that link.
        shape: usize,
        /// The distance found (0 when they overlap).
        distance: f64,
    },
    /// A configuration (a start or goal) is not usable; `problem` says why.
    #[error("{role} configuration {q:?}: {problem}")]
    InvalidConfiguration {
        /// `start`, `goal` or whatever the caller named it.
        role: String,
        /// The configuration.
        q: Vec<f64>,
        /// The first problem found.
        problem: Diagnosis,
    },
}

/// The first problem with a configuration, with names and values, from
/// [`crate::JointSpaceChecker::diagnose`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Diagnosis {
    /// A joint value is NaN or infinite.
    #[error("joint {joint} = {value} is not finite")]
    NotFinite {
        /// The joint.
        joint: String,
        /// Its value.
        value: f64,
    },
    /// A joint value is outside its position limits.
    #[error("joint {joint} = {value} rad is outside its {bound} limit {limit} rad")]
    OutsideLimits {
        /// The joint.
        joint: String,
        /// Its value.
        value: f64,
        /// `lower` or `upper`.
        bound: &'static str,
        /// The limit it passes.
        limit: f64,
    },
    /// A link touches an obstacle.
    #[error("link {link} touches obstacle {obstacle} (distance {distance} m)")]
    ObstacleContact {
        /// The link.
        link: String,
        /// The obstacle's name.
        obstacle: String,
        /// Signed shape distance (≤ 0).
        distance: f64,
    },
    /// Two links whose pair is checked touch.
    #[error("link {link_a} touches link {link_b} (distance {distance} m)")]
    SelfContact {
        /// The link nearer the base.
        link_a: String,
        /// The other link.
        link_b: String,
        /// Signed shape distance (≤ 0).
        distance: f64,
    },
}
