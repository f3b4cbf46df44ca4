//! An arm's world as the planners see it: every obstacle for validity; the
//! obstacles the robot stands on left out of clearance and the field.

use fieldtree_arm::JointSpaceChecker;
use fieldtree_collision::World3;
use fieldtree_core::{
    Bounds, Clearance, MotionCheck, MotionValidity, PointValidity, PotentialField, Repulsion,
    RepulsiveField, StateSpace,
};

/// A 6-joint robot among obstacles, some of which may be *support*: the
/// table it is bolted to. Validity (point and motion) is against every
/// obstacle. Clearance and the repulsive field are against the others only:
/// the links next to the base keep the same few millimetres to the table
/// top at every configuration (the C5's link 1 stays 16 mm above it), so
/// counting the table would make every configuration "too close" and every
/// path's minimum clearance that constant.
#[derive(Debug, Clone)]
pub struct ArmWorld {
    checker: JointSpaceChecker<6>,
    field: Option<JointSpaceChecker<6>>,
    support: Vec<String>,
    tool_space: World3,
}

impl ArmWorld {
    /// `checker` holds every obstacle; `field`, when some are support, the
    /// same robot among the others (`support` names them); `tool_space` is
    /// every obstacle for a point (the tool) in the workspace.
    pub fn new(
        checker: JointSpaceChecker<6>,
        field: Option<JointSpaceChecker<6>>,
        support: Vec<String>,
        tool_space: World3,
    ) -> Self {
        Self {
            checker,
            field,
            support,
            tool_space,
        }
    }

    /// The obstacles as a world for the tool point (the chain's tip), in the
    /// robot's base frame, metres: where section 4.3's tool path is planned.
    pub fn tool_space(&self) -> &World3 {
        &self.tool_space
    }

    /// The checker against every obstacle (validity; the safety margins of
    /// the timing pipeline).
    pub fn checker(&self) -> &JointSpaceChecker<6> {
        &self.checker
    }

    /// The checker clearance and the field are measured with.
    pub fn field_checker(&self) -> &JointSpaceChecker<6> {
        self.field.as_ref().unwrap_or(&self.checker)
    }

    /// The obstacles left out of clearance and the field.
    pub fn support(&self) -> &[String] {
        &self.support
    }
}

impl StateSpace<6> for ArmWorld {
    fn bounds(&self) -> &Bounds<6> {
        self.checker.bounds()
    }
}

impl PointValidity<6> for ArmWorld {
    fn point_valid(&self, q: &[f64; 6]) -> bool {
        self.checker.point_valid(q)
    }
}

impl MotionValidity<6> for ArmWorld {
    fn motion_valid(&self, a: &[f64; 6], b: &[f64; 6]) -> bool {
        self.checker.motion_valid(a, b)
    }

    fn motion_check(&self) -> MotionCheck {
        self.checker.motion_check()
    }
}

impl Clearance<6> for ArmWorld {
    fn clearance(&self, q: &[f64; 6]) -> f64 {
        self.field_checker().clearance(q)
    }

    fn motion_clearance(&self, a: &[f64; 6], b: &[f64; 6]) -> f64 {
        self.field_checker().motion_clearance(a, b)
    }
}

impl PotentialField<6> for ArmWorld {
    fn repulsion(&self, q: &[f64; 6], field: &RepulsiveField) -> Repulsion<6> {
        self.field_checker().repulsion(q, field)
    }
}
