//! Validity seams: is a state free, is a straight motion free, how far from
//! collision is it. Split as OMPL splits `StateClearance, MotionValidity, PointValidity, PotentialField` from
//! `MotionValidator`, so an implementation provides only what it can answer
//! and a planner asks only for what it uses.

/// Whether a single state is usable: inside the space's bounds and free of
/// collision. Obstacles are closed sets: a state on a boundary is invalid.
pub trait PointValidity<const N: usize> {
    /// Whether `q` is valid.
    fn point_valid(&self, q: &[f64; N]) -> bool;
}

/// How a [`MotionValidity`] implementation reaches its answer, so a caller
/// (and a report) knows what a "valid" motion guarantees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionCheck {
    /// Every state of the motion is decided, without sampling: the answer is
    /// "free" exactly when the whole motion is free (analytic segment against
    /// convex shape, for example).
    Exact,
    /// Conservative: a motion reported free is free (proved, for example, by
    /// clearance bounds that cover the motion), but some free motions may be
    /// reported blocked. `how` says what the certificate is.
    Certified {
        /// The argument that makes a "free" answer sound.
        how: &'static str,
    },
}

/// Whether the straight motion between two states (as
/// [`StateSpace::interpolate`](crate::StateSpace::interpolate) traces it) is
/// free.
pub trait MotionValidity<const N: usize> {
    /// Whether every state of the motion from `a` to `b` is valid.
    fn motion_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool;

    /// Whether the answer is exact or certified, and how.
    fn motion_check(&self) -> MotionCheck;
}

/// Distance from collision, in the world's length unit.
pub trait Clearance<const N: usize> {
    /// Distance from `q` to the nearest obstacle (0 when inside one), or
    /// `+∞` with no obstacles. Bounds are not obstacles.
    fn clearance(&self, q: &[f64; N]) -> f64;

    /// The smallest clearance along the motion from `a` to `b` (0 when it
    /// touches an obstacle).
    fn motion_clearance(&self, a: &[f64; N], b: &[f64; N]) -> f64;
}
