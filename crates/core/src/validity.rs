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

    /// How many of the consecutive motions `chain[0] → chain[1]`,
    /// `chain[1] → chain[2]`, … are valid before the first that is not
    /// (`chain.len() − 1` when all are; 0 for fewer than two states): each
    /// answer is [`motion_valid`](Self::motion_valid)'s for that motion.
    ///
    /// RRT-Connect's CONNECT asks this of its steps toward a target. The
    /// default asks `motion_valid` of each in turn and stops at the first
    /// invalid one; a checker that certifies motions from certificates at
    /// their end states may check each state of the chain once instead of
    /// once for each of the two motions that meet there.
    fn valid_prefix(&self, chain: &[[f64; N]]) -> usize {
        chain
            .windows(2)
            .take_while(|w| self.motion_valid(&w[0], &w[1]))
            .count()
    }

    /// How many motions a caller stepping toward a target should ask of
    /// [`valid_prefix`](Self::valid_prefix) at once. 1 (the default) for a
    /// checker that gains nothing from chains: the steps beyond a blocked
    /// one are work thrown away, since each is steered from the one before.
    fn chain_steps(&self) -> usize {
        1
    }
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

#[cfg(test)]
mod tests {
    use super::{MotionCheck, MotionValidity};
    use std::cell::Cell;

    /// Motions on a line, blocked where they cross x = 3; counts its calls.
    struct Wall {
        calls: Cell<usize>,
    }

    impl MotionValidity<1> for Wall {
        fn motion_valid(&self, a: &[f64; 1], b: &[f64; 1]) -> bool {
            self.calls.set(self.calls.get() + 1);
            a[0].max(b[0]) < 3.0
        }

        fn motion_check(&self) -> MotionCheck {
            MotionCheck::Exact
        }
    }

    #[test]
    fn the_default_prefix_asks_each_motion_until_the_first_blocked_one() {
        let wall = Wall {
            calls: Cell::new(0),
        };
        let chain = [[0.0], [1.0], [2.0], [3.5], [4.0], [5.0]];
        assert_eq!(wall.valid_prefix(&chain), 2);
        // The two free motions and the blocked one; none after it.
        assert_eq!(wall.calls.get(), 3);
        assert_eq!(wall.valid_prefix(&chain[..3]), 2);
        assert_eq!(wall.valid_prefix(&chain[..1]), 0);
        assert_eq!(wall.valid_prefix(&[]), 0);
        assert_eq!(wall.valid_prefix(&chain[3..]), 0);
    }
}
