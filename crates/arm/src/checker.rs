//! The joint-space checker: the core seams for a robot among obstacles.

// Numeric kernels index fixed-size coordinate and lane arrays by number.
#![allow(clippy::needless_range_loop)]

use std::cell::RefCell;

use fieldtree_collision::WorldSpec3;
use fieldtree_core::{
    Bounds, Clearance, MotionCheck, MotionValidity, PointValidity, PotentialField, Repulsion,
    RepulsionSource, RepulsiveField, StateSpace,
};
use fieldtree_kinematics::ChainFrames;
use nalgebra::{Isometry3, Point3};
use parry3d_f64::query::{self, ClosestPoints};

use crate::c5::C5Fast;
use crate::error::{ArmError, Diagnosis};
use crate::geometry::{self, V3};
use crate::model::{RobotModel, ShapeKind};
use crate::obstacles::{Obstacles, Solid, pose_of, robot_solid};
use crate::screen::{C5Screen, SCREEN_LANES};

/// Most shapes a checker holds (its buffers are fixed-size, so no query allocates).
pub const MAX_SHAPES: usize = 32;
/// Most checked shape pairs.
pub const MAX_PAIRS: usize = 256;
/// How many configurations the batched form checks at once.
pub const LANES: usize = 4;

/// What the certified motion check proves; see docs/arm.md for the proof.
pub const CERTIFICATE: &str = "swept-motion bound: along a straight joint motion every point of a shape moves at most \
sum_j |dq_j| * R_j (R_j its farthest distance from joint j's axis, over all configurations; relative to the \
other shape for self pairs), and the motion is split until each piece lies within clearance / bound of a \
checked configuration, for every shape-obstacle and checked shape pair";

/// One checked pair of shapes (`a` nearer the base).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ShapePair {
    pub a: usize,
    pub b: usize,
    /// The first joint that moves `b` relative to `a`.
    pub from_joint: usize,
}

/// Which implementation answers the hot queries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckPath {
    /// Chain forward kinematics and parry distance queries: any URDF robot.
    Generic,
    /// The C5's fused FK and capsule kernels (only when the model fits).
    Fast,
}

/// Distances at one configuration, metres, from
/// [`JointSpaceChecker::distances`]: per shape, the nearest obstacle
/// (negative or 0 in contact; `+∞` for base shapes, which never move, and
/// with no obstacles); per checked shape pair, the distance, exact below
/// 0.05 m and a lower bound above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distances {
    pub(crate) obstacle: [f64; MAX_SHAPES],
    pub(crate) nearest: [u32; MAX_SHAPES],
    pub(crate) pair: [f64; MAX_PAIRS],
}

impl Default for Distances {
    fn default() -> Self {
        Self {
            obstacle: [f64::INFINITY; MAX_SHAPES],
            nearest: [0; MAX_SHAPES],
            pair: [f64::INFINITY; MAX_PAIRS],
        }
    }
}

impl Distances {
    /// Distance from shape `s` to its nearest obstacle.
    pub fn shape_obstacle(&self, s: usize) -> f64 {
        self.obstacle[s]
    }

    /// Index of shape `s`'s nearest obstacle.
    pub fn nearest_obstacle(&self, s: usize) -> usize {
        self.nearest[s] as usize
    }

    /// Distance of checked shape pair `p` (the order of
    /// [`JointSpaceChecker::shape_pairs`]).
    pub fn pair(&self, p: usize) -> f64 {
        self.pair[p]
    }
}

/// The nearest obstacle to the robot, from [`JointSpaceChecker::nearest_obstacle`].
#[derive(Debug, Clone, PartialEq)]
pub struct NearestContact {
    /// The link.
    pub link: String,
    /// The obstacle's name.
    pub obstacle: String,
    /// Distance, metres (0 in contact).
    pub distance: f64,
}

thread_local! {
    static FRAMES: RefCell<Option<ChainFrames>> = const { RefCell::new(None) };
    /// The certified motion check's pending pieces `(t0, h0, t1, h1)`.
    static PIECES: RefCell<Vec<(f64, f64, f64, f64)>> = const { RefCell::new(Vec::new()) };
}

/// A robot model in a world of boxes and convex hulls, as the core seams
/// see it: the state space is the joint space within the position limits;
/// a state is valid when it is within the limits, no link touches an
/// obstacle and no checked pair of links touch.
///
/// Built once ([`JointSpaceChecker::new`]); queries allocate nothing. For
/// the JAKA C5 ([`JointSpaceChecker::jaka_c5`]) the hot queries take the
/// fast path ([`CheckPath::Fast`]); every robot has the generic path.
#[derive(Debug, Clone)]
pub struct JointSpaceChecker<const N: usize> {
    model: RobotModel,
    bounds: Bounds<N>,
    obstacles: Obstacles,
    solids: Vec<(Solid, Isometry3<f64>)>,
    moving: Vec<usize>,
    rates: Vec<[f64; N]>,
    distance_rates: Vec<[f64; N]>,
    pairs: Vec<ShapePair>,
    base_clearance: (f64, usize, usize),
    fast: Option<C5Fast>,
    /// The f32 screen of the fast path, for [`Self::point_valid_each`].
    screen: Option<C5Screen>,
    path: CheckPath,
}

impl JointSpaceChecker<6> {
    /// The JAKA C5 of `robots/` among the obstacles of `world`.
    ///
    /// # Errors
    /// As [`JointSpaceChecker::new`].
    pub fn jaka_c5(world: &WorldSpec3) -> Result<Self, ArmError> {
        Self::new(RobotModel::jaka_c5()?, world)
    }
}

impl<const N: usize> JointSpaceChecker<N> {
    /// A checker for `model` among the obstacles of `world`.
    ///
    /// # Errors
    /// [`ArmError::World`] for a bad spec, [`ArmError::JointCount`] when the
    /// chain does not have `N` joints, [`ArmError::UnboundedJoint`],
    /// [`ArmError::UnsupportedJoint`] (prismatic), [`ArmError::TooLarge`],
    /// and [`ArmError::ObstacleOverlapsBase`] when an obstacle touches a
    /// shape of a link fixed to the base.
    pub fn new(model: RobotModel, world: &WorldSpec3) -> Result<Self, ArmError> {
        let chain = model.chain();
        if chain.dof() != N {
            return Err(ArmError::JointCount {
                dof: chain.dof(),
                expected: N,
            });
        }
        if let Some(j) = model.revolute_only() {
            return Err(ArmError::UnsupportedJoint {
                joint: chain.joints()[j].name.clone(),
                kind: "prismatic",
            });
        }
        let limits = model.limits().joints();
        for (joint, limit) in chain.joints().iter().zip(limits) {
            for (bound, value) in [("lower", limit.lower), ("upper", limit.upper)] {
                if !value.is_finite() {
                    return Err(ArmError::UnboundedJoint {
                        joint: joint.name.clone(),
                        bound,
                        value,
                    });
                }
            }
        }
        let bounds = Bounds::new(
            std::array::from_fn(|i| limits[i].lower),
            std::array::from_fn(|i| limits[i].upper),
        );
        let shapes = model.shapes();
        if shapes.len() > MAX_SHAPES {
            return Err(ArmError::TooLarge {
                what: "collision shapes",
                value: shapes.len(),
                max: MAX_SHAPES,
            });
        }
        let obstacles = Obstacles::from_spec(world)?;
        let solids: Vec<_> = shapes.iter().map(|s| robot_solid(&s.kind)).collect();

        // Motion-bound radii R_{j,s} (docs/arm.md): of every point of the
        // shape (`rates`, for max_displacement), and of what its distances
        // depend on (`distance_rates`, for the certificate): a capsule's
        // distance to anything is its segment's minus the radius, 1-Lipschitz
        // in the segment's displacement, so its radius does not count.
        let joints = chain.joints();
        let motion_radii = |with_capsule_radius: bool| -> Vec<[f64; N]> {
            shapes
                .iter()
                .map(|shape| {
                    let mut r = [0.0; N];
                    let Some(k) = shape.carrier else {
                        return r;
                    };
                    let (points, radius) = shape.support();
                    let radius = match shape.kind {
                        ShapeKind::Capsule { .. } if !with_capsule_radius => 0.0,
                        _ => radius,
                    };
                    let axis = joints[k].axis.into_inner();
                    let axis = [axis.x, axis.y, axis.z];
                    let to_axis = points
                        .iter()
                        .map(|p| {
                            let along = geometry::dot(p, &axis);
                            geometry::norm(&geometry::sub(
                                p,
                                &[along * axis[0], along * axis[1], along * axis[2]],
                            ))
                        })
                        .fold(0.0, f64::max);
                    let to_origin = points.iter().map(geometry::norm).fold(0.0, f64::max);
                    r[k] = to_axis + radius;
                    let mut chain_length = 0.0;
                    for j in (0..k).rev() {
                        chain_length += joints[j + 1].origin.translation.vector.norm();
                        r[j] = chain_length + to_origin + radius;
                    }
                    r
                })
                .collect()
        };
        let rates = motion_radii(true);
        let distance_rates = motion_radii(false);

        let mut pairs = Vec::new();
        for &(la, lb) in model.checked_pairs() {
            for (sa, a) in shapes.iter().enumerate().filter(|(_, s)| s.link == la) {
                for (sb, b) in shapes.iter().enumerate().filter(|(_, s)| s.link == lb) {
                    let (sa, sb, a, b) = if a.carrier <= b.carrier {
                        (sa, sb, a, b)
                    } else {
                        (sb, sa, b, a)
                    };
                    let _ = b;
                    // Joint 1 turns a base shape symmetric about its axis
                    // into itself: it cannot change the pair's distance.
                    let from_joint = match a.carrier {
                        Some(k) => k + 1,
                        None if symmetric_about_first_axis(chain, &a.kind) => 1,
                        None => 0,
                    };
                    pairs.push(ShapePair {
                        a: sa,
                        b: sb,
                        from_joint,
                    });
                }
            }
        }
        if pairs.len() > MAX_PAIRS {
            return Err(ArmError::TooLarge {
                what: "checked shape pairs",
                value: pairs.len(),
                max: MAX_PAIRS,
            });
        }

        // The base never moves: its distance to every obstacle is a constant.
        let mut base_clearance = (f64::INFINITY, 0, 0);
        for (s, shape) in shapes.iter().enumerate() {
            if shape.carrier.is_some() {
                continue;
            }
            for (o, (solid, pose)) in obstacles.solids.iter().enumerate() {
                let (robot, local) = &solids[s];
                let d = query::distance(&pose_of(local), robot.shape(), pose, solid.shape())
                    .map_or(0.0, |d| d.distance);
                if d <= 0.0 {
                    return Err(ArmError::ObstacleOverlapsBase {
                        obstacle: obstacles.names[o].clone(),
                        link: model.link_name(shape.link).to_string(),
                        shape: shapes[..s].iter().filter(|x| x.link == shape.link).count(),
                        distance: d,
                    });
                }
                if d < base_clearance.0 {
                    base_clearance = (d, s, o);
                }
            }
        }
        let moving = (0..shapes.len())
            .filter(|&s| shapes[s].carrier.is_some())
            .collect();
        let fast = if N == 6 {
            let arms: Vec<[f64; 6]> = distance_rates
                .iter()
                .map(|r| std::array::from_fn(|j| r[j]))
                .collect();
            C5Fast::new(
                chain,
                shapes,
                &pairs,
                &std::array::from_fn(|i| bounds.lower[i]),
                &std::array::from_fn(|i| bounds.upper[i]),
                &arms,
                &obstacles,
            )
        } else {
            None
        };
        let screen = fast.as_ref().map(|f| C5Screen::new(f, &obstacles));
        let path = if fast.is_some() {
            CheckPath::Fast
        } else {
            CheckPath::Generic
        };
        Ok(Self {
            model,
            bounds,
            obstacles,
            solids,
            moving,
            rates,
            distance_rates,
            pairs,
            base_clearance,
            fast,
            screen,
            path,
        })
    }

    /// The same checker answering through `path`; asking for
    /// [`CheckPath::Fast`] on a model without a fast path keeps the generic one.
    pub fn with_path(mut self, path: CheckPath) -> Self {
        self.path = if self.fast.is_some() {
            path
        } else {
            CheckPath::Generic
        };
        self
    }

    /// Which path answers the hot queries.
    pub fn path(&self) -> CheckPath {
        self.path
    }

    /// The fast path and the obstacles it reads, for the fast path's own tests.
    #[cfg(test)]
    pub(crate) fn fast_parts(&self) -> Option<(&C5Fast, &Obstacles)> {
        self.fast.as_ref().map(|f| (f, &self.obstacles))
    }

    /// Whether the model has the C5 fast path.
    pub fn has_fast_path(&self) -> bool {
        self.fast.is_some()
    }

    /// The robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The obstacles' names, in the world spec's order.
    pub fn obstacle_names(&self) -> &[String] {
        &self.obstacles.names
    }

    /// The checked shape pairs as `(shape, shape)` indices into
    /// [`RobotModel::shapes`], in the order of [`Distances::pair`].
    pub fn shape_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.pairs.iter().map(|p| (p.a, p.b))
    }

    /// The checked shape pairs the build proved apart at every
    /// configuration within the limits (fast path only: a certified sweep of
    /// the one or two joints their distance depends on), as
    /// [`Self::shape_pairs`] names them. Validity does not test them and the
    /// motion certificate needs no step for them.
    pub fn pairs_apart_everywhere(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.pairs
            .iter()
            .enumerate()
            .filter(|(p, _)| self.fast.as_ref().is_some_and(|f| f.apart_everywhere(*p)))
            .map(|(_, pair)| (pair.a, pair.b))
    }

    fn with_frames<T>(&self, q: &[f64; N], f: impl FnOnce(&ChainFrames) -> T) -> T {
        FRAMES.with(|cell| {
            let mut slot = cell.borrow_mut();
            let frames = slot.get_or_insert_with(|| self.model.chain().new_frames());
            // Callers pass finite configurations of the chain's length, which
            // FK accepts; on anything else the frames keep their last values
            // and the callers have already answered (non-finite → invalid).
            let _ = self.model.chain().forward_kinematics(q, frames);
            f(frames)
        })
    }

    fn carrier_pose(frames: &ChainFrames, carrier: Option<usize>) -> Isometry3<f64> {
        carrier.map_or(Isometry3::identity(), |k| frames.joints()[k])
    }

    /// Distances at `q` through the generic path (chain FK and parry).
    pub fn distances_generic(&self, q: &[f64; N], out: &mut Distances) {
        if !q.iter().all(|v| v.is_finite()) {
            out.obstacle = [f64::NAN; MAX_SHAPES];
            out.pair = [f64::NAN; MAX_PAIRS];
            return;
        }
        self.with_frames(q, |frames| {
            let shapes = self.model.shapes();
            let mut poses = [parry3d_f64::math::Pose::IDENTITY; MAX_SHAPES];
            for (s, shape) in shapes.iter().enumerate() {
                poses[s] = pose_of(&(Self::carrier_pose(frames, shape.carrier) * self.solids[s].1));
            }
            for &s in &self.moving {
                let mut best = f64::INFINITY;
                let mut nearest = 0;
                for (o, (solid, pose)) in self.obstacles.solids.iter().enumerate() {
                    let d =
                        query::distance(&poses[s], self.solids[s].0.shape(), pose, solid.shape())
                            .map_or(0.0, |d| d.distance);
                    if d < best {
                        best = d;
                        nearest = o;
                    }
                }
                out.obstacle[s] = best;
                out.nearest[s] = nearest as u32;
            }
            for (p, pair) in self.pairs.iter().enumerate() {
                out.pair[p] = query::distance(
                    &poses[pair.a],
                    self.solids[pair.a].0.shape(),
                    &poses[pair.b],
                    self.solids[pair.b].0.shape(),
                )
                .map_or(0.0, |d| d.distance);
            }
        });
    }

    fn as6(q: &[f64; N]) -> [f64; 6] {
        std::array::from_fn(|i| if i < N { q[i] } else { 0.0 })
    }

    /// Distances at `q` through the fast path, or `None` without one.
    pub fn distances_fast(&self, q: &[f64; N], out: &mut Distances) -> Option<()> {
        let fast = self.fast.as_ref()?;
        let ends = fast.ends::<1, 4>(&[Self::as6(q)]);
        fast.lane_distances(&ends, 0, &self.obstacles, &self.pairs, out);
        Some(())
    }

    /// Distances at `q` through the checker's path.
    pub fn distances(&self, q: &[f64; N], out: &mut Distances) {
        match (&self.fast, self.path) {
            (Some(_), CheckPath::Fast) if q.iter().all(|v| v.is_finite()) => {
                let _ = self.distances_fast(q, out);
            }
            _ => self.distances_generic(q, out),
        }
    }

    fn free(&self, d: &Distances) -> bool {
        self.moving.iter().all(|&s| d.obstacle[s] > 0.0)
            && d.pair[..self.pairs.len()].iter().all(|&x| x > 0.0)
    }

    /// [`PointValidity::point_valid`] through the generic path.
    pub fn point_valid_generic(&self, q: &[f64; N]) -> bool {
        if !self.bounds.contains(q) {
            return false;
        }
        let mut d = Distances::default();
        self.distances_generic(q, &mut d);
        self.free(&d)
    }

    /// [`PointValidity::point_valid`] through the fast path (`None` without one).
    pub fn point_valid_fast(&self, q: &[f64; N]) -> Option<bool> {
        let fast = self.fast.as_ref()?;
        if !self.bounds.contains(q) {
            return Some(false);
        }
        Some(fast.valid::<1, 4>(&[Self::as6(q)], &self.obstacles)[0])
    }

    /// Point validity of [`LANES`] configurations at once: the fast path
    /// computes their FK and capsule end points in structure-of-arrays lanes.
    pub fn point_valid_batch(&self, qs: &[[f64; N]; LANES]) -> [bool; LANES] {
        let inside: [bool; LANES] = std::array::from_fn(|l| self.bounds.contains(&qs[l]));
        match (&self.fast, self.path) {
            (Some(fast), CheckPath::Fast) => {
                let q6: [[f64; 6]; LANES] = std::array::from_fn(|l| Self::as6(&qs[l]));
                let free = fast.valid::<LANES, 3>(&q6, &self.obstacles);
                std::array::from_fn(|l| inside[l] && free[l])
            }
            _ => std::array::from_fn(|l| inside[l] && self.point_valid_generic(&qs[l])),
        }
    }

    /// Point validity of every configuration of `qs`, written to `out[i]`:
    /// the same answers as [`PointValidity::point_valid`], configuration by
    /// configuration, bit for bit.
    ///
    /// On the fast path the configurations go through the f32 screen
    /// [`SCREEN_LANES`] at a time (the last chunk padded): each test answers
    /// apart, touching, or unsure by a margin above its f32 rounding error,
    /// and only the configurations the screen cannot decide take the exact
    /// f64 check (docs/arm.md, "The f32 screen"). Otherwise one by one.
    ///
    /// # Returns
    /// How many configurations the exact check decided (all of them on the
    /// generic path): a figure of the screen's work, not of the answers.
    ///
    /// # Lengths
    /// Only the common prefix is answered: `min(qs.len(), out.len())`
    /// configurations; the rest of `out` is left as it is. No panic.
    ///
    /// # Example
    /// ```
    /// use fieldtree_arm::JointSpaceChecker;
    /// use fieldtree_collision::WorldSpec3;
    /// use fieldtree_core::PointValidity;
    ///
    /// let world: WorldSpec3 = toml::from_str(r#"
    ///     bounds = { min = [-1.5, -1.5, -0.1], max = [1.5, 1.5, 1.5] }
    ///     [[obstacles]]
    ///     shape = "box"
    ///     min = [0.5, -0.3, 0.0]
    ///     max = [0.6, 0.3, 0.5]
    /// "#)?;
    /// let c5 = JointSpaceChecker::jaka_c5(&world)?;
    /// let up = [0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0];
    /// let qs = [up, [0.0; 6], [f64::NAN; 6]];
    /// let mut out = [false; 3];
    /// c5.point_valid_each(&qs, &mut out);
    /// assert_eq!(out, [true, false, false]);
    /// for (q, valid) in qs.iter().zip(out) {
    ///     assert_eq!(c5.point_valid(q), valid);
    /// }
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn point_valid_each(&self, qs: &[[f64; N]], out: &mut [bool]) -> usize {
        let n = qs.len().min(out.len());
        let (qs, out) = (&qs[..n], &mut out[..n]);
        let (Some(fast), Some(screen), CheckPath::Fast) = (&self.fast, &self.screen, self.path)
        else {
            for (q, o) in qs.iter().zip(out.iter_mut()) {
                *o = self.point_valid_generic(q);
            }
            return n;
        };
        let mut exact = 0;
        for (qs, out) in qs.chunks(SCREEN_LANES).zip(out.chunks_mut(SCREEN_LANES)) {
            // Lanes beyond the chunk, out of the limits or not finite (the
            // limits test rejects NaN) are the screen's `decided` ones.
            let decided: [bool; SCREEN_LANES] =
                std::array::from_fn(|l| qs.get(l).is_none_or(|q| !self.bounds.contains(q)));
            let q6: [[f64; 6]; SCREEN_LANES] =
                std::array::from_fn(|l| qs.get(l).map_or([0.0; 6], Self::as6));
            let (valid, n) = screen.valid(fast, &self.obstacles, &q6, &decided);
            exact += n;
            out.copy_from_slice(&valid[..out.len()]);
        }
        exact
    }

    /// Distances of [`LANES`] configurations through the checker's path.
    fn distances_batch(&self, qs: &[[f64; N]; LANES], out: &mut [Distances; LANES]) {
        match (&self.fast, self.path) {
            (Some(fast), CheckPath::Fast) if qs.iter().flatten().all(|v| v.is_finite()) => {
                let q6: [[f64; 6]; LANES] = std::array::from_fn(|l| Self::as6(&qs[l]));
                let ends = fast.ends::<LANES, 3>(&q6);
                for (l, o) in out.iter_mut().enumerate() {
                    fast.lane_distances(&ends, l, &self.obstacles, &self.pairs, o);
                }
            }
            _ => {
                for (q, o) in qs.iter().zip(out.iter_mut()) {
                    self.distances_generic(q, o);
                }
            }
        }
    }

    /// A bound, metres, on how far any point of any link the joints move
    /// can travel while each joint `j` moves by at most `|delta[j]|`: the
    /// lever arms the motion certificate uses. It turns a joint-space
    /// tolerance (a blend's chord against its arc) into the workspace
    /// clearance that tolerance needs.
    pub fn max_displacement(&self, delta: &[f64; N]) -> f64 {
        self.moving
            .iter()
            .map(|&s| {
                (0..N)
                    .map(|j| self.rates[s][j] * delta[j].abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    /// Per-shape and per-pair motion rates (metres per unit of the motion
    /// parameter) of the motion `a → b`.
    fn motion_rates(&self, a: &[f64; N], b: &[f64; N]) -> ([f64; MAX_SHAPES], [f64; MAX_PAIRS]) {
        let delta: [f64; N] = std::array::from_fn(|i| (b[i] - a[i]).abs());
        let mut shape = [0.0; MAX_SHAPES];
        for &s in &self.moving {
            shape[s] = (0..N).map(|j| self.distance_rates[s][j] * delta[j]).sum();
        }
        let mut pair = [0.0; MAX_PAIRS];
        for (p, sp) in self.pairs.iter().enumerate() {
            pair[p] = (sp.from_joint..N)
                .map(|j| self.distance_rates[sp.b][j] * delta[j])
                .sum();
        }
        (shape, pair)
    }

    /// The half-width (in motion parameter) of the piece around a checked
    /// configuration that its distances certify free; `≤ 0` in contact.
    fn safe_radius(
        &self,
        d: &Distances,
        shape: &[f64; MAX_SHAPES],
        pair: &[f64; MAX_PAIRS],
    ) -> f64 {
        let mut h = f64::INFINITY;
        for &s in &self.moving {
            let x = d.obstacle[s];
            if !is_positive(x) {
                return -1.0;
            }
            if shape[s] > 0.0 {
                h = h.min(x / shape[s]);
            }
        }
        let apart = |p: usize| match (&self.fast, self.path) {
            (Some(fast), CheckPath::Fast) => fast.apart_everywhere(p),
            _ => false,
        };
        for p in 0..self.pairs.len() {
            if apart(p) {
                continue;
            }
            let x = d.pair[p];
            if !is_positive(x) {
                return -1.0;
            }
            if pair[p] > 0.0 {
                h = h.min(x / pair[p]);
            }
        }
        h
    }

    /// The certified motion check; see [`CERTIFICATE`] and docs/arm.md.
    fn certified_motion(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        if !(self.bounds.contains(a) && self.bounds.contains(b)) {
            return false;
        }
        let at = |t: f64| -> [f64; N] { std::array::from_fn(|i| a[i] + t * (b[i] - a[i])) };
        // Both ends within the limits are finite: the build refuses
        // unbounded joints, and NaN is within no limit.
        // `enough[l]`: a radius that covers the pieces on either side of
        // lane l's point (their width). The fast path stops looking for a
        // smaller radius there, so every test whose cheap lower bound
        // already clears it skips its exact kernel; the pieces covered are
        // the same as with the exact radius.
        match (&self.fast, self.path) {
            (Some(fast), CheckPath::Fast) => {
                let delta: [f64; N] = std::array::from_fn(|i| b[i] - a[i]);
                let rates = fast.rates(&Self::as6(&delta));
                // The lanes' FK and end points together, then their radii
                // with exact kernels only where they can matter.
                Self::cover(|ts, enough, out| {
                    let q6: [[f64; 6]; LANES] = std::array::from_fn(|l| Self::as6(&at(ts[l])));
                    *out = fast.safe_radii::<LANES, 3>(&q6, &self.obstacles, &rates, enough);
                })
            }
            _ => {
                let (shape_rate, pair_rate) = self.motion_rates(a, b);
                Self::cover(|ts, _, out| {
                    let qs: [[f64; N]; LANES] = std::array::from_fn(|l| at(ts[l]));
                    let mut d = [Distances::default(); LANES];
                    self.distances_batch(&qs, &mut d);
                    for l in 0..LANES {
                        out[l] = self.safe_radius(&d[l], &shape_rate, &pair_rate);
                    }
                })
            }
        }
    }

    /// Whether the pieces certified free by `radius` cover the motion
    /// parameter's `[0, 1]`: `radius(ts, enough, out)` gives at each of
    /// [`LANES`] parameters the half-width certified free there, `≤ 0` in
    /// contact; it may stop at `enough`, beyond which that point covers
    /// nothing more. Cuts uncovered pieces at interior points, depth
    /// first, [`LANES`] points a batch: up to [`LANES`] pieces one point
    /// each, or fewer pieces several points each, spread over the part of
    /// each piece its end points' radii leave uncovered (docs/arm.md).
    fn cover(mut radius: impl FnMut(&[f64; LANES], &[f64; LANES], &mut [f64; LANES])) -> bool {
        // First batch: the two ends and two interior points, a third apart.
        let ts = [0.0, 1.0, 1.0 / 3.0, 2.0 / 3.0];
        let mut h = [0.0; LANES];
        radius(&ts, &[FIRST_ENOUGH; LANES], &mut h);
        if h.iter().any(|&x| !is_positive(x)) {
            return false;
        }
        let sorted = [(0.0, h[0]), (ts[2], h[2]), (ts[3], h[3]), (1.0, h[1])];
        // Most motions the first batch covers whole: no pieces to cut, so
        // no need of the thread's stack either.
        if sorted
            .windows(2)
            .all(|w| overlap(w[0].1, w[1].1, w[1].0 - w[0].0))
        {
            return true;
        }
        // Uncovered pieces (t0, h0, t1, h1), depth first, on this thread's
        // reused stack (allocated once; never cleared element by element).
        const CAPACITY: usize = 256;
        PIECES.with(|cell| {
            let mut stack = cell.borrow_mut();
            stack.clear();
            stack.reserve(CAPACITY);
            for w in sorted.windows(2) {
                let ((t0, h0), (t1, h1)) = (w[0], w[1]);
                if !overlap(h0, h1, t1 - t0) {
                    stack.push((t0, h0, t1, h1));
                }
            }
            let mut evaluations = LANES;
            while !stack.is_empty() {
                let take = stack.len().min(LANES);
                let mut pieces = [(0.0, 0.0, 0.0, 0.0); LANES];
                let from = stack.len() - take;
                pieces[..take].copy_from_slice(&stack[from..]);
                stack.truncate(from);
                // Every lane does work: fewer pieces than lanes share the
                // lanes out, each piece cut at `n` points (`place_points`),
                // so a lone uncovered piece gets four points in one batch
                // instead of one point a batch. `n[p]`: piece p's points,
                // lanes in piece order.
                let mut n = [0usize; LANES];
                for (p, count) in n.iter_mut().enumerate().take(take) {
                    *count = LANES / take + usize::from(p < LANES % take);
                }
                let mut ts = [0.0; LANES];
                let mut enough = [0.0; LANES];
                let mut l = 0;
                for p in 0..take {
                    let (t0, h0, t1, h1) = pieces[p];
                    place_points(
                        t0,
                        h0,
                        t1,
                        h1,
                        &mut ts[l..l + n[p]],
                        &mut enough[l..l + n[p]],
                    );
                    l += n[p];
                }
                let mut hm = [0.0; LANES];
                radius(&ts, &enough, &mut hm);
                evaluations += LANES;
                let mut l = 0;
                for p in 0..take {
                    let (t0, h0, t1, h1) = pieces[p];
                    if t1 - t0 < 1e-12 || evaluations > 200_000 {
                        return false;
                    }
                    // Neighbouring checked points, left to right.
                    let mut left = (t0, h0);
                    for _ in 0..n[p] {
                        let (m, h) = (ts[l], hm[l]);
                        l += 1;
                        if !is_positive(h) {
                            return false;
                        }
                        if !overlap(left.1, h, m - left.0) {
                            if stack.len() == CAPACITY {
                                return false;
                            }
                            stack.push((left.0, left.1, m, h));
                        }
                        left = (m, h);
                    }
                    if !overlap(left.1, h1, t1 - left.0) {
                        if stack.len() == CAPACITY {
                            return false;
                        }
                        stack.push((left.0, left.1, t1, h1));
                    }
                }
            }
            true
        })
    }

    /// The nearest obstacle to any link at `q`, with the link's and the
    /// obstacle's names; `None` without obstacles.
    pub fn nearest_obstacle(&self, q: &[f64; N]) -> Option<NearestContact> {
        if self.obstacles.len() == 0 {
            return None;
        }
        let mut d = Distances::default();
        self.distances(q, &mut d);
        let (mut best, mut shape, mut obstacle) = self.base_clearance;
        for &s in &self.moving {
            if d.obstacle[s] < best {
                best = d.obstacle[s];
                shape = s;
                obstacle = d.nearest[s] as usize;
            }
        }
        Some(NearestContact {
            link: self
                .model
                .link_name(self.model.shapes()[shape].link)
                .to_string(),
            obstacle: self.obstacles.names[obstacle].clone(),
            distance: best.max(0.0),
        })
    }

    /// The first problem with `q`, in this order: a non-finite value, a
    /// joint outside its limits, a link touching an obstacle, two checked
    /// links touching; `None` when `q` is valid. Uses the generic path.
    pub fn diagnose(&self, q: &[f64; N]) -> Option<Diagnosis> {
        let joints = self.model.chain().joints();
        for i in 0..N {
            let joint = joints[i].name.clone();
            let value = q[i];
            if !value.is_finite() {
                return Some(Diagnosis::NotFinite { joint, value });
            }
            for (bound, limit, outside) in [
                ("lower", self.bounds.lower[i], value < self.bounds.lower[i]),
                ("upper", self.bounds.upper[i], value > self.bounds.upper[i]),
            ] {
                if outside {
                    return Some(Diagnosis::OutsideLimits {
                        joint,
                        value,
                        bound,
                        limit,
                    });
                }
            }
        }
        let mut d = Distances::default();
        self.distances_generic(q, &mut d);
        let shapes = self.model.shapes();
        let link = |s: usize| self.model.link_name(shapes[s].link).to_string();
        if let Some(&s) = self
            .moving
            .iter()
            .filter(|&&s| d.obstacle[s] <= 0.0)
            .min_by(|&&x, &&y| d.obstacle[x].total_cmp(&d.obstacle[y]))
        {
            return Some(Diagnosis::ObstacleContact {
                link: link(s),
                obstacle: self.obstacles.names[d.nearest[s] as usize].clone(),
                distance: d.obstacle[s],
            });
        }
        for (p, pair) in self.pairs.iter().enumerate() {
            if d.pair[p] <= 0.0 {
                return Some(Diagnosis::SelfContact {
                    link_a: link(pair.a),
                    link_b: link(pair.b),
                    distance: d.pair[p],
                });
            }
        }
        None
    }

    /// `Ok` when `q` is valid, else [`ArmError::InvalidConfiguration`] with
    /// `role` (for example `"start"`) and the [`Diagnosis`].
    ///
    /// # Errors
    /// As described.
    pub fn check_configuration(&self, role: &str, q: &[f64; N]) -> Result<(), ArmError> {
        match self.diagnose(q) {
            None => Ok(()),
            Some(problem) => Err(ArmError::InvalidConfiguration {
                role: role.to_string(),
                q: q.to_vec(),
                problem,
            }),
        }
    }
}

impl<const N: usize> StateSpace<N> for JointSpaceChecker<N> {
    /// The joint position limits.
    fn bounds(&self) -> &Bounds<N> {
        &self.bounds
    }
}

impl<const N: usize> PointValidity<N> for JointSpaceChecker<N> {
    /// Within the limits, no link touching an obstacle, no checked pair of
    /// links touching.
    #[inline]
    fn point_valid(&self, q: &[f64; N]) -> bool {
        match self.path {
            CheckPath::Fast if q.iter().all(|v| v.is_finite()) => {
                self.point_valid_fast(q).unwrap_or(false)
            }
            _ => self.point_valid_generic(q),
        }
    }
}

impl<const N: usize> MotionValidity<N> for JointSpaceChecker<N> {
    /// Certified conservative: a motion reported free is free.
    fn motion_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        self.certified_motion(a, b)
    }

    fn motion_check(&self) -> MotionCheck {
        MotionCheck::Certified { how: CERTIFICATE }
    }
}

impl<const N: usize> Clearance<N> for JointSpaceChecker<N> {
    /// Distance, metres, from the links the joints move to the nearest
    /// obstacle; 0 in contact. Self-contact is not clearance. The links fixed
    /// to the base are left out: their distance is the same in every
    /// configuration (the build refuses an obstacle touching them), so it
    /// says nothing about one, and a base standing 2 mm above its table would
    /// otherwise be every path's minimum clearance.
    /// [`JointSpaceChecker::nearest_obstacle`] still names them.
    fn clearance(&self, q: &[f64; N]) -> f64 {
        let mut d = Distances::default();
        self.distances(q, &mut d);
        self.moving
            .iter()
            .map(|&s| d.obstacle[s])
            .fold(f64::INFINITY, f64::min)
            .max(0.0)
    }

    /// A certified lower bound, within 10 %, on the smallest clearance along
    /// the motion: configurations are taken so close that the swept-motion
    /// bound between them is at most a tenth of the clearance there.
    fn motion_clearance(&self, a: &[f64; N], b: &[f64; N]) -> f64 {
        let (rate, _) = self.motion_rates(a, b);
        let mut d = Distances::default();
        let mut best = f64::INFINITY;
        let mut t = 0.0;
        for _ in 0..1_000_000 {
            let q: [f64; N] = std::array::from_fn(|i| a[i] + t * (b[i] - a[i]));
            self.distances(&q, &mut d);
            let mut h = f64::INFINITY;
            for &s in &self.moving {
                let x = d.obstacle[s].max(0.0);
                if rate[s] > 0.0 {
                    h = h.min(0.1 * x / rate[s]);
                }
                best = best.min(0.9 * x);
            }
            if best <= 0.0 || h < 1e-9 {
                return best.max(0.0);
            }
            if t >= 1.0 {
                break;
            }
            t = (t + h).min(1.0);
        }
        best
    }
}

impl<const N: usize> PotentialField<N> for JointSpaceChecker<N> {
    /// Repulsion in joint space. For each moving shape and each obstacle
    /// within the field's reach, the Cartesian force `f` of the field
    /// (metres: `influence` and `unit` are workspace lengths, `gain` is in
    /// field units) acts on the shape's point nearest the obstacle, and is
    /// mapped to joints by `Jᵀ f / ‖J‖²_F`, `J` that point's positional
    /// Jacobian: a joint displacement in radians that moves the point by at
    /// most `|f|` to first order. `closest` is the smallest link–obstacle
    /// distance (metres) among the acting ones.
    fn repulsion(&self, q: &[f64; N], field: &RepulsiveField) -> Repulsion<N> {
        let mut out = Repulsion::NONE;
        if !q.iter().all(|v| v.is_finite()) {
            return out;
        }
        self.with_frames(q, |frames| {
            let joints = self.model.chain().joints();
            for &s in &self.moving {
                let shape = &self.model.shapes()[s];
                let Some(k) = shape.carrier else { continue };
                let pose = pose_of(&(Self::carrier_pose(frames, shape.carrier) * self.solids[s].1));
                for (o, (solid, opose)) in self.obstacles.solids.iter().enumerate() {
                    let (centre, reach) = self.obstacles.spheres[o];
                    let margin = match field.source {
                        RepulsionSource::Surface => field.influence,
                        RepulsionSource::Centre => reach,
                    };
                    let Ok(points) = query::closest_points(
                        &pose,
                        self.solids[s].0.shape(),
                        opose,
                        solid.shape(),
                        margin,
                    ) else {
                        continue;
                    };
                    let (x, direction, distance): (V3, V3, f64) = match points {
                        ClosestPoints::Disjoint => continue,
                        ClosestPoints::WithinMargin(ps, po) => {
                            let x = [ps.x, ps.y, ps.z];
                            let away = geometry::sub(&x, &[po.x, po.y, po.z]);
                            let n = geometry::norm(&away);
                            if n == 0.0 {
                                continue;
                            }
                            (x, [away[0] / n, away[1] / n, away[2] / n], n)
                        }
                        ClosestPoints::Intersecting => {
                            let c = pose.translation;
                            let x = [c.x, c.y, c.z];
                            let away = geometry::sub(&x, &centre);
                            let n = geometry::norm(&away);
                            if n == 0.0 {
                                continue;
                            }
                            (x, [away[0] / n, away[1] / n, away[2] / n], 0.0)
                        }
                    };
                    let (magnitude, closest) = match field.source {
                        RepulsionSource::Surface if distance <= 0.0 => {
                            (Repulsion::<N>::inside_magnitude(field), 0.0)
                        }
                        RepulsionSource::Surface => (field.magnitude_at(distance), distance),
                        RepulsionSource::Centre => {
                            let dc = geometry::norm(&geometry::sub(&x, &centre));
                            if dc >= reach || dc == 0.0 {
                                continue;
                            }
                            (field.magnitude_at(dc), dc)
                        }
                    };
                    if magnitude == 0.0 {
                        continue;
                    }
                    let f = [
                        direction[0] * magnitude,
                        direction[1] * magnitude,
                        direction[2] * magnitude,
                    ];
                    let mut tau = [0.0; N];
                    let mut norm2 = 0.0;
                    for j in 0..=k {
                        let frame = &frames.joints()[j];
                        let w = frame.rotation * joints[j].axis.into_inner();
                        let o_j = frame.translation.vector;
                        let r = Point3::from(x).coords - o_j;
                        let col = w.cross(&r);
                        let col = [col.x, col.y, col.z];
                        tau[j] = geometry::dot(&col, &f);
                        norm2 += geometry::dot(&col, &col);
                    }
                    if norm2 <= 1e-18 {
                        continue;
                    }
                    for j in 0..N {
                        out.force[j] += tau[j] / norm2;
                    }
                    out.closest = out.closest.min(closest);
                    out.acting += 1;
                }
            }
        });
        out
    }
}

/// Whether a base shape is its own image under every rotation about joint
/// 1's axis: a cylinder on that axis, or a capsule (sphere) whose segment
/// lies on it.
fn symmetric_about_first_axis(chain: &fieldtree_kinematics::Chain, kind: &ShapeKind) -> bool {
    let joint = &chain.joints()[0];
    let frame = joint.origin;
    let o = frame.translation.vector;
    let w = frame.rotation * joint.axis.into_inner();
    let on_axis = |p: &nalgebra::Vector3<f64>| (p - o).cross(&w).norm() < 1e-12;
    match kind {
        ShapeKind::Cylinder { pose, .. } => {
            let along = pose.rotation * nalgebra::Vector3::z();
            along.cross(&w).norm() < 1e-12 && on_axis(&pose.translation.vector)
        }
        ShapeKind::Capsule { p0, p1, .. } => {
            on_axis(&nalgebra::Vector3::from(*p0)) && on_axis(&nalgebra::Vector3::from(*p1))
        }
        _ => false,
    }
}

/// `x > 0`, false for NaN (a distance of NaN is never free).
#[inline(always)]
fn is_positive(x: f64) -> bool {
    x > 0.0
}

/// Relative margin by which two neighbouring free intervals must overlap:
/// radii exactly equal to the distances to a contact between two checked
/// points make the intervals meet at the contact, and a sum rounded up by an
/// ulp would pass it. 16 ε is far above that rounding and far below any
/// tolerance of the model.
const COVER_SLACK: f64 = 16.0 * f64::EPSILON;

/// Whether free half-widths `h0` and `h1` at two checked points `gap` apart
/// leave nothing between them unchecked, with [`COVER_SLACK`] to spare.
#[inline(always)]
fn overlap(h0: f64, h1: f64, gap: f64) -> bool {
    h0 + h1 > gap * (1.0 + COVER_SLACK)
}

/// The first batch's `enough`: its points are a third apart, and two
/// neighbours capped at a quarter still overlap by half a spacing, while a
/// cap below a third lets more of the fast path's cheap bounds clear it
/// (docs/performance.md, `armcover`).
const FIRST_ENOUGH: f64 = 0.25;

/// The smallest radius a new point needs to join a checked neighbour `gap`
/// away whose radius is `h` under [`overlap`], with as much slack again to
/// spare: the `enough` to ask for there (a larger cap only costs kernels).
#[inline(always)]
fn reach(gap: f64, h: f64) -> f64 {
    gap * (1.0 + 2.0 * COVER_SLACK) - h
}

/// Where to check the uncovered piece between checked points `t0 < t1`
/// (radii `h0`, `h1`): `ts.len()` points in increasing order, and each
/// one's `enough`. The points go where the end points' radii leave the
/// piece uncovered, `[t0 + h0, t1 − h1]`: with three or more points, one
/// on each boundary (it joins its end's piece whenever its own radius is
/// positive) and the rest evenly between; with one or two, evenly inside
/// it, so a contact in the gap is landed on rather than only approached.
/// When the radii leave no such gap (their sum is within [`COVER_SLACK`]
/// of the width, or rounding puts a boundary outside the piece), evenly
/// over the whole piece.
#[inline(always)]
fn place_points(t0: f64, h0: f64, t1: f64, h1: f64, ts: &mut [f64], enough: &mut [f64]) {
    let n = ts.len();
    let (lo, hi) = (t0 + h0, t1 - h1);
    if t0 < lo && lo < hi && hi < t1 {
        if n >= 3 {
            let width = (hi - lo) / (n - 1) as f64;
            for i in 0..n {
                ts[i] = if i == n - 1 {
                    hi
                } else {
                    lo + i as f64 * width
                };
                enough[i] = width;
            }
            enough[0] = enough[0].max(reach(lo - t0, h0));
            enough[n - 1] = enough[n - 1].max(reach(t1 - hi, h1));
        } else {
            // An interior point's neighbours are the gap's other points or
            // the piece's ends, whose radii stop at the boundaries.
            let width = (hi - lo) / (n + 1) as f64;
            for i in 0..n {
                let m = lo + (i + 1) as f64 * width;
                ts[i] = m;
                enough[i] = reach(width, 0.0)
                    .max(reach(m - t0, h0))
                    .max(reach(t1 - m, h1));
            }
        }
        return;
    }
    // The sub-pieces' width: a radius that covers the sub-pieces on either
    // side of a point.
    let width = (t1 - t0) / (n + 1) as f64;
    for i in 0..n {
        ts[i] = t0 + (i + 1) as f64 * width;
        enough[i] = width;
    }
}

#[cfg(test)]
mod tests {
    use super::{JointSpaceChecker, LANES};

    /// The cover with `radius(t)` as the radius certified at `t`, capped at
    /// `enough` as the fast path may cap it. Records every `(t, h)`
    /// evaluated and the number of batches.
    fn run_cover(radius: impl Fn(f64) -> f64) -> (bool, Vec<(f64, f64)>, usize) {
        let mut seen = Vec::new();
        let mut batches = 0;
        let free = JointSpaceChecker::<6>::cover(|ts, enough, out| {
            batches += 1;
            for l in 0..LANES {
                out[l] = radius(ts[l]).min(enough[l]);
                seen.push((ts[l], out[l]));
            }
        });
        (free, seen, batches)
    }

    /// The radius of a 1-Lipschitz clearance with zeros at `contacts`, less
    /// `margin`.
    fn clearance(contacts: &[f64], margin: f64) -> impl Fn(f64) -> f64 + '_ {
        move |t| {
            contacts
                .iter()
                .map(|c| (t - c).abs())
                .fold(f64::INFINITY, f64::min)
                - margin
        }
    }

    /// Whether the open intervals `(t − h, t + h)` cover `[0, 1]`, checked
    /// independently of the cover's own bookkeeping: the checked points in
    /// order run from 0 to 1 and every two neighbours' intervals overlap,
    /// `t₂ − t₁ < h₁ + h₂`. (Not by comparing `t − h` with `t + h`: those
    /// round at the ulp of `t`, more than the overlap a cover capped at
    /// just enough keeps on a narrow piece; the difference of two near
    /// parameters is exact.)
    fn covers(seen: &[(f64, f64)]) -> bool {
        let mut points = seen.to_vec();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        points.dedup_by(|b, a| a.0 == b.0 && a.1 == b.1);
        points.first().is_some_and(|p| p.0 == 0.0)
            && points.last().is_some_and(|p| p.0 == 1.0)
            && points.iter().all(|p| p.1 > 0.0)
            && points.windows(2).all(|w| w[1].0 - w[0].0 < w[0].1 + w[1].1)
    }

    #[test]
    fn a_free_answer_always_has_its_cover_and_a_contact_is_never_passed() {
        for i in 0..400 {
            let x = i as f64 / 400.0;
            // Contacts outside [0, 1] at many distances: free motions.
            let outside = [-0.01 - 0.5 * x, 1.01 + 0.3 * x];
            let (ok, seen, _) = run_cover(clearance(&outside, 0.0));
            assert!(ok && covers(&seen), "contacts at {outside:?}");
            // A contact inside: blocked (the radius shrinks to 0 there). The
            // radius is 0.999 of the distance to it, as a clearance computed
            // with rounding is a hair below the exact one: with the exact
            // `|t − c|` two neighbours' intervals can meet at `c` itself, and
            // their sum rounded up by an ulp would cover it.
            let inside = [0.001 + 0.998 * x];
            let (ok, seen, _) = run_cover(|t| 0.999 * clearance(&inside, 0.0)(t));
            assert!(!ok, "contact at {inside:?} passed ({} points)", seen.len());
            // A margin makes a near miss a contact.
            let near = [1.0 + 1e-4 + 0.01 * x];
            assert!(
                !run_cover(clearance(&near, 0.02)).0,
                "near miss {near:?} passed"
            );
        }
    }

    #[test]
    fn a_lone_uncovered_gap_gets_every_lane() {
        // Smallest radius at t = 0.5: after the first batch (t = 0, 1, 1/3,
        // 2/3) only the middle third is uncovered, and the second batch
        // cuts it at four distinct points, not one.
        let (ok, seen, batches) = run_cover(|t| 0.02 + 0.8 * (t - 0.5).abs());
        assert!(ok && covers(&seen));
        assert!(batches >= 2);
        let second: Vec<f64> = seen[LANES..2 * LANES].iter().map(|s| s.0).collect();
        for w in second.windows(2) {
            assert!(w[0] < w[1], "{second:?}");
        }
        assert!(second[0] > 1.0 / 3.0 && second[LANES - 1] < 2.0 / 3.0);
        // Radius-aware: the outer two lie on the boundaries of the pieces
        // t = 1/3 and 2/3 certify, where the gap begins and ends.
        let (h13, h23) = (seen[2].1, seen[3].1);
        assert_eq!(second[0], 1.0 / 3.0 + h13);
        assert_eq!(second[LANES - 1], 2.0 / 3.0 - h23);
    }

    /// A small deterministic generator for the randomised cover tests.
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn random_clearances_are_covered_when_free_and_never_passed_when_blocked() {
        let mut rng = Lcg(7);
        let (mut free, mut blocked) = (0, 0);
        for _ in 0..3000 {
            // One to three contacts anywhere in [−0.5, 1.5], a clearance
            // of slope `slope` ≤ 1 (the certified radius is never above the
            // distance to a contact), a margin sometimes.
            let count = 1 + (3.0 * rng.next()) as usize;
            let contacts: Vec<f64> = (0..count).map(|_| -0.5 + 2.0 * rng.next()).collect();
            let slope = 0.05 + 0.95 * rng.next();
            let margin = if rng.next() < 0.3 {
                0.01 * rng.next()
            } else {
                0.0
            };
            let inside = contacts
                .iter()
                .any(|c| (-margin..=1.0 + margin).contains(c));
            let (ok, seen, _) = run_cover(|t| slope * 0.999 * clearance(&contacts, margin)(t));
            if inside {
                assert!(!ok, "contact in {contacts:?} (margin {margin}) passed");
                blocked += 1;
            } else if ok {
                assert!(covers(&seen), "free without a cover: {contacts:?}");
                free += 1;
            }
        }
        assert!(
            free > 500 && blocked > 500,
            "a mix: {free} free, {blocked} blocked"
        );
    }

    #[test]
    fn a_radius_too_small_everywhere_bails_out_on_evaluations() {
        // Positive everywhere (free) but needing ~10⁹ points: the cover
        // gives up, blocked, after its 200 000 evaluations.
        let (ok, seen, _) = run_cover(|_| 1e-9);
        assert!(!ok);
        assert!(
            seen.len() > 200_000 && seen.len() <= 200_000 + 2 * LANES,
            "{}",
            seen.len()
        );
    }

    #[test]
    fn a_radius_shrinking_to_an_unchecked_zero_bails_out_on_width() {
        // A contact exactly at c that no checked point lands on: the
        // pieces around it shrink geometrically, and the cover gives up
        // when one is narrower than 1e-12, long before 200 000 evaluations.
        let c = 0.123_456_789_012_345_6;
        let (ok, seen, _) = run_cover(|t| 0.5 * (t - c).abs());
        assert!(!ok);
        assert!(
            seen.iter().all(|&(_, h)| h > 0.0),
            "a contact was landed on"
        );
        assert!(seen.len() < 10_000, "{} evaluations", seen.len());
    }
}
