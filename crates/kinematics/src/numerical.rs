//! Numerical inverse kinematics: damped least squares (Levenberg–Marquardt
//! step control) with joint limits and seeded random restarts.

use nalgebra::{DVector, Isometry3, Matrix3, Matrix6, Matrix6xX, Vector3, Vector6};
use rand::Rng;

use crate::chain::{Chain, sample_joint};
use crate::error::KinematicsError;

/// What has to match at the tip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkMode {
    /// Only the tip origin's position; orientation is free.
    Position,
    /// Position and orientation.
    Pose,
}

/// Tolerances, budgets and step control for [`NumericalIk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericalIkOptions {
    /// Position-only or full pose.
    pub mode: IkMode,
    /// Largest accepted tip position error, metres.
    pub position_tolerance: f64,
    /// Largest accepted tip orientation error (rotation angle), radians.
    /// Ignored in [`IkMode::Position`].
    pub orientation_tolerance: f64,
    /// Forward-kinematics evaluations allowed per attempt.
    pub max_iterations: usize,
    /// Attempts in total: the first from the caller's start, the rest from
    /// random configurations drawn with the caller's RNG.
    pub max_attempts: usize,
    /// Initial damping λ of `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`. It shrinks after a
    /// step that lowers the error and grows after one that does not.
    pub initial_damping: f64,
    /// Largest change of any joint in one step (radians or metres); larger
    /// steps are scaled down, which keeps far-off starts from overshooting.
    pub max_step: f64,
}

impl Default for NumericalIkOptions {
    fn default() -> Self {
        NumericalIkOptions {
            mode: IkMode::Pose,
            position_tolerance: 1e-6,
            orientation_tolerance: 1e-6,
            max_iterations: 100,
            max_attempts: 20,
            initial_damping: 1e-2,
            max_step: 0.5,
        }
    }
}

/// A configuration that reaches the target within tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The joint values, within the position limits.
    pub joints: Vec<f64>,
    /// Remaining tip position error, metres.
    pub position_error: f64,
    /// Remaining tip orientation error, radians (0 in position mode).
    pub orientation_error: f64,
    /// Forward-kinematics evaluations used, over all attempts.
    pub iterations: usize,
    /// Attempts used, 1 if the caller's start converged.
    pub attempts: usize,
}

/// Why inverse kinematics returned no solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// No attempt reached the tolerance within its budget: the pose is out
    /// of reach, blocked by joint limits, or needs more attempts.
    #[error(
        "target not reached after {attempts} attempts ({iterations} iterations): best position error {best_position_error} m, orientation error {best_orientation_error} rad"
    )]
    Unreachable {
        /// Attempts made.
        attempts: usize,
        /// Forward-kinematics evaluations made.
        iterations: usize,
        /// Position error of the best configuration found.
        best_position_error: f64,
        /// Orientation error of the best configuration found.
        best_orientation_error: f64,
        /// The best configuration found.
        best_joints: Vec<f64>,
    },
    /// An option is out of range.
    #[error("IK option {field} is invalid: {value}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The target pose contains NaN or infinity.
    #[error("IK target {field} is not finite: {value}")]
    NonFiniteTarget {
        /// `translation` or `rotation`.
        field: &'static str,
        /// The first non-finite value.
        value: f64,
    },
    /// The start configuration or the chain is at fault.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// A damped-least-squares IK solver with its scratch buffers, reusable
/// across calls for one chain (or chains of the same size) without
/// allocation in the iteration loop.
///
/// # Example
/// ```
/// use fieldtree_kinematics::jaka_c5;
/// use fieldtree_kinematics::numerical::{NumericalIk, NumericalIkOptions};
/// use rand::SeedableRng;
///
/// let c5 = jaka_c5::chain();
/// let target = c5.tip_pose(&[0.4, 1.2, -1.0, 0.5, 1.1, 0.3])?;
/// let mut ik = NumericalIk::new(&c5, NumericalIkOptions::default());
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
/// let solution = ik.solve(&c5, &target, &[0.0, 1.0, -0.5, 0.0, 1.0, 0.0], &mut rng)?;
/// let reached = c5.tip_pose(&solution.joints)?;
/// assert!((reached.translation.vector - target.translation.vector).norm() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct NumericalIk {
    options: NumericalIkOptions,
    joint_frames: Vec<Isometry3<f64>>,
    candidate_frames: Vec<Isometry3<f64>>,
    jacobian: Matrix6xX<f64>,
    q: Vec<f64>,
    candidate: Vec<f64>,
    step: DVector<f64>,
}

/// Tip error for a configuration: position and rotation-vector parts.
#[derive(Debug, Clone, Copy)]
struct TipError {
    linear: Vector3<f64>,
    angular: Vector3<f64>,
}

impl TipError {
    fn cost(&self, mode: IkMode) -> f64 {
        match mode {
            IkMode::Position => self.linear.norm_squared(),
            IkMode::Pose => self.linear.norm_squared() + self.angular.norm_squared(),
        }
    }
    fn converged(&self, options: &NumericalIkOptions) -> bool {
        self.linear.norm() <= options.position_tolerance
            && (options.mode == IkMode::Position
                || self.angular.norm() <= options.orientation_tolerance)
    }
}

/// Moves each joint into its limits: a rotational joint first by whole
/// turns (the same pose, so a step across `+π` on a ±270° joint is not
/// lost against a limit), and only then by clamping.
fn project_into_limits(chain: &Chain, q: &mut [f64]) {
    use std::f64::consts::TAU;
    for (joint, value) in chain.joints().iter().zip(q.iter_mut()) {
        let limits = &joint.limits;
        if limits.contains(*value) {
            continue;
        }
        if joint.is_rotational() {
            let turns = if *value > limits.upper {
                ((*value - limits.upper) / TAU).ceil()
            } else {
                -((limits.lower - *value) / TAU).ceil()
            };
            let wrapped = *value - turns * TAU;
            if limits.contains(wrapped) {
                *value = wrapped;
                continue;
            }
        }
        *value = limits.clamp(*value);
    }
}

/// Fills `frames` for `q` and returns the tip error and tip pose.
fn tip_error(
    chain: &Chain,
    q: &[f64],
    target: &Isometry3<f64>,
    frames: &mut [Isometry3<f64>],
) -> (TipError, Isometry3<f64>) {
    chain.joint_frames_unchecked(q, frames);
    let tip = chain.tip_from_joint_frames(frames);
    let error = TipError {
        linear: target.translation.vector - tip.translation.vector,
        // Rotation vector of target * tip⁻¹: the base-frame angular
        // velocity direction that turns the tip onto the target, which
        // is what the geometric Jacobian's lower rows map to.
        angular: (target.rotation * tip.rotation.inverse()).scaled_axis(),
    };
    (error, tip)
}

impl NumericalIk {
    /// A solver sized for `chain`.
    pub fn new(chain: &Chain, options: NumericalIkOptions) -> NumericalIk {
        let n = chain.dof();
        NumericalIk {
            options,
            joint_frames: vec![Isometry3::identity(); n],
            candidate_frames: vec![Isometry3::identity(); n],
            jacobian: Matrix6xX::zeros(n),
            q: vec![0.0; n],
            candidate: vec![0.0; n],
            step: DVector::zeros(n),
        }
    }

    /// The options in use.
    pub fn options(&self) -> &NumericalIkOptions {
        &self.options
    }

    fn validate(&self, target: &Isometry3<f64>) -> Result<(), IkError> {
        let o = &self.options;
        for (field, value) in [
            ("position_tolerance", o.position_tolerance),
            ("orientation_tolerance", o.orientation_tolerance),
            ("initial_damping", o.initial_damping),
            ("max_step", o.max_step),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(IkError::InvalidOption { field, value });
            }
        }
        for (field, value) in [
            ("max_iterations", o.max_iterations),
            ("max_attempts", o.max_attempts),
        ] {
            if value == 0 {
                return Err(IkError::InvalidOption { field, value: 0.0 });
            }
        }
        if let Some((field, value)) = crate::error::non_finite_part(target) {
            return Err(IkError::NonFiniteTarget { field, value });
        }
        Ok(())
    }

    /// Solves for a configuration within limits whose tip reaches `target`
    /// (in the chain base frame), starting from `start`, then from random
    /// configurations drawn from `rng`.
    ///
    /// # Errors
    /// [`IkError::Unreachable`] with the best configuration found when no
    /// attempt converges; [`IkError::Kinematics`] for a start of the wrong
    /// length or with NaN; [`IkError::NonFiniteTarget`],
    /// [`IkError::InvalidOption`].
    ///
    /// # Performance
    /// Each iteration is one FK pass, one Jacobian and one 6×6 (3×3 in
    /// position mode) Cholesky solve; the buffers are reused.
    pub fn solve<R: Rng + ?Sized>(
        &mut self,
        chain: &Chain,
        target: &Isometry3<f64>,
        start: &[f64],
        rng: &mut R,
    ) -> Result<IkSolution, IkError> {
        chain.check_configuration(start)?;
        self.validate(target)?;
        if self.q.len() != chain.dof() {
            *self = NumericalIk::new(chain, self.options);
        }
        let options = self.options;
        let mut total_iterations = 0;
        let mut best: Option<(f64, TipError, Vec<f64>)> = None;
        for attempt in 0..options.max_attempts {
            if attempt == 0 {
                self.q.copy_from_slice(start);
            } else {
                for (value, joint) in self.q.iter_mut().zip(chain.joints()) {
                    *value = sample_joint(joint, rng);
                }
            }
            project_into_limits(chain, &mut self.q);
            let (error, iterations) = self.descend(chain, target);
            total_iterations += iterations;
            if error.converged(&options) {
                return Ok(IkSolution {
                    joints: self.q.clone(),
                    position_error: error.linear.norm(),
                    orientation_error: match options.mode {
                        IkMode::Position => 0.0,
                        IkMode::Pose => error.angular.norm(),
                    },
                    iterations: total_iterations,
                    attempts: attempt + 1,
                });
            }
            let cost = error.cost(options.mode);
            if best.as_ref().is_none_or(|(c, _, _)| cost < *c) {
                best = Some((cost, error, self.q.clone()));
            }
        }
        // `validate` guarantees at least one attempt, so `best` is set; the
        // fallback only keeps an unwrap out of library code.
        let (_, error, best_joints) = best.unwrap_or((
            f64::INFINITY,
            TipError {
                linear: Vector3::repeat(f64::INFINITY),
                angular: Vector3::repeat(f64::INFINITY),
            },
            self.q.clone(),
        ));
        Err(IkError::Unreachable {
            attempts: options.max_attempts,
            iterations: total_iterations,
            best_position_error: error.linear.norm(),
            best_orientation_error: error.angular.norm(),
            best_joints,
        })
    }

    /// One damped-least-squares descent from `self.q`; leaves the best
    /// configuration in `self.q` and returns its error and the FK count.
    fn descend(&mut self, chain: &Chain, target: &Isometry3<f64>) -> (TipError, usize) {
        let options = self.options;
        let (mut error, mut tip) = tip_error(chain, &self.q, target, &mut self.joint_frames);
        let mut cost = error.cost(options.mode);
        let mut damping = options.initial_damping;
        let mut evaluations = 1;
        while evaluations < options.max_iterations && !error.converged(&options) {
            chain.jacobian_from_frames(&self.joint_frames, &tip, &mut self.jacobian);
            if !self.damped_step(&error, damping) {
                break;
            }
            // A joint resting on a limit and pushed further out would be
            // clamped back, wasting the step for every other joint: drop it
            // from the Jacobian and solve again (an active-set projection).
            let mut blocked = false;
            for (i, joint) in chain.joints().iter().enumerate() {
                let (q, dq) = (self.q[i], self.step[i]);
                if (q <= joint.limits.lower && dq < 0.0) || (q >= joint.limits.upper && dq > 0.0) {
                    self.jacobian.column_mut(i).fill(0.0);
                    blocked = true;
                }
            }
            if blocked && !self.damped_step(&error, damping) {
                break;
            }
            let largest = self.step.amax();
            let scale = if largest > options.max_step {
                options.max_step / largest
            } else {
                1.0
            };
            for ((c, q), dq) in self.candidate.iter_mut().zip(&self.q).zip(self.step.iter()) {
                *c = q + scale * dq;
            }
            project_into_limits(chain, &mut self.candidate);
            let (candidate_error, candidate_tip) =
                tip_error(chain, &self.candidate, target, &mut self.candidate_frames);
            evaluations += 1;
            let candidate_cost = candidate_error.cost(options.mode);
            if candidate_cost < cost {
                std::mem::swap(&mut self.q, &mut self.candidate);
                std::mem::swap(&mut self.joint_frames, &mut self.candidate_frames);
                error = candidate_error;
                tip = candidate_tip;
                cost = candidate_cost;
                damping = (damping * 0.5).max(1e-9);
            } else {
                damping *= 4.0;
                if damping > 1e4 {
                    break;
                }
            }
        }
        (error, evaluations)
    }

    /// `step = Jᵀ (J Jᵀ + λ² I)⁻¹ e`; false if the system cannot be solved.
    fn damped_step(&mut self, error: &TipError, damping: f64) -> bool {
        let lambda2 = damping * damping;
        match self.options.mode {
            IkMode::Pose => {
                let mut e = Vector6::zeros();
                e.fixed_rows_mut::<3>(0).copy_from(&error.linear);
                e.fixed_rows_mut::<3>(3).copy_from(&error.angular);
                let jjt: Matrix6<f64> =
                    &self.jacobian * self.jacobian.transpose() + Matrix6::identity() * lambda2;
                match jjt.cholesky() {
                    Some(c) => {
                        let y = c.solve(&e);
                        self.jacobian.tr_mul_to(&y, &mut self.step);
                        true
                    }
                    None => false,
                }
            }
            IkMode::Position => {
                let jp = self.jacobian.fixed_rows::<3>(0);
                let jjt: Matrix3<f64> = jp * jp.transpose() + Matrix3::identity() * lambda2;
                match jjt.cholesky() {
                    Some(c) => {
                        let y = c.solve(&error.linear);
                        jp.tr_mul_to(&y, &mut self.step);
                        true
                    }
                    None => false,
                }
            }
        }
    }
}
