//! The JAKA C5 fast path: modified-DH forward kinematics of all six frames
//! written out for the C5's twist pattern (0, π/2, 0, 0, π/2, −π/2), fused
//! with the capsule tests, in structure-of-arrays lanes (`[f64; L]` per
//! coordinate) so one loop body serves one configuration (`L = 1`) or
//! several of one motion at once, and the compiler vectorises the lanes.
//! Allocation-free; built only when the model matches the C5's structure.

// Numeric kernels index fixed-size coordinate and lane arrays by number.
#![allow(clippy::needless_range_loop)]

use fieldtree_kinematics::{Chain, JointKind};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::Capsule;

use crate::checker::{Distances, ShapePair};
use crate::geometry::{self, Obb, V3};
use crate::model::{LinkShape, ShapeKind};
use crate::obstacles::{Obstacles, vector};

/// Most moving capsules the fast path holds.
pub(crate) const MAX_CAPS: usize = 16;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Twist {
    Zero,
    Plus,
    Minus,
}

/// The C5's `α(i−1)` of Table 4 read as modified DH.
const TWIST: [Twist; 6] = [
    Twist::Zero,
    Twist::Plus,
    Twist::Zero,
    Twist::Zero,
    Twist::Plus,
    Twist::Minus,
];

#[derive(Debug, Clone, Copy)]
struct Cap {
    shape: usize,
    joint: usize,
    p0: V3,
    p1: V3,
    radius: f64,
}

#[derive(Debug, Clone, Copy)]
enum Base {
    Capsule {
        a: V3,
        b: V3,
        radius: f64,
    },
    Cylinder {
        frame: Obb,
        radius: f64,
        half_length: f64,
    },
}

#[derive(Debug, Clone, Copy)]
enum Side {
    Base(usize),
    Cap(usize),
}

#[derive(Debug, Clone, Copy)]
struct FastPair {
    a: Side,
    b: usize,
}

/// The fast path's data: DH lengths, capsules in their joint frames, base
/// shapes in the base frame and the pair list in the checker's order.
#[derive(Debug, Clone)]
pub(crate) struct C5Fast {
    a: [f64; 6],
    d: [f64; 6],
    caps: Vec<Cap>,
    base: Vec<(usize, Base)>,
    pairs: Vec<FastPair>,
}

/// Joint frames and capsule end points of `L` configurations, one array of
/// lanes per coordinate.
pub(crate) struct Ends<const L: usize> {
    pub a: [[[f64; L]; 3]; MAX_CAPS],
    pub b: [[[f64; L]; 3]; MAX_CAPS],
}

/// Pair distances above this are left as the bounding-sphere lower bound.
pub(crate) const PAIR_EXACT_BELOW: f64 = 0.05;

fn twist_rotation(t: Twist) -> UnitQuaternion<f64> {
    let angle = match t {
        Twist::Zero => 0.0,
        Twist::Plus => std::f64::consts::FRAC_PI_2,
        Twist::Minus => -std::f64::consts::FRAC_PI_2,
    };
    UnitQuaternion::from_euler_angles(angle, 0.0, 0.0)
}

impl C5Fast {
    /// The fast path for `chain` and `shapes`, or `None` when the chain is
    /// not a C5-pattern modified-DH chain with capsule links (moving links)
    /// and capsules or cylinders on the base.
    pub fn new(chain: &Chain, shapes: &[LinkShape], pairs: &[ShapePair]) -> Option<Self> {
        if chain.dof() != 6 || chain.links()[0].offset != Isometry3::identity() {
            return None;
        }
        let mut a = [0.0; 6];
        let mut d = [0.0; 6];
        for (i, joint) in chain.joints().iter().enumerate() {
            if joint.kind != JointKind::Revolute && joint.kind != JointKind::Continuous {
                return None;
            }
            if (joint.axis.into_inner() - Vector3::z()).norm() > 1e-12 || joint.offset != 0.0 {
                return None;
            }
            let rotation = twist_rotation(TWIST[i]);
            if joint.origin.rotation.angle_to(&rotation) > 1e-12 {
                return None;
            }
            // origin = Rx(α) Tx(a) Tz(d): translation a·x + d·(Rx(α) z).
            let t = joint.origin.translation.vector;
            let z = rotation * Vector3::z();
            a[i] = t.x;
            d[i] = t.dot(&z);
            if (t - Vector3::x() * a[i] - z * d[i]).norm() > 1e-12 {
                return None;
            }
        }
        let mut caps = Vec::new();
        let mut base = Vec::new();
        let mut cap_of_shape = vec![usize::MAX; shapes.len()];
        for (s, shape) in shapes.iter().enumerate() {
            match (&shape.kind, shape.carrier) {
                (ShapeKind::Capsule { p0, p1, radius }, Some(joint)) => {
                    cap_of_shape[s] = caps.len();
                    caps.push(Cap {
                        shape: s,
                        joint,
                        p0: *p0,
                        p1: *p1,
                        radius: *radius,
                    });
                }
                (ShapeKind::Capsule { p0, p1, radius }, None) => base.push((
                    s,
                    Base::Capsule {
                        a: *p0,
                        b: *p1,
                        radius: *radius,
                    },
                )),
                (
                    ShapeKind::Cylinder {
                        pose,
                        radius,
                        half_length,
                    },
                    None,
                ) => {
                    let m = pose.rotation.to_rotation_matrix();
                    let col = |k: usize| [m[(0, k)], m[(1, k)], m[(2, k)]];
                    let c = pose.translation.vector;
                    base.push((
                        s,
                        Base::Cylinder {
                            frame: Obb {
                                centre: [c.x, c.y, c.z],
                                axes: [col(0), col(1), col(2)],
                                half: [0.0; 3],
                            },
                            radius: *radius,
                            half_length: *half_length,
                        },
                    ));
                }
                _ => return None,
            }
        }
        if caps.len() > MAX_CAPS {
            return None;
        }
        let mut fast_pairs = Vec::with_capacity(pairs.len());
        for pair in pairs {
            let b = cap_of_shape[pair.b];
            if b == usize::MAX {
                return None;
            }
            let a = if cap_of_shape[pair.a] != usize::MAX {
                Side::Cap(cap_of_shape[pair.a])
            } else {
                Side::Base(base.iter().position(|(s, _)| *s == pair.a)?)
            };
            fast_pairs.push(FastPair { a, b });
        }
        Some(Self {
            a,
            d,
            caps,
            base,
            pairs: fast_pairs,
        })
    }

    /// Every capsule's world end points for `L` configurations.
    #[inline(always)]
    pub fn ends<const L: usize>(&self, qs: &[[f64; 6]; L]) -> Ends<L> {
        // Frame axes x, y, z and origin t, each [coordinate][lane].
        let mut x = [[0.0; L]; 3];
        let mut y = [[0.0; L]; 3];
        let mut z = [[0.0; L]; 3];
        let mut t = [[0.0; L]; 3];
        for l in 0..L {
            x[0][l] = 1.0;
            y[1][l] = 1.0;
            z[2][l] = 1.0;
        }
        let mut frames = [([[[0.0; L]; 3]; 4]); 6];
        for j in 0..6 {
            // Rx(α): y' = cα y + sα z, z' = −sα y + cα z.
            let (y1, z1) = match TWIST[j] {
                Twist::Zero => (y, z),
                Twist::Plus => (z, neg(&y)),
                Twist::Minus => (neg(&z), y),
            };
            let (aj, dj) = (self.a[j], self.d[j]);
            let mut sc = [(0.0, 0.0); L];
            for (l, v) in sc.iter_mut().enumerate() {
                *v = geometry::sin_cos(qs[l][j]);
            }
            for k in 0..3 {
                for l in 0..L {
                    t[k][l] += aj * x[k][l] + dj * z1[k][l];
                    let (s, c) = sc[l];
                    let xn = c * x[k][l] + s * y1[k][l];
                    let yn = c * y1[k][l] - s * x[k][l];
                    x[k][l] = xn;
                    y[k][l] = yn;
                    z[k][l] = z1[k][l];
                }
            }
            frames[j] = [x, y, z, t];
        }
        let mut ends = Ends {
            a: [[[0.0; L]; 3]; MAX_CAPS],
            b: [[[0.0; L]; 3]; MAX_CAPS],
        };
        for (c, cap) in self.caps.iter().enumerate() {
            let [fx, fy, fz, ft] = &frames[cap.joint];
            for k in 0..3 {
                for l in 0..L {
                    ends.a[c][k][l] = ft[k][l]
                        + cap.p0[0] * fx[k][l]
                        + cap.p0[1] * fy[k][l]
                        + cap.p0[2] * fz[k][l];
                    ends.b[c][k][l] = ft[k][l]
                        + cap.p1[0] * fx[k][l]
                        + cap.p1[1] * fy[k][l]
                        + cap.p1[2] * fz[k][l];
                }
            }
        }
        ends
    }

    #[inline(always)]
    fn lane_ends<const L: usize>(&self, ends: &Ends<L>, l: usize) -> [(V3, V3); MAX_CAPS] {
        let mut out = [([0.0; 3], [0.0; 3]); MAX_CAPS];
        for (c, o) in out.iter_mut().enumerate().take(self.caps.len()) {
            *o = (
                [ends.a[c][0][l], ends.a[c][1][l], ends.a[c][2][l]],
                [ends.b[c][0][l], ends.b[c][1][l], ends.b[c][2][l]],
            );
        }
        out
    }

    fn capsule_obstacle(a: &V3, b: &V3, radius: f64, o: usize, obstacles: &Obstacles) -> f64 {
        match &obstacles.boxes[o] {
            Some(obb) => obb.segment_distance(a, b).0 - radius,
            None => {
                let capsule = Capsule::new(vector(a), vector(b), radius);
                let (solid, pose) = &obstacles.solids[o];
                query::distance(&Pose::IDENTITY, &capsule, pose, solid.shape())
                    .map_or(0.0, |d| d.distance)
            }
        }
    }

    fn pair_distance(&self, pair: &FastPair, ends: &[(V3, V3); MAX_CAPS], exact_below: f64) -> f64 {
        let cap_b = &self.caps[pair.b];
        let (b0, b1) = &ends[pair.b];
        let mid_b = geometry::lerp(b0, b1, 0.5);
        let rho_b = 0.5 * geometry::norm(&geometry::sub(b1, b0)) + cap_b.radius;
        let (a0, a1, ra, cylinder) = match pair.a {
            Side::Cap(c) => (ends[c].0, ends[c].1, self.caps[c].radius, None),
            Side::Base(i) => match &self.base[i].1 {
                Base::Capsule { a, b, radius } => (*a, *b, *radius, None),
                Base::Cylinder {
                    frame,
                    radius,
                    half_length,
                } => {
                    let a = frame.world_of(&[0.0, 0.0, -half_length]);
                    let b = frame.world_of(&[0.0, 0.0, *half_length]);
                    (a, b, *radius, Some((frame, *radius, *half_length)))
                }
            },
        };
        let mid_a = geometry::lerp(&a0, &a1, 0.5);
        let rho_a = 0.5 * geometry::norm(&geometry::sub(&a1, &a0)) + ra;
        let lower = geometry::norm(&geometry::sub(&mid_a, &mid_b)) - rho_a - rho_b;
        if lower > exact_below {
            return lower;
        }
        match cylinder {
            None => geometry::segment_segment(&a0, &a1, b0, b1).0.sqrt() - ra - cap_b.radius,
            Some((frame, radius, half_length)) => {
                let la = frame.local_of(b0);
                let lb = frame.local_of(b1);
                geometry::segment_cylinder_distance(&la, &lb, radius, half_length) - cap_b.radius
            }
        }
    }

    /// Distances of lane `l`, as [`crate::JointSpaceChecker::distances`] defines them.
    pub fn lane_distances<const L: usize>(
        &self,
        ends: &Ends<L>,
        l: usize,
        obstacles: &Obstacles,
        pairs: &[ShapePair],
        out: &mut Distances,
    ) {
        let e = self.lane_ends(ends, l);
        for (c, cap) in self.caps.iter().enumerate() {
            let (a, b) = &e[c];
            let mid = geometry::lerp(a, b, 0.5);
            let rho = 0.5 * geometry::norm(&geometry::sub(b, a)) + cap.radius;
            let mut best = f64::INFINITY;
            let mut nearest = 0;
            for o in 0..obstacles.len() {
                let (centre, r) = &obstacles.spheres[o];
                let lower = match &obstacles.boxes[o] {
                    Some(obb) => obb.point_distance_squared(&mid).sqrt() - rho,
                    None => geometry::norm(&geometry::sub(&mid, centre)) - r - rho,
                };
                if lower >= best {
                    continue;
                }
                let d = Self::capsule_obstacle(a, b, cap.radius, o, obstacles);
                if d < best {
                    best = d;
                    nearest = o;
                }
            }
            out.obstacle[cap.shape] = best;
            out.nearest[cap.shape] = nearest as u32;
        }
        for (p, pair) in self.pairs.iter().enumerate() {
            debug_assert_eq!(self.caps[pair.b].shape, pairs[p].b);
            out.pair[p] = self.pair_distance(pair, &e, PAIR_EXACT_BELOW);
        }
    }

    /// Whether lane `l` is free (limits are the caller's), exiting at the
    /// first contact.
    pub fn lane_valid<const L: usize>(
        &self,
        ends: &Ends<L>,
        l: usize,
        obstacles: &Obstacles,
    ) -> bool {
        let e = self.lane_ends(ends, l);
        for (c, cap) in self.caps.iter().enumerate() {
            let (a, b) = &e[c];
            let mid = geometry::lerp(a, b, 0.5);
            let rho = 0.5 * geometry::norm(&geometry::sub(b, a)) + cap.radius;
            for o in 0..obstacles.len() {
                let (centre, r) = &obstacles.spheres[o];
                let lower = match &obstacles.boxes[o] {
                    Some(obb) => {
                        let d2 = obb.point_distance_squared(&mid);
                        if d2 > rho * rho {
                            continue;
                        }
                        d2.sqrt() - rho
                    }
                    None => geometry::norm(&geometry::sub(&mid, centre)) - r - rho,
                };
                if lower > 0.0 {
                    continue;
                }
                if Self::capsule_obstacle(a, b, cap.radius, o, obstacles) <= 0.0 {
                    return false;
                }
            }
        }
        self.pairs
            .iter()
            .all(|pair| self.pair_distance(pair, &e, 0.0) > 0.0)
    }
}

#[inline(always)]
fn neg<const L: usize>(v: &[[f64; L]; 3]) -> [[f64; L]; 3] {
    let mut out = *v;
    for row in out.iter_mut() {
        for x in row.iter_mut() {
            *x = -*x;
        }
    }
    out
}
