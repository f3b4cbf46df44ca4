//! Closed-form inverse kinematics for the C5 family: six revolute joints in
//! the modified-DH pattern of JAKA's C and Zu arms (and, shifted by one
//! frame, the UR arms): a vertical joint 1, three parallel joints 2–4 with
//! any offsets along them, and a wrist whose joint 5 and 6 axes intersect
//! but whose axes do not meet joint 4's (the "offset" wrist).
//!
//! Derivation (frames are modified-DH frames; `θi = qi + offset i`):
//! 1. The frame-5 origin is `p5 = p − d6 z6`, computable from the target.
//! 2. Every link between the shoulder and frame 5 is offset along the
//!    parallel axis `z2 = (sin θ1, −cos θ1, 0)` by `D = d2 + d3 + d4` in
//!    total, so `p5 · z2 = D`: `θ1 = atan2(p5y, p5x) + asin(D / r)` or
//!    `+ π − asin(D / r)`, `r = |p5xy|` (two branches).
//! 3. Expressed in the flange frame, `z2 = (s5 c6, −s5 s6, c5)`: `θ5 = ±acos(z6 · z2)`
//!    (two branches) and `θ6 = atan2(−v_y / s5, v_x / s5)`, `v = Rᵀ z2`.
//! 4. With θ1, θ5, θ6 known, `Rx(π/2)⁻¹ T1⁻¹ T T6⁻¹ T5⁻¹` is a planar
//!    three-link arm `Rz(θ2) Tx(a2) Rz(θ3) Tx(a3) Rz(θ4)` (plus the constant
//!    `D` along z): the law of cosines gives `θ3 = ±acos(..)` (two branches),
//!    then θ2 and `θ2 + θ3 + θ4` follow.
//!
//! Degenerate cases: with `s5 = 0` (wrist singular: joints 4 and 6
//! parallel) θ6 is free and is set to the reference value; with the wrist
//! centre on the joint-1 axis and `D = 0` θ1 is free likewise.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::dh::{DhJointKind, DhRow};
use crate::error::KinematicsError;
use crate::jaka_c5;
use fieldtree_core::JointLimit;

/// Up to eight joint vectors for one pose, without allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct C5Solutions {
    solutions: [[f64; 6]; 8],
    len: usize,
}

impl C5Solutions {
    fn empty() -> C5Solutions {
        C5Solutions {
            solutions: [[0.0; 6]; 8],
            len: 0,
        }
    }
    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The solutions as a slice.
    pub fn as_slice(&self) -> &[[f64; 6]] {
        &self.solutions[..self.len]
    }
    /// Iterates over the solutions.
    pub fn iter(&self) -> std::slice::Iter<'_, [f64; 6]> {
        self.as_slice().iter()
    }
    fn push_unique(&mut self, q: [f64; 6]) {
        let duplicate = self
            .as_slice()
            .iter()
            .any(|s| s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-10));
        if !duplicate && self.len < 8 {
            self.solutions[self.len] = q;
            self.len += 1;
        }
    }
}

/// Why the closed-form solver found nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalyticalIkError {
    /// The wrist centre is inside the cylinder of radius `|D|` around joint 1
    /// or out of the arm's reach: no branch exists, limits aside.
    #[error("pose out of reach: {reason}")]
    Unreachable {
        /// Which step of the solution failed, with the numbers.
        reason: String,
    },
    /// Branches exist but every one violates a joint limit.
    #[error("{branches} branches reach the pose but all violate joint limits")]
    OutsideLimits {
        /// Number of branches found before the limit check.
        branches: usize,
    },
    /// The target pose contains NaN or infinity.
    #[error("IK target {field} is not finite: {value}")]
    NonFiniteTarget {
        /// `translation` or `rotation`.
        field: &'static str,
        /// The first non-finite value.
        value: f64,
    },
    /// A reference configuration of the wrong length or with NaN.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// The closed-form solver for a C5-family arm.
///
/// # Example
/// ```
/// use fieldtree_kinematics::analytical::C5Solver;
/// use fieldtree_kinematics::jaka_c5;
///
/// let c5 = jaka_c5::chain();
/// let solver = C5Solver::jaka_c5();
/// let q = [0.3, 1.1, -0.8, 0.4, 1.0, -0.2];
/// let target = c5.tip_pose(&q)?;
/// let all = solver.solve(&target)?;
/// assert!(all.len() >= 2 && all.len() <= 8);
/// let nearest = solver.solve_nearest(&target, &q)?;
/// assert!(nearest.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct C5Solver {
    /// Inverse of `Rx(α0) Tx(a0) Tz(d1)` (base frame to the shoulder,
    /// before θ1), precomputed because every solve starts with it.
    shoulder_from_base: Isometry3<f64>,
    a2: f64,
    a3: f64,
    /// `d2 + d3 + d4`, the total offset along the parallel axes.
    offset_along_parallel: f64,
    d5: f64,
    d6: f64,
    theta_offsets: [f64; 6],
    limits: [JointLimit; 6],
}

fn near(value: f64, expected: f64) -> bool {
    (value - expected).abs() < 1e-12
}

fn rot_x(angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle)
}

/// `value` moved by whole turns into `(-π, π]`.
fn wrap(value: f64) -> f64 {
    let wrapped = value - TAU * ((value + PI) / TAU).floor();
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

impl C5Solver {
    /// The solver for [`jaka_c5::chain`] (Table 4).
    pub fn jaka_c5() -> C5Solver {
        match C5Solver::from_modified_dh(&jaka_c5::table4_rows()) {
            Ok(solver) => solver,
            // Table 4 fits the pattern, which `c5_solver_accepts_table4`
            // checks; this arm cannot be reached.
            Err(error) => unreachable!("Table 4 does not fit the C5 pattern: {error}"),
        }
    }

    /// A solver for a modified-DH table of the C5 pattern: all six joints
    /// revolute; `α1 = π/2`, `α2 = α3 = 0`, `α4 = π/2`, `α5 = −π/2` (row
    /// indices 2–6 of the table); `a1 = a4 = a5 = 0`; `a2`, `a3` non-zero.
    /// Row 1 (`a0`, `α0`, `d1`) is free, and so are `d2`–`d6` and the θ
    /// offsets.
    ///
    /// # Errors
    /// [`KinematicsError::InvalidValue`] naming the first row and field that
    /// breaks the pattern, [`KinematicsError::NonFinite`] for NaN.
    pub fn from_modified_dh(rows: &[DhRow; 6]) -> Result<C5Solver, KinematicsError> {
        let pattern_alpha = [
            None,
            Some(FRAC_PI_2),
            Some(0.0),
            Some(0.0),
            Some(FRAC_PI_2),
            Some(-FRAC_PI_2),
        ];
        let pattern_a = [None, Some(0.0), None, None, Some(0.0), Some(0.0)];
        for (i, row) in rows.iter().enumerate() {
            let owner = format!("DH row {}", i + 1);
            row.check_finite(i)?;
            if row.kind != DhJointKind::Revolute {
                return Err(KinematicsError::InvalidValue {
                    owner,
                    field: "kind",
                    value: f64::NAN,
                    reason: "the C5 pattern has revolute joints only",
                });
            }
            if let Some(alpha) = pattern_alpha[i]
                && !near(row.alpha, alpha)
            {
                return Err(KinematicsError::InvalidValue {
                    owner,
                    field: "alpha",
                    value: row.alpha,
                    reason: "the C5 pattern needs alpha = (any, π/2, 0, 0, π/2, −π/2)",
                });
            }
            if let Some(a) = pattern_a[i]
                && !near(row.a, a)
            {
                return Err(KinematicsError::InvalidValue {
                    owner,
                    field: "a",
                    value: row.a,
                    reason: "the C5 pattern needs a = 0 in rows 2, 5 and 6",
                });
            }
        }
        for i in [2, 3] {
            if near(rows[i].a, 0.0) {
                return Err(KinematicsError::InvalidValue {
                    owner: format!("DH row {}", i + 1),
                    field: "a",
                    value: rows[i].a,
                    reason: "the upper arm and forearm lengths must be non-zero",
                });
            }
        }
        Ok(C5Solver {
            shoulder_from_base: (Isometry3::from_parts(
                Translation3::identity(),
                rot_x(rows[0].alpha),
            ) * Isometry3::translation(rows[0].a, 0.0, rows[0].d))
            .inverse(),
            a2: rows[2].a,
            a3: rows[3].a,
            offset_along_parallel: rows[1].d + rows[2].d + rows[3].d,
            d5: rows[4].d,
            d6: rows[5].d,
            theta_offsets: std::array::from_fn(|i| rows[i].theta_offset),
            limits: std::array::from_fn(|i| rows[i].limits),
        })
    }

    fn check_target(target: &Isometry3<f64>) -> Result<(), AnalyticalIkError> {
        if let Some((field, value)) = crate::error::non_finite_part(target) {
            return Err(AnalyticalIkError::NonFiniteTarget { field, value });
        }
        Ok(())
    }

    /// Every branch that reaches `target` (the flange pose in the base
    /// frame), joint limits ignored, each joint wrapped into `(-π, π]`.
    /// `free` gives θ1 and θ6 where they are undetermined (see the module
    /// documentation); zeros if `None`.
    ///
    /// # Errors
    /// [`AnalyticalIkError::Unreachable`] or
    /// [`AnalyticalIkError::NonFiniteTarget`].
    pub fn solve_ignoring_limits(
        &self,
        target: &Isometry3<f64>,
        free: Option<&[f64; 6]>,
    ) -> Result<C5Solutions, AnalyticalIkError> {
        let mut out = C5Solutions::empty();
        self.for_each_branch(target, free, &mut |q| out.push_unique(q.map(wrap)))?;
        Ok(out)
    }

    /// Hands every branch to `sink` as joint values, not yet wrapped into
    /// any range, and returns how many there were (at least one). The three
    /// public solvers differ only in what the sink does, so none of them
    /// wraps, fits or de-duplicates twice.
    fn for_each_branch(
        &self,
        target: &Isometry3<f64>,
        free: Option<&[f64; 6]>,
        sink: &mut impl FnMut([f64; 6]),
    ) -> Result<usize, AnalyticalIkError> {
        Self::check_target(target)?;
        let mut branches = 0;
        let local = self.shoulder_from_base * target;
        let rotation = local.rotation.to_rotation_matrix();
        let r6 = rotation.matrix();
        let (x6, y6, z6) = (
            r6.column(0).into_owned(),
            r6.column(1).into_owned(),
            r6.column(2).into_owned(),
        );
        let wrist = local.translation.vector - z6 * self.d6;
        let d = self.offset_along_parallel;
        let r = wrist.x.hypot(wrist.y);
        let free_theta = |i: usize| free.map_or(0.0, |q| q[i] + self.theta_offsets[i]);
        // Each candidate is (θ1, sin θ1, cos θ1); the sines and cosines come
        // from the wrist coordinates directly, which saves two sin_cos calls.
        let theta1_candidates: [(f64, f64, f64); 2] = if r < 1e-12 && d.abs() < 1e-12 {
            let t = free_theta(0);
            let (s, c) = t.sin_cos();
            [(t, s, c); 2]
        } else {
            let ratio = d / r;
            if ratio.abs() > 1.0 + 1e-12 {
                return Err(AnalyticalIkError::Unreachable {
                    reason: format!(
                        "wrist centre {r} m from the joint-1 axis, closer than the offset |d2 + d3 + d4| = {} m",
                        d.abs()
                    ),
                });
            }
            // θ1 = φ + ψ or φ + π − ψ, with φ the wrist azimuth and
            // sin ψ = D / r.
            let (sin_phi, cos_phi) = (wrist.y / r, wrist.x / r);
            let sin_psi = ratio.clamp(-1.0, 1.0);
            let cos_psi = (1.0 - sin_psi * sin_psi).sqrt();
            let first = (
                sin_phi * cos_psi + cos_phi * sin_psi,
                cos_phi * cos_psi - sin_phi * sin_psi,
            );
            let second = (
                -sin_phi * cos_psi + cos_phi * sin_psi,
                -cos_phi * cos_psi - sin_phi * sin_psi,
            );
            [
                (first.0.atan2(first.1), first.0, first.1),
                (second.0.atan2(second.1), second.0, second.1),
            ]
        };
        let (a2, a3) = (self.a2, self.a3);
        let mut planar_failure = None;
        for (theta1, s1, c1) in theta1_candidates {
            let z2 = Vector3::new(s1, -c1, 0.0);
            // z2 in flange coordinates is (s5 c6, −s5 s6, c5). Taking θ5
            // from atan2 rather than acos keeps it accurate near 0 and π,
            // where acos turns rounding noise of 1e-16 into 1e-8 rad.
            let (vx, vy, c5) = (x6.dot(&z2), y6.dot(&z2), z6.dot(&z2));
            let s5_magnitude = vx.hypot(vy);
            let theta5_magnitude = s5_magnitude.atan2(c5);
            for sign5 in [1.0, -1.0] {
                let (theta5, s5) = (sign5 * theta5_magnitude, sign5 * s5_magnitude);
                // Below this, (vx, vy) is rounding noise: the wrist is
                // singular and only θ4 + θ6 is determined.
                let (theta6, s6, c6) = if s5_magnitude < 1e-12 {
                    let t = free_theta(5);
                    let (s, c) = t.sin_cos();
                    (t, s, c)
                } else {
                    // |(vx, vy)| = |s5|, so (s, c) is already a unit pair.
                    let (s, c) = (-vy / s5, vx / s5);
                    (s.atan2(c), s, c)
                };
                // Frame-4 axes in the base, from rows of R46 =
                // Rx(π/2) Rz(θ5) Rx(−π/2) Rz(θ6): x4 = R6 (c5 c6, −c5 s6, −s5),
                // y4 = R6 (s6, c6, 0).
                let x4 = x6 * (c5 * c6) - y6 * (c5 * s6) - z6 * s5;
                let y4 = x6 * s6 + y6 * c6;
                let p4 = wrist + y4 * self.d5;
                // The planar frame is Rx(−π/2) Rz(−θ1) of the shoulder frame.
                let (x, y) = (c1 * p4.x + s1 * p4.y, p4.z);
                let sum234 = x4.z.atan2(c1 * x4.x + s1 * x4.y);
                let c3 = (x * x + y * y - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
                if c3.abs() > 1.0 + 1e-10 {
                    planar_failure = Some((x.hypot(y), c3));
                    continue;
                }
                let c3 = c3.clamp(-1.0, 1.0);
                let s3_magnitude = (1.0 - c3 * c3).sqrt();
                let theta3_magnitude = c3.acos();
                let towards_wrist = y.atan2(x);
                // atan2(−u, v) = −atan2(u, v): one call serves both elbows.
                let elbow_angle = (a3 * s3_magnitude).atan2(a2 + a3 * c3);
                for sign3 in [1.0, -1.0] {
                    let theta3 = sign3 * theta3_magnitude;
                    let theta2 = towards_wrist - sign3 * elbow_angle;
                    let theta4 = sum234 - theta2 - theta3;
                    let thetas = [theta1, theta2, theta3, theta4, theta5, theta6];
                    branches += 1;
                    sink(std::array::from_fn(|i| thetas[i] - self.theta_offsets[i]));
                }
            }
        }
        if branches == 0 {
            let (reach, c3) = planar_failure.unwrap_or((f64::NAN, f64::NAN));
            return Err(AnalyticalIkError::Unreachable {
                reason: format!(
                    "elbow cannot span {reach} m with a2 = {} m and a3 = {} m (cos θ3 = {c3})",
                    self.a2, self.a3
                ),
            });
        }
        Ok(branches)
    }

    /// Every branch that reaches `target` within the joint limits (up to
    /// eight). Each joint is moved by whole turns into its limits, the
    /// smallest-magnitude representative first.
    ///
    /// # Errors
    /// [`AnalyticalIkError::Unreachable`],
    /// [`AnalyticalIkError::OutsideLimits`] when branches exist but none
    /// respects the limits, [`AnalyticalIkError::NonFiniteTarget`].
    ///
    /// # Performance
    /// No allocation; see `docs/performance.md` for the time per call.
    pub fn solve(&self, target: &Isometry3<f64>) -> Result<C5Solutions, AnalyticalIkError> {
        let mut within = C5Solutions::empty();
        let branches = self.for_each_branch(target, None, &mut |q| {
            if let Some(fitted) = self.fit_into_limits(&q, None) {
                within.push_unique(fitted);
            }
        })?;
        if within.is_empty() {
            return Err(AnalyticalIkError::OutsideLimits { branches });
        }
        Ok(within)
    }

    /// The solution within limits closest to `reference` (sum of squared
    /// joint differences), choosing for every joint the whole-turn
    /// representative nearest to the reference; free joints at
    /// singularities take the reference's value.
    ///
    /// # Errors
    /// As [`C5Solver::solve`], and [`AnalyticalIkError::Kinematics`] for a
    /// non-finite reference.
    pub fn solve_nearest(
        &self,
        target: &Isometry3<f64>,
        reference: &[f64; 6],
    ) -> Result<[f64; 6], AnalyticalIkError> {
        if let Some((i, value)) = reference.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(KinematicsError::NonFinite {
                owner: format!("joint{}", i + 1),
                field: "reference value",
                value: *value,
            }
            .into());
        }
        let mut best: Option<(f64, [f64; 6])> = None;
        let branches = self.for_each_branch(target, Some(reference), &mut |q| {
            if let Some(fitted) = self.fit_into_limits(&q, Some(reference)) {
                let distance: f64 = fitted
                    .iter()
                    .zip(reference)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                if best.is_none_or(|(d, _)| distance < d) {
                    best = Some((distance, fitted));
                }
            }
        })?;
        best.map(|(_, q)| q)
            .ok_or(AnalyticalIkError::OutsideLimits { branches })
    }

    /// Moves each joint of `q` by whole turns into its limits: the
    /// representative nearest `reference` if given, else nearest zero.
    fn fit_into_limits(&self, q: &[f64; 6], reference: Option<&[f64; 6]>) -> Option<[f64; 6]> {
        let mut out = [0.0; 6];
        for i in 0..6 {
            let limits = &self.limits[i];
            let anchor = reference.map_or(0.0, |r| r[i]);
            // The representative of q[i] nearest the anchor, then its
            // neighbours one turn either side, in order of distance.
            let nearest = q[i] + TAU * ((anchor - q[i]) / TAU).round();
            let candidates = if nearest <= anchor {
                [nearest, nearest + TAU, nearest - TAU]
            } else {
                [nearest, nearest - TAU, nearest + TAU]
            };
            out[i] = *candidates.iter().find(|&&v| limits.contains(v))?;
        }
        Some(out)
    }
}
