//! The serial chain: joints, links, forward kinematics and the Jacobian.

use nalgebra::{Isometry3, Matrix6xX, Quaternion, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, RngExt};

use crate::error::KinematicsError;
use crate::geometry::CollisionShape;
use fieldtree_core::JointLimits;

use crate::joint::{Joint, JointKind, validate_limit};

/// A rigid body of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Name, from the URDF or generated (`base_link`, `link1`, ...).
    pub name: String,
    /// The joint the link moves with; `None` for links fixed to the base.
    pub parent_joint: Option<usize>,
    /// Pose of the link frame in the frame of `parent_joint` (after its
    /// motion), or in the chain base frame when `parent_joint` is `None`.
    pub offset: Isometry3<f64>,
    /// Collision elements, in the link frame.
    pub collision: Vec<CollisionShape>,
}

/// An immutable serial kinematic chain. Forward kinematics is a pure function
/// of the joint values writing into a caller-owned [`ChainFrames`].
///
/// Units: metres, radians, seconds. The base frame is the frame of the first
/// link (`links()[0]` is always at the identity, or at its fixed offset when
/// the URDF places it so).
///
/// # Example
///
/// ```
/// use fieldtree_kinematics::jaka_c5;
///
/// let chain = jaka_c5::chain();
/// let mut frames = chain.new_frames();
/// chain.forward_kinematics(&[0.1, 0.2, -0.3, 0.4, 0.5, 0.6], &mut frames)?;
/// // One pose per link, base first, flange last.
/// assert_eq!(frames.links().len(), 7);
/// let flange = frames.tip();
/// assert!(flange.translation.vector.norm() < 1.2);
/// # Ok::<(), fieldtree_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    name: String,
    joints: Vec<Joint>,
    links: Vec<Link>,
    tip_link: usize,
    // Most DH and URDF link offsets are the identity; skipping those products
    // is a measurable share of FK time.
    link_offset_is_identity: Vec<bool>,
    // The joints in the form the FK loop wants, precomputed once.
    steps: Vec<FkStep>,
    // The joints' limits gathered once, so planners and timing borrow them
    // instead of rebuilding them per query.
    limits: JointLimits,
}

/// One joint as the FK loop uses it: the origin split into quaternion and
/// translation, and the motion specialised when the axis is +z (every DH
/// joint and most URDF ones), where composing with the motion quaternion
/// takes 8 products instead of 16.
#[derive(Debug, Clone, PartialEq)]
struct FkStep {
    origin_rotation: Quaternion<f64>,
    origin_translation: Vector3<f64>,
    motion: FkMotion,
    offset: f64,
}

#[derive(Debug, Clone, PartialEq)]
enum FkMotion {
    RotateZ,
    Rotate(Vector3<f64>),
    /// Translation along the axis, the axis already expressed in the
    /// previous joint frame.
    Translate(Vector3<f64>),
}

impl FkStep {
    fn new(joint: &Joint) -> FkStep {
        let axis = joint.axis.into_inner();
        let motion = match joint.kind {
            JointKind::Prismatic => FkMotion::Translate(joint.origin.rotation * axis),
            _ if axis == Vector3::z() => FkMotion::RotateZ,
            _ => FkMotion::Rotate(axis),
        };
        FkStep {
            origin_rotation: *joint.origin.rotation.quaternion(),
            origin_translation: joint.origin.translation.vector,
            motion,
            offset: joint.offset,
        }
    }
}

/// Hamilton product, written out so it inlines into the FK loop.
#[inline(always)]
fn quaternion_product(a: &Quaternion<f64>, b: &Quaternion<f64>) -> Quaternion<f64> {
    Quaternion::new(
        a.w * b.w - a.i * b.i - a.j * b.j - a.k * b.k,
        a.w * b.i + a.i * b.w + a.j * b.k - a.k * b.j,
        a.w * b.j - a.i * b.k + a.j * b.w + a.k * b.i,
        a.w * b.k + a.i * b.j - a.j * b.i + a.k * b.w,
    )
}

/// `a * (cos, 0, 0, sin)`: the product with a rotation about z.
#[inline(always)]
fn quaternion_times_z(a: &Quaternion<f64>, cos: f64, sin: f64) -> Quaternion<f64> {
    Quaternion::new(
        a.w * cos - a.k * sin,
        a.i * cos + a.j * sin,
        a.j * cos - a.i * sin,
        a.w * sin + a.k * cos,
    )
}

/// Rotates `v` by the unit quaternion `q` (v + 2w(u×v) + 2u×(u×v)).
#[inline(always)]
fn rotate(q: &Quaternion<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let u = Vector3::new(q.i, q.j, q.k);
    let t = u.cross(v) * 2.0;
    v + t * q.w + u.cross(&t)
}

/// The world (chain base) pose of every joint frame and every link frame for
/// one configuration, filled by [`Chain::forward_kinematics`].
#[derive(Debug, Clone, PartialEq)]
pub struct ChainFrames {
    joints: Vec<Isometry3<f64>>,
    links: Vec<Isometry3<f64>>,
    tip_link: usize,
}

impl ChainFrames {
    /// Pose of each joint frame after its motion: the joint axis passes
    /// through its origin, along `rotation * joint.axis`.
    pub fn joints(&self) -> &[Isometry3<f64>] {
        &self.joints
    }

    /// Pose of each link frame, in the order of [`Chain::links`].
    pub fn links(&self) -> &[Isometry3<f64>] {
        &self.links
    }

    /// Pose of the chain's tip link (the end effector, the flange of the C5).
    pub fn tip(&self) -> &Isometry3<f64> {
        &self.links[self.tip_link]
    }
}

fn check_isometry(
    owner: &str,
    field: &'static str,
    pose: &Isometry3<f64>,
) -> Result<(), KinematicsError> {
    let t = pose.translation.vector;
    let q = pose.rotation.coords;
    for value in t.iter().chain(q.iter()) {
        if !value.is_finite() {
            return Err(KinematicsError::NonFinite {
                owner: owner.to_string(),
                field,
                value: *value,
            });
        }
    }
    Ok(())
}

impl Chain {
    /// Builds a chain from joints in base-to-tip order and links sorted so
    /// that base-fixed links come first and `parent_joint` never decreases.
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`] for a NaN or infinite origin, axis or
    /// offset; [`KinematicsError::InvalidValue`] for a zero axis, bad limits,
    /// a link order that breaks the rule above or a tip index out of range.
    pub fn new(
        name: impl Into<String>,
        joints: Vec<Joint>,
        links: Vec<Link>,
        tip_link: usize,
    ) -> Result<Chain, KinematicsError> {
        for joint in &joints {
            let owner = format!("joint {}", joint.name);
            check_isometry(&owner, "origin", &joint.origin)?;
            for value in joint.axis.iter() {
                if !value.is_finite() {
                    return Err(KinematicsError::NonFinite {
                        owner: owner.clone(),
                        field: "axis",
                        value: *value,
                    });
                }
            }
            if (joint.axis.norm() - 1.0).abs() > 1e-9 {
                return Err(KinematicsError::InvalidValue {
                    owner,
                    field: "axis norm",
                    value: joint.axis.norm(),
                    reason: "the axis must be a unit vector",
                });
            }
            if !joint.offset.is_finite() {
                return Err(KinematicsError::NonFinite {
                    owner,
                    field: "offset",
                    value: joint.offset,
                });
            }
            validate_limit(&joint.limits, &joint.name)?;
        }
        let mut previous: Option<usize> = None;
        for link in &links {
            check_isometry(&format!("link {}", link.name), "offset", &link.offset)?;
            if let Some(j) = link.parent_joint
                && j >= joints.len()
            {
                return Err(KinematicsError::InvalidValue {
                    owner: format!("link {}", link.name),
                    field: "parent joint index",
                    value: j as f64,
                    reason: "no joint with that index",
                });
            }
            if link.parent_joint < previous {
                return Err(KinematicsError::InvalidValue {
                    owner: format!("link {}", link.name),
                    field: "parent joint index",
                    value: link.parent_joint.map_or(-1.0, |j| j as f64),
                    reason: "links must be ordered base to tip",
                });
            }
            previous = link.parent_joint;
        }
        if tip_link >= links.len() {
            return Err(KinematicsError::InvalidValue {
                owner: "chain".to_string(),
                field: "tip link index",
                value: tip_link as f64,
                reason: "no link with that index",
            });
        }
        let link_offset_is_identity = links
            .iter()
            .map(|l| l.offset == Isometry3::identity())
            .collect();
        let steps = joints.iter().map(FkStep::new).collect();
        // Every joint passed `validate_limit` above, which rejects exactly what
        // `JointLimits::new` rejects; the mapping is kept for the error's sake.
        let limits = JointLimits::new(joints.iter().map(|j| j.limits).collect()).map_err(|e| {
            KinematicsError::InvalidValue {
                owner: format!("joint {}", joints[e.joint].name),
                field: e.field,
                value: e.value,
                reason: e.reason,
            }
        })?;
        Ok(Chain {
            name: name.into(),
            steps,
            limits,
            joints,
            links,
            tip_link,
            link_offset_is_identity,
        })
    }

    /// The chain's name (the URDF robot name, or the DH model's).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The actuated joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The links, base to tip.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Index of the tip link in [`Chain::links`].
    pub fn tip_link(&self) -> usize {
        self.tip_link
    }

    /// The limits of every actuated joint, base to tip: for a chain loaded
    /// from a URDF, the URDF's `<limit>` elements (absent rates infinite).
    ///
    /// # Example
    /// ```
    /// let c5 = fieldtree_kinematics::jaka_c5::urdf_chain()?;
    /// let limits = c5.joint_limits();
    /// assert_eq!(limits.len(), 6);
    /// assert!(limits.contains(&[0.0, 1.5, 0.0, 1.5, 0.0, 0.0]));
    /// let bounds = limits.position_bounds::<6>().expect("six joints");
    /// assert_eq!(bounds.upper[2], 3.05, "joint 3, from robots/jaka_c5.urdf");
    /// # Ok::<(), fieldtree_kinematics::KinematicsError>(())
    /// ```
    pub fn joint_limits(&self) -> &JointLimits {
        &self.limits
    }

    /// Number of actuated joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// A frame buffer sized for this chain, to pass to
    /// [`Chain::forward_kinematics`] again and again without allocating.
    pub fn new_frames(&self) -> ChainFrames {
        ChainFrames {
            joints: vec![Isometry3::identity(); self.joints.len()],
            links: vec![Isometry3::identity(); self.links.len()],
            tip_link: self.tip_link,
        }
    }

    /// Checks the length and finiteness of a joint vector.
    ///
    /// # Errors
    /// [`KinematicsError::DimensionMismatch`] or [`KinematicsError::NonFinite`]
    /// naming the joint.
    pub fn check_configuration(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.joints.len() {
            return Err(KinematicsError::DimensionMismatch {
                what: "joint values",
                expected: self.joints.len(),
                actual: q.len(),
            });
        }
        for (joint, &value) in self.joints.iter().zip(q) {
            if !value.is_finite() {
                return Err(KinematicsError::NonFinite {
                    owner: format!("joint {}", joint.name),
                    field: "value",
                    value,
                });
            }
        }
        Ok(())
    }

    /// Like [`Chain::check_configuration`], and also checks the position
    /// limits.
    ///
    /// # Errors
    /// As [`Chain::check_configuration`], plus
    /// [`KinematicsError::OutsideLimits`] naming the first joint out of range.
    pub fn check_within_limits(&self, q: &[f64]) -> Result<(), KinematicsError> {
        self.check_configuration(q)?;
        for (joint, &value) in self.joints.iter().zip(q) {
            if !joint.limits.contains(value) {
                return Err(KinematicsError::OutsideLimits {
                    joint: joint.name.clone(),
                    value,
                    lower: joint.limits.lower,
                    upper: joint.limits.upper,
                });
            }
        }
        Ok(())
    }

    /// Computes the pose of every joint frame and every link frame in one
    /// pass, in the chain base frame.
    ///
    /// # Errors
    /// [`KinematicsError::DimensionMismatch`] if `q` has the wrong length,
    /// [`KinematicsError::NonFinite`] naming the joint if a value is NaN or
    /// infinite. `frames` is resized if it was made for another chain.
    ///
    /// # Performance
    /// One quaternion product and one `sin_cos` per joint; no allocation once
    /// `frames` has the right size. See `docs/performance.md`.
    pub fn forward_kinematics(
        &self,
        q: &[f64],
        frames: &mut ChainFrames,
    ) -> Result<(), KinematicsError> {
        self.check_configuration(q)?;
        if frames.joints.len() != self.joints.len() || frames.links.len() != self.links.len() {
            *frames = self.new_frames();
        }
        frames.tip_link = self.tip_link;
        self.joint_frames_unchecked(q, &mut frames.joints);
        for ((link, pose), identity) in self
            .links
            .iter()
            .zip(frames.links.iter_mut())
            .zip(&self.link_offset_is_identity)
        {
            *pose = match link.parent_joint {
                None => link.offset,
                Some(j) if *identity => frames.joints[j],
                Some(j) => frames.joints[j] * link.offset,
            };
        }
        Ok(())
    }

    /// Joint frames only; `q` and `out` must have the chain's length.
    #[inline]
    pub(crate) fn joint_frames_unchecked(&self, q: &[f64], out: &mut [Isometry3<f64>]) {
        let mut rotation = Quaternion::new(1.0, 0.0, 0.0, 0.0);
        let mut translation = Vector3::zeros();
        for ((step, &value), pose) in self.steps.iter().zip(q).zip(out.iter_mut()) {
            let v = value + step.offset;
            // Translation first: it uses the rotation before this joint.
            translation += rotate(&rotation, &step.origin_translation);
            let local = match &step.motion {
                FkMotion::RotateZ => {
                    let (sin, cos) = (0.5 * v).sin_cos();
                    quaternion_times_z(&step.origin_rotation, cos, sin)
                }
                FkMotion::Rotate(axis) => {
                    let (sin, cos) = (0.5 * v).sin_cos();
                    let motion = Quaternion::new(cos, axis.x * sin, axis.y * sin, axis.z * sin);
                    quaternion_product(&step.origin_rotation, &motion)
                }
                FkMotion::Translate(axis) => {
                    translation += rotate(&rotation, &(axis * v));
                    step.origin_rotation
                }
            };
            rotation = quaternion_product(&rotation, &local);
            *pose = Isometry3::from_parts(
                Translation3::from(translation),
                UnitQuaternion::new_unchecked(rotation),
            );
        }
    }

    /// Pose of the tip link from joint frames already computed.
    #[inline]
    pub(crate) fn tip_from_joint_frames(&self, joint_frames: &[Isometry3<f64>]) -> Isometry3<f64> {
        let tip = &self.links[self.tip_link];
        match tip.parent_joint {
            None => tip.offset,
            Some(j) if self.link_offset_is_identity[self.tip_link] => joint_frames[j],
            Some(j) => joint_frames[j] * tip.offset,
        }
    }

    /// Pose of the tip link (the end effector) only.
    ///
    /// # Errors
    /// As [`Chain::forward_kinematics`].
    pub fn tip_pose(&self, q: &[f64]) -> Result<Isometry3<f64>, KinematicsError> {
        self.check_configuration(q)?;
        let mut joint_frames = [Isometry3::identity(); 8];
        if self.joints.len() <= joint_frames.len() {
            // Small chains (every arm we plan for) stay on the stack.
            let frames = &mut joint_frames[..self.joints.len()];
            self.joint_frames_unchecked(q, frames);
            return Ok(self.tip_from_joint_frames(frames));
        }
        let mut frames = vec![Isometry3::identity(); self.joints.len()];
        self.joint_frames_unchecked(q, &mut frames);
        Ok(self.tip_from_joint_frames(&frames))
    }

    /// The geometric Jacobian of the tip link origin, in the base frame.
    /// Rows 0–2 map joint rates to the linear velocity of the tip origin,
    /// rows 3–5 to the angular velocity; one column per joint.
    ///
    /// # Errors
    /// As [`Chain::forward_kinematics`].
    ///
    /// # Example
    /// ```
    /// use fieldtree_kinematics::jaka_c5;
    /// let chain = jaka_c5::chain();
    /// let j = chain.jacobian(&[0.3, 0.2, 0.5, -0.4, 0.8, 0.0])?;
    /// assert_eq!(j.shape(), (6, 6));
    /// # Ok::<(), fieldtree_kinematics::KinematicsError>(())
    /// ```
    pub fn jacobian(&self, q: &[f64]) -> Result<Matrix6xX<f64>, KinematicsError> {
        self.check_configuration(q)?;
        let mut joint_frames = vec![Isometry3::identity(); self.joints.len()];
        let mut jacobian = Matrix6xX::zeros(self.joints.len());
        self.joint_frames_unchecked(q, &mut joint_frames);
        let tip = self.tip_from_joint_frames(&joint_frames);
        self.jacobian_from_frames(&joint_frames, &tip, &mut jacobian);
        Ok(jacobian)
    }

    /// [`Chain::jacobian`] without allocation: fills `frames` (as
    /// [`Chain::forward_kinematics`] does) and `jacobian`, resizing either
    /// only if it was made for a chain of another size.
    ///
    /// # Errors
    /// As [`Chain::forward_kinematics`].
    ///
    /// # Example
    /// ```
    /// use fieldtree_kinematics::jaka_c5;
    /// let chain = jaka_c5::chain();
    /// let mut frames = chain.new_frames();
    /// let mut jacobian = nalgebra::Matrix6xX::zeros(chain.dof());
    /// let q = [0.3, 0.2, 0.5, -0.4, 0.8, 0.0];
    /// chain.jacobian_into(&q, &mut frames, &mut jacobian)?;
    /// assert_eq!(jacobian, chain.jacobian(&q)?);
    /// # Ok::<(), fieldtree_kinematics::KinematicsError>(())
    /// ```
    pub fn jacobian_into(
        &self,
        q: &[f64],
        frames: &mut ChainFrames,
        jacobian: &mut Matrix6xX<f64>,
    ) -> Result<(), KinematicsError> {
        self.forward_kinematics(q, frames)?;
        if jacobian.ncols() != self.joints.len() {
            *jacobian = Matrix6xX::zeros(self.joints.len());
        }
        let tip = *frames.tip();
        self.jacobian_from_frames(&frames.joints, &tip, jacobian);
        Ok(())
    }

    /// Fills `jacobian` (6 × dof) from joint frames and the tip pose.
    #[inline]
    pub(crate) fn jacobian_from_frames(
        &self,
        joint_frames: &[Isometry3<f64>],
        tip: &Isometry3<f64>,
        jacobian: &mut Matrix6xX<f64>,
    ) {
        let tip_position = tip.translation.vector;
        let tip_joint_limit = self.links[self.tip_link].parent_joint.map_or(0, |j| j + 1);
        for (i, (joint, frame)) in self.joints.iter().zip(joint_frames).enumerate() {
            let mut column = jacobian.column_mut(i);
            if i >= tip_joint_limit {
                // Joints beyond the tip's parent do not move the tip.
                column.fill(0.0);
                continue;
            }
            let axis: Vector3<f64> = frame.rotation * joint.axis.into_inner();
            match joint.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    let linear = axis.cross(&(tip_position - frame.translation.vector));
                    column.fixed_rows_mut::<3>(0).copy_from(&linear);
                    column.fixed_rows_mut::<3>(3).copy_from(&axis);
                }
                JointKind::Prismatic => {
                    column.fixed_rows_mut::<3>(0).copy_from(&axis);
                    column.fixed_rows_mut::<3>(3).fill(0.0);
                }
            }
        }
    }

    /// A configuration drawn uniformly within the position limits; a joint
    /// whose range is wider than a turn is drawn from the one-turn window
    /// centred on its range.
    pub fn random_configuration<R: Rng + ?Sized>(&self, rng: &mut R) -> Vec<f64> {
        self.joints
            .iter()
            .map(|joint| sample_joint(joint, rng))
            .collect()
    }

    /// `q` with every value clamped into its joint's position limits.
    pub fn clamp_to_limits(&self, q: &mut [f64]) {
        for (joint, value) in self.joints.iter().zip(q.iter_mut()) {
            *value = joint.limits.clamp(*value);
        }
    }
}

/// Samples one joint value in its limits. Rotational joints are drawn from a
/// window one turn wide centred on the middle of their range (every
/// orientation reachable, none twice), unbounded prismatic ones from ±1 m
/// around their finite bound or zero, so the draw is always well defined.
pub(crate) fn sample_joint<R: Rng + ?Sized>(joint: &Joint, rng: &mut R) -> f64 {
    let half_window = if joint.is_rotational() {
        std::f64::consts::PI
    } else {
        1.0
    };
    let (lower, upper) = (joint.limits.lower, joint.limits.upper);
    let centre = match (lower.is_finite(), upper.is_finite()) {
        (true, true) => 0.5 * (lower + upper),
        (true, false) => lower + half_window,
        (false, true) => upper - half_window,
        (false, false) => 0.0,
    };
    let low = lower.max(centre - half_window);
    let high = upper.min(centre + half_window);
    if low >= high {
        return low;
    }
    rng.random_range(low..=high)
}
