//! The JAKA C5 fast path: modified-DH forward kinematics of all six frames
//! written out for the C5's twist pattern (0, π/2, 0, 0, π/2, −π/2), fused
//! with the capsule tests, in structure-of-arrays lanes (`[f64; L]` per
//! coordinate) so one loop body serves one configuration (`L = 1`) or
//! several of one motion at once, and the compiler vectorises the lanes.
//! Allocation-free; built only when the model matches the C5's structure.
//!
//! Every test is a cheap conservative cull in lanes (boxes, bounding
//! spheres) and an exact kernel only for the lanes the cull keeps. The tests
//! run in the order of how often they found a contact over a fixed sample
//! of configurations at build, so a configuration in collision is usually
//! found so by its first few tests; pairs proven apart at every
//! configuration within the limits are not tested at all.

// Numeric kernels index fixed-size coordinate and lane arrays by number.
#![allow(clippy::needless_range_loop)]

use std::any::Any;
use std::cell::Cell;
use std::sync::Mutex;

use fieldtree_kinematics::{Chain, JointKind};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::Capsule;

use crate::checker::{Distances, ShapePair};
use crate::geometry::{self, Obb, V3};
use crate::model::{LinkShape, ShapeKind};
use crate::obstacles::{Obstacles, vector};

/// Most moving capsules the fast path holds (the C5 has ten; a model with
/// more takes the generic path).
pub(crate) const MAX_CAPS: usize = 10;

/// Most checked shape pairs the fast path holds (the C5 has 38).
pub(crate) const MAX_FAST_PAIRS: usize = 64;

/// A joint's twist `α(i−1)`: 0, +π/2 or −π/2 (one source for the f64
/// kernels and the f32 screen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Twist {
    Zero,
    Plus,
    Minus,
}

/// The C5's `α(i−1)` of Table 4 read as modified DH.
pub(crate) const TWIST: [Twist; 6] = [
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
    /// The first joint that changes the pair's distance.
    from_joint: usize,
}

/// One capsule–obstacle test, with what its cull reads.
#[derive(Debug, Clone, Copy)]
struct ObstacleTest {
    cap: usize,
    obstacle: usize,
    /// The capsule's joint, and the end of that joint's capsules.
    joint: usize,
    caps_end: usize,
    /// The obstacle's world box.
    lo: V4,
    hi: V4,
}

/// One test of a checked pair not proven apart everywhere.
#[derive(Debug, Clone, Copy)]
struct PairTest {
    /// Index into the pair list (the checker's order).
    pair: usize,
    /// The nearer-the-tip capsule.
    b: usize,
    a: Side,
    /// The two shapes' bounding-sphere radii summed, plus [`CULL_SLACK`].
    reach: f64,
    /// For a base shape `a`: its world box and its bounding sphere's centre.
    base_lo: V4,
    base_hi: V4,
    base_centre: V4,
}

/// A pair test of two capsules as the safe radii cull it.
#[derive(Debug, Clone, Copy)]
struct CapPairCull {
    /// Index into the pair tests (and their rates).
    test: usize,
    a: usize,
    b: usize,
    reach: f64,
}

/// A pair test of a base shape and a capsule as the safe radii cull it.
#[derive(Debug, Clone, Copy)]
struct BasePairCull {
    test: usize,
    b: usize,
    reach: f64,
    /// The base shape's bounding-sphere centre.
    centre: V4,
}

/// Lanes of one 3-vector: `[coordinate][lane]`, with `K` = 3 coordinates,
/// or 4 with a fourth that stays 0: with one lane (`L = 1`) the coordinate
/// loops are then one 4-wide vector operation each (the fourth coordinate
/// never changes a test: it is 0 in every point, box and direction), while
/// several lanes vectorise along the lanes with 3.
pub(crate) type Lanes3<const L: usize, const K: usize> = [[f64; L]; K];

/// A 3-vector padded with a fourth 0 coordinate.
type V4 = [f64; 4];

#[inline(always)]
fn pad(v: &V3) -> V4 {
    [v[0], v[1], v[2], 0.0]
}

/// Capsule end points of `L` configurations, one array of lanes per
/// coordinate.
pub(crate) struct Ends<const L: usize, const K: usize> {
    pub a: [Lanes3<L, K>; MAX_CAPS],
    pub b: [Lanes3<L, K>; MAX_CAPS],
}

impl<const L: usize, const K: usize> Ends<L, K> {
    const ZERO: Self = Self {
        a: [[[0.0; L]; K]; MAX_CAPS],
        b: [[[0.0; L]; K]; MAX_CAPS],
    };
}

/// One end-point array per lane shape the checker uses, reused by every
/// safe-radius batch of the thread: zeroing a fresh one (960 bytes twice
/// at four lanes) was 4 % of an RRT-Connect solve's time, and a batch
/// writes every slot it reads (see [`LaneFrames::advance`]).
struct EndsScratch {
    one: Ends<1, 4>,
    two: Ends<2, 3>,
    four: Ends<4, 3>,
}

impl EndsScratch {
    const ZERO: Self = Self {
        one: Ends::ZERO,
        two: Ends::ZERO,
        four: Ends::ZERO,
    };

    /// The array of lane shape `L`, `K` (`None` for a shape without one;
    /// the casts are resolved at compile time).
    #[inline(always)]
    fn get<const L: usize, const K: usize>(&mut self) -> Option<&mut Ends<L, K>> {
        if L == 1 && K == 4 {
            (&mut self.one as &mut dyn Any).downcast_mut()
        } else if L == 2 && K == 3 {
            (&mut self.two as &mut dyn Any).downcast_mut()
        } else if L == 4 && K == 3 {
            (&mut self.four as &mut dyn Any).downcast_mut()
        } else {
            None
        }
    }
}

thread_local! {
    /// Taken out for a query and put back after it (a pointer each way),
    /// so the query's own code runs outside the thread-local's closure,
    /// compiled with the caller's target features.
    static ENDS: Cell<Option<Box<EndsScratch>>> = const { Cell::new(None) };
}

/// This thread's reused end-point arrays, or a fresh zeroed set on the
/// thread's first query (the only allocation) or in a nested one; give
/// them back with [`put_scratch`].
#[inline(always)]
fn take_scratch() -> Box<EndsScratch> {
    ENDS.try_with(Cell::take)
        .ok()
        .flatten()
        .unwrap_or_else(|| Box::new(EndsScratch::ZERO))
}

#[inline(always)]
fn put_scratch(scratch: Box<EndsScratch>) {
    let _ = ENDS.try_with(|cell| cell.set(Some(scratch)));
}

/// A motion's rates (metres of distance change per unit of the motion
/// parameter) for the certificate: per capsule against obstacles and per
/// pair test, in the fast path's own order.
pub(crate) struct Rates {
    cap: [f64; MAX_CAPS],
    pair: [f64; MAX_FAST_PAIRS],
}

/// The forward kinematics of `L` configurations, computed joint by joint
/// on demand: validity tests the capsules near the base first and stops at
/// the first contact, so a configuration in collision often never needs
/// the frames beyond it.
struct LaneFrames<const L: usize, const K: usize> {
    sines: [[f64; L]; 6],
    cosines: [[f64; L]; 6],
    /// The last computed frame's axes x, y, z and origin t, each
    /// `[coordinate][lane]`.
    x: Lanes3<L, K>,
    y: Lanes3<L, K>,
    z: Lanes3<L, K>,
    t: Lanes3<L, K>,
    /// Joints whose frames (and capsules) are computed.
    joints: usize,
}

impl<const L: usize, const K: usize> LaneFrames<L, K> {
    #[inline(always)]
    fn new(qs: &[[f64; 6]; L]) -> Self {
        // All six joints' sines and cosines in one loop: 6·L independent
        // polynomials the compiler runs side by side in vector registers.
        let mut sines = [[0.0; L]; 6];
        let mut cosines = [[0.0; L]; 6];
        for j in 0..6 {
            for l in 0..L {
                (sines[j][l], cosines[j][l]) = geometry::sin_cos(qs[l][j]);
            }
        }
        let mut out = Self {
            sines,
            cosines,
            x: [[0.0; L]; K],
            y: [[0.0; L]; K],
            z: [[0.0; L]; K],
            t: [[0.0; L]; K],
            joints: 0,
        };
        for l in 0..L {
            out.x[0][l] = 1.0;
            out.y[1][l] = 1.0;
            out.z[2][l] = 1.0;
        }
        out
    }

    /// Computes the frames of the first `joints` joints and the end points
    /// of the capsules they carry into `ends` (nothing when already done).
    /// The other slots of `ends` are left as they are: 0 in a fresh array,
    /// a previous query's points in a reused one, and read by no test
    /// before this query writes them. `ends` is an argument, not a field,
    /// so the compiler knows its stores leave the frame alone.
    #[inline(always)]
    fn advance(&mut self, fast: &C5Fast, ends: &mut Ends<L, K>, joints: usize) {
        while self.joints < joints {
            let j = self.joints;
            let (x, y, z, t) = (&mut self.x, &mut self.y, &mut self.z, &mut self.t);
            // Rx(α): y' = cα y + sα z, z' = −sα y + cα z.
            let (y1, z1) = match TWIST[j] {
                Twist::Zero => (*y, *z),
                Twist::Plus => (*z, neg(y)),
                Twist::Minus => (neg(z), *y),
            };
            let (aj, dj) = (fast.a[j], fast.d[j]);
            let (s, c) = (&self.sines[j], &self.cosines[j]);
            for k in 0..K {
                for l in 0..L {
                    t[k][l] += aj * x[k][l] + dj * z1[k][l];
                    let xn = c[l] * x[k][l] + s[l] * y1[k][l];
                    let yn = c[l] * y1[k][l] - s[l] * x[k][l];
                    x[k][l] = xn;
                    y[k][l] = yn;
                    z[k][l] = z1[k][l];
                }
            }
            let (first, end) = fast.joint_caps[j];
            for cap in first..end {
                let (p0, p1) = (&fast.p0[cap], &fast.p1[cap]);
                for k in 0..K {
                    for l in 0..L {
                        ends.a[cap][k][l] =
                            t[k][l] + p0[0] * x[k][l] + p0[1] * y[k][l] + p0[2] * z[k][l];
                        ends.b[cap][k][l] =
                            t[k][l] + p1[0] * x[k][l] + p1[1] * y[k][l] + p1[2] * z[k][l];
                    }
                }
            }
            self.joints += 1;
        }
    }
}

/// The fast path's data: DH lengths, capsules in their joint frames (sorted
/// by joint), base shapes in the base frame, the pair list in the checker's
/// order, and the tests in the order validity runs them.
#[derive(Debug, Clone)]
pub(crate) struct C5Fast {
    a: [f64; 6],
    d: [f64; 6],
    caps: Vec<Cap>,
    /// The hot loops' copy of `caps`, in fixed arrays (unused slots: a
    /// zero-length capsule of radius 0 that no test names).
    /// `joint_caps[j].0..joint_caps[j].1`: the capsules joint `j` carries.
    joint_caps: [(usize, usize); 6],
    p0: [V4; MAX_CAPS],
    p1: [V4; MAX_CAPS],
    radius: [f64; MAX_CAPS],
    /// Half the segment's length plus the radius: the bounding sphere about
    /// the segment's midpoint.
    sphere: [f64; MAX_CAPS],
    /// The certificate's lever arm of each capsule per joint (the checker's
    /// `distance_rates` of its shape), `[joint][capsule]`.
    cap_arm: [[f64; MAX_CAPS]; 6],
    base: Vec<(usize, Base)>,
    /// World bounding box of each base shape.
    base_aabb: Vec<(V3, V3)>,
    /// Centre and radius of a sphere around each base shape.
    base_sphere: Vec<(V3, f64)>,
    pairs: Vec<FastPair>,
    /// Pairs proven apart at every configuration within the limits (at
    /// build, below): validity skips them, the certificate needs no step for them.
    apart_everywhere: Vec<bool>,
    obstacle_tests: Vec<ObstacleTest>,
    /// `group_tests[6 o + j]`: bit `i` set for obstacle test `i < 64` of
    /// joint `j`'s capsules against obstacle `o`.
    group_tests: Vec<u64>,
    pair_tests: Vec<PairTest>,
    /// The pair tests split by kind, in their order, for the safe radii.
    cap_pair_culls: Vec<CapPairCull>,
    base_pair_culls: Vec<BasePairCull>,
    /// Per pair test, the lever arms of its moving side per joint (zero for
    /// the joints that move both shapes rigidly), `[joint][test]`.
    pair_arm: [[f64; MAX_FAST_PAIRS]; 6],
}

/// Pair distances above this are left as the bounding-sphere lower bound.
pub(crate) const PAIR_EXACT_BELOW: f64 = 0.05;

/// Most joints a pair's distance may depend on for the build to try to
/// prove it apart at every configuration (the sweep is exponential in them).
const APART_MAX_JOINTS: usize = 2;

/// Most exact distances one pair's proof may take before giving up.
const APART_EVALUATIONS: usize = 60_000;

/// Configurations sampled at build to order the tests.
const ORDER_SAMPLES: usize = 256;

/// Widening of every conservative cull, metres: far above the rounding of
/// the culls' few operations, so a cull never drops a touching pair.
const CULL_SLACK: f64 = 1e-9;

/// The pairs proven apart everywhere, per model: the proof depends on the
/// robot alone (not on the obstacles), so a process builds it once.
type ApartKey = Vec<u64>;
static APART_CACHE: Mutex<Vec<(ApartKey, Vec<bool>)>> = Mutex::new(Vec::new());

fn twist_rotation(t: Twist) -> UnitQuaternion<f64> {
    let angle = match t {
        Twist::Zero => 0.0,
        Twist::Plus => std::f64::consts::FRAC_PI_2,
        Twist::Minus => -std::f64::consts::FRAC_PI_2,
    };
    UnitQuaternion::from_euler_angles(angle, 0.0, 0.0)
}

/// Whether the capsule `[a, b] ⊕ r` touches the box: a slab clip against the
/// box widened by `r` first (no touch when the segment misses that); then a
/// touch when the middle of the clipped piece is within `r` of the box (a
/// point of the segment that close: the usual case when the clip is not
/// empty); otherwise the exact segment–box distance.
#[inline(always)]
fn capsule_touches_box(obb: &Obb, a: &V3, b: &V3, r: f64) -> bool {
    let c = obb.local_of(a);
    let e = obb.local_of(b);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..3 {
        let h = obb.half[k] + r + CULL_SLACK;
        let dk = e[k] - c[k];
        if dk == 0.0 {
            if c[k].abs() > h {
                return false;
            }
        } else {
            let inv = 1.0 / dk;
            let (u, v) = ((-h - c[k]) * inv, (h - c[k]) * inv);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
            if t0 > t1 {
                return false;
            }
        }
    }
    let m = 0.5 * (t0 + t1);
    let mut gap2 = 0.0;
    for k in 0..3 {
        let g = (c[k] + m * (e[k] - c[k])).abs() - obb.half[k];
        if g > 0.0 {
            gap2 += g * g;
        }
    }
    gap2 <= r * r || obb.segment_distance(a, b).0 - r <= 0.0
}

#[inline(always)]
fn any<const L: usize>(m: &[bool; L]) -> bool {
    m.iter().fold(false, |a, &b| a | b)
}

/// Per lane, at most 0 exactly when the box `[lo, hi]` (in lanes) overlaps
/// the box `[olo, ohi]`. One lane compares its four coordinates at once
/// (and answers 0 or 1); several lanes take the largest separation over the
/// coordinates (one comparison per lane afterwards instead of one per
/// coordinate). The same answer either way: `a ≤ b` exactly when
/// `a − b ≤ 0` for finite numbers.
#[inline(always)]
fn separation<const L: usize, const K: usize>(
    lo: &Lanes3<L, K>,
    hi: &Lanes3<L, K>,
    olo: &V4,
    ohi: &V4,
) -> [f64; L] {
    let mut out = [f64::NEG_INFINITY; L];
    if L == 1 {
        let mut overlap = true;
        for k in 0..K {
            overlap &= (lo[k][0] <= ohi[k]) & (hi[k][0] >= olo[k]);
        }
        out[0] = if overlap { 0.0 } else { 1.0 };
    } else {
        let mut apart = [[0.0; L]; K];
        for k in 0..K {
            for l in 0..L {
                apart[k][l] = max(lo[k][l] - ohi[k], olo[k] - hi[k][l]);
            }
        }
        out = largest_coordinate(&apart);
    }
    out
}

/// [`separation`] of two boxes both in lanes.
#[inline(always)]
fn lanes_separation<const L: usize, const K: usize>(
    lo: &Lanes3<L, K>,
    hi: &Lanes3<L, K>,
    olo: &Lanes3<L, K>,
    ohi: &Lanes3<L, K>,
) -> [f64; L] {
    let mut out = [f64::NEG_INFINITY; L];
    if L == 1 {
        let mut overlap = true;
        for k in 0..K {
            overlap &= (lo[k][0] <= ohi[k][0]) & (hi[k][0] >= olo[k][0]);
        }
        out[0] = if overlap { 0.0 } else { 1.0 };
    } else {
        let mut apart = [[0.0; L]; K];
        for k in 0..K {
            for l in 0..L {
                apart[k][l] = max(lo[k][l] - ohi[k][l], olo[k][l] - hi[k][l]);
            }
        }
        out = largest_coordinate(&apart);
    }
    out
}

/// Per lane, whether the box `[lo, hi]` (in lanes) comes within
/// `reach = radius[l] · rate + r` of the box `[olo, ohi]`: the squared gap
/// between the boxes against the squared reach. The safe radii's cull, for a
/// joint's capsules together and for one capsule.
#[inline(always)]
fn within_reach<const L: usize, const K: usize, B: std::ops::Index<usize, Output = f64>>(
    lo: &Lanes3<L, K>,
    hi: &Lanes3<L, K>,
    olo: &B,
    ohi: &B,
    radius: &[f64; L],
    rate: f64,
    r: f64,
) -> [bool; L] {
    let (gap2, reach2) = gap_and_reach(lo, hi, olo, ohi, radius, rate, r);
    std::array::from_fn(|l| gap2[l] <= reach2[l])
}

/// [`within_reach`]'s two sides per lane, the squared gap and the squared
/// reach, for a caller that compares them again in the lanes it keeps.
#[inline(always)]
fn gap_and_reach<const L: usize, const K: usize, B: std::ops::Index<usize, Output = f64>>(
    lo: &Lanes3<L, K>,
    hi: &Lanes3<L, K>,
    olo: &B,
    ohi: &B,
    radius: &[f64; L],
    rate: f64,
    r: f64,
) -> ([f64; L], [f64; L]) {
    let mut gap2 = [0.0; L];
    for k in 0..K {
        for l in 0..L {
            let g = max(max(olo[k] - hi[k][l], lo[k][l] - ohi[k]), 0.0);
            gap2[l] += g * g;
        }
    }
    let reach2 = std::array::from_fn(|l| {
        let reach = radius[l] * rate + r;
        reach * reach
    });
    (gap2, reach2)
}

/// The box around capsule `c`'s segment (not widened), in lanes.
#[inline(always)]
fn segment_box<const L: usize, const K: usize>(
    e: &Ends<L, K>,
    c: usize,
) -> (Lanes3<L, K>, Lanes3<L, K>) {
    let (a, b) = (&e.a[c], &e.b[c]);
    let mut lo = [[0.0; L]; K];
    let mut hi = [[0.0; L]; K];
    for k in 0..K {
        for l in 0..L {
            lo[k][l] = min(a[k][l], b[k][l]);
            hi[k][l] = max(a[k][l], b[k][l]);
        }
    }
    (lo, hi)
}

/// Whether some lane has `x ≤ y`.
#[inline(always)]
fn any_within<const L: usize>(x: &[f64; L], y: &[f64; L]) -> bool {
    (0..L).fold(false, |a, l| a | (x[l] <= y[l]))
}

/// Per lane, the largest of the coordinates (reduced pairwise).
#[inline(always)]
fn largest_coordinate<const L: usize, const K: usize>(v: &Lanes3<L, K>) -> [f64; L] {
    std::array::from_fn(|l| {
        let first = max(v[0][l], v[1][l]);
        if K == 4 {
            max(first, max(v[2][l], v[K - 1][l]))
        } else {
            max(first, v[K - 1][l])
        }
    })
}

/// Whether some lane is at most 0 (a cull that keeps it).
#[inline(always)]
fn any_at_most_zero<const L: usize>(v: &[f64; L]) -> bool {
    v.iter().fold(f64::INFINITY, |a, &b| min(a, b)) <= 0.0
}

/// The smaller of two finite numbers (one `minsd`; `f64::min`'s NaN
/// handling costs more, and the lanes hold finite values).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// The larger of two finite numbers.
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

#[inline(always)]
fn lane<const L: usize, const K: usize>(v: &Lanes3<L, K>, l: usize) -> V3 {
    [v[0][l], v[1][l], v[2][l]]
}

/// Indices of the tests in `hits` (per test, per sample: a contact), in the
/// greedy order [`C5Fast::order_tests`] describes; `caught` marks the
/// samples some earlier test found a contact in, and is updated. `joint`
/// is a test's carrier joint, the tie-break.
fn greedy_order(
    hits: &[Vec<bool>],
    caught: &mut [bool],
    joint: impl Fn(usize) -> usize,
) -> Vec<usize> {
    let mut left: Vec<usize> = (0..hits.len()).collect();
    let mut order = Vec::with_capacity(hits.len());
    loop {
        let new = |i: usize| {
            hits[i]
                .iter()
                .zip(caught.iter())
                .filter(|&(&h, &c)| h && !c)
                .count()
        };
        // Most new contacts; then the nearer joint; then the earlier test.
        let Some(pos) = (0..left.len())
            .filter(|&p| new(left[p]) > 0)
            .min_by_key(|&p| (std::cmp::Reverse(new(left[p])), joint(left[p]), left[p]))
        else {
            break;
        };
        let i = left.remove(pos);
        for (c, &h) in caught.iter_mut().zip(&hits[i]) {
            *c |= h;
        }
        order.push(i);
    }
    left.sort_by_key(|&i| (joint(i), i));
    order.extend(left);
    order
}

/// A small deterministic generator (splitmix64) for the build's samples.
struct Sampler(u64);

impl Sampler {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

impl C5Fast {
    /// The fast path for `chain` and `shapes`, or `None` when the chain is
    /// not a C5-pattern modified-DH chain with capsule links (moving links)
    /// and capsules or cylinders on the base. `lower`/`upper` are the joint
    /// limits (for the pairs proven apart everywhere and the sample that
    /// orders the tests), `distance_rates` the certificate's lever arms of
    /// every shape per joint, `obstacles` the world (for the order).
    pub fn new(
        chain: &Chain,
        shapes: &[LinkShape],
        pairs: &[ShapePair],
        lower: &[f64; 6],
        upper: &[f64; 6],
        distance_rates: &[[f64; 6]],
        obstacles: &Obstacles,
    ) -> Option<Self> {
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
        for (s, shape) in shapes.iter().enumerate() {
            match (&shape.kind, shape.carrier) {
                (ShapeKind::Capsule { p0, p1, radius }, Some(joint)) => {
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
                            frame: Obb::new([c.x, c.y, c.z], [col(0), col(1), col(2)], [0.0; 3]),
                            radius: *radius,
                            half_length: *half_length,
                        },
                    ));
                }
                _ => return None,
            }
        }
        if caps.len() > MAX_CAPS || pairs.len() > MAX_FAST_PAIRS {
            return None;
        }
        caps.sort_by_key(|c| c.joint);
        let mut cap_of_shape = vec![usize::MAX; shapes.len()];
        for (c, cap) in caps.iter().enumerate() {
            cap_of_shape[cap.shape] = c;
        }
        let base_aabb: Vec<(V3, V3)> = base
            .iter()
            .map(|(_, shape)| match shape {
                Base::Capsule { a, b, radius } => (
                    std::array::from_fn(|k| a[k].min(b[k]) - radius),
                    std::array::from_fn(|k| a[k].max(b[k]) + radius),
                ),
                Base::Cylinder {
                    frame,
                    radius,
                    half_length,
                } => {
                    // Along world k: the axis half length times |z_k| plus the
                    // disc's radius times the length of the rest of row k.
                    let reach: V3 = std::array::from_fn(|k| {
                        let (x, y, z) = (frame.axes[0][k], frame.axes[1][k], frame.axes[2][k]);
                        half_length * z.abs() + radius * (x * x + y * y).sqrt()
                    });
                    (
                        std::array::from_fn(|k| frame.centre[k] - reach[k]),
                        std::array::from_fn(|k| frame.centre[k] + reach[k]),
                    )
                }
            })
            .collect();
        let base_sphere: Vec<(V3, f64)> = base
            .iter()
            .map(|(_, shape)| match shape {
                Base::Capsule { a, b, radius } => (
                    geometry::lerp(a, b, 0.5),
                    0.5 * geometry::norm(&geometry::sub(b, a)) + radius,
                ),
                Base::Cylinder {
                    frame,
                    radius,
                    half_length,
                } => (frame.centre, radius.hypot(*half_length)),
            })
            .collect();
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
            fast_pairs.push(FastPair {
                a,
                b,
                from_joint: pair.from_joint,
            });
        }
        let mut p0 = [[0.0; 4]; MAX_CAPS];
        let mut p1 = [[0.0; 4]; MAX_CAPS];
        let mut radius = [0.0; MAX_CAPS];
        let mut sphere = [0.0; MAX_CAPS];
        let mut cap_arm = [[0.0; MAX_CAPS]; 6];
        for (c, cap) in caps.iter().enumerate() {
            p0[c] = pad(&cap.p0);
            p1[c] = pad(&cap.p1);
            radius[c] = cap.radius;
            sphere[c] = 0.5 * geometry::norm(&geometry::sub(&cap.p1, &cap.p0)) + cap.radius;
            let arm = distance_rates.get(cap.shape)?;
            for j in 0..6 {
                cap_arm[j][c] = arm[j];
            }
        }
        let mut joint_caps = [(0, 0); 6];
        for (j, range) in joint_caps.iter_mut().enumerate() {
            let first = caps.iter().position(|c| c.joint >= j).unwrap_or(caps.len());
            let end = caps.iter().position(|c| c.joint > j).unwrap_or(caps.len());
            *range = (first, end);
        }
        let mut fast = Self {
            a,
            d,
            caps,
            joint_caps,
            p0,
            p1,
            radius,
            sphere,
            cap_arm,
            base,
            base_aabb,
            base_sphere,
            pairs: fast_pairs,
            apart_everywhere: Vec::new(),
            obstacle_tests: Vec::new(),
            group_tests: Vec::new(),
            pair_tests: Vec::new(),
            cap_pair_culls: Vec::new(),
            base_pair_culls: Vec::new(),
            pair_arm: [[0.0; MAX_FAST_PAIRS]; 6],
        };
        fast.apart_everywhere = fast.pairs_apart_everywhere(lower, upper);
        fast.order_tests(lower, upper, obstacles);
        Some(fast)
    }

    /// [`Self::proven_apart_everywhere`] of every pair, from the process's
    /// cache when this robot (DH lengths, capsules, base shapes, pairs,
    /// limits) was proven before.
    fn pairs_apart_everywhere(&self, lower: &[f64; 6], upper: &[f64; 6]) -> Vec<bool> {
        let mut key: ApartKey = Vec::new();
        let mut put = |xs: &[f64]| key.extend(xs.iter().map(|x| x.to_bits()));
        put(&self.a);
        put(&self.d);
        put(lower);
        put(upper);
        for c in &self.caps {
            put(&[c.joint as f64, c.radius]);
            put(&c.p0);
            put(&c.p1);
        }
        for (_, b) in &self.base {
            match b {
                Base::Capsule { a, b, radius } => {
                    put(&[0.0, *radius]);
                    put(a);
                    put(b);
                }
                Base::Cylinder {
                    frame,
                    radius,
                    half_length,
                } => {
                    put(&[1.0, *radius, *half_length]);
                    put(&frame.centre);
                    for axis in &frame.axes {
                        put(axis);
                    }
                }
            }
        }
        for p in &self.pairs {
            let a = match p.a {
                Side::Base(i) => -1.0 - i as f64,
                Side::Cap(c) => c as f64,
            };
            put(&[a, p.b as f64, p.from_joint as f64]);
        }
        if let Ok(cache) = APART_CACHE.lock()
            && let Some((_, apart)) = cache.iter().find(|(k, _)| *k == key)
        {
            return apart.clone();
        }
        let apart: Vec<bool> = (0..self.pairs.len())
            .map(|p| self.proven_apart_everywhere(p, lower, upper))
            .collect();
        if let Ok(mut cache) = APART_CACHE.lock() {
            cache.push((key, apart.clone()));
        }
        apart
    }

    /// The tests validity and the certificate run, in their order: every
    /// capsule against every obstacle, then every pair not proven apart
    /// everywhere. Each list is ordered greedily over [`ORDER_SAMPLES`]
    /// configurations (uniform within the limits, a fixed seed): next comes
    /// the test that finds a contact in the most sampled configurations no
    /// earlier test found one in (ties: the capsule nearer the base, whose
    /// frames are cheaper, then the given order); the tests that find none
    /// follow, nearer the base first. The order changes how soon a contact
    /// is found, never the answer.
    fn order_tests(&mut self, lower: &[f64; 6], upper: &[f64; 6], obstacles: &Obstacles) {
        let n = self.caps.len();
        let obstacle_tests: Vec<ObstacleTest> = (0..n)
            .flat_map(|cap| (0..obstacles.len()).map(move |obstacle| (cap, obstacle)))
            .map(|(cap, obstacle)| {
                let joint = self.caps[cap].joint;
                let (lo, hi) = &obstacles.aabbs[obstacle];
                ObstacleTest {
                    cap,
                    obstacle,
                    joint,
                    caps_end: self.joint_caps[joint].1,
                    lo: pad(lo),
                    hi: pad(hi),
                }
            })
            .collect();
        let pair_tests: Vec<PairTest> = (0..self.pairs.len())
            .filter(|&p| !self.apart_everywhere[p])
            .map(|p| {
                let pair = self.pairs[p];
                let (ra, base_lo, base_hi, base_centre) = match pair.a {
                    Side::Cap(c) => (self.sphere[c], [0.0; 4], [0.0; 4], [0.0; 4]),
                    Side::Base(i) => {
                        let (lo, hi) = &self.base_aabb[i];
                        let (centre, r) = &self.base_sphere[i];
                        (*r, pad(lo), pad(hi), pad(centre))
                    }
                };
                PairTest {
                    pair: p,
                    b: pair.b,
                    a: pair.a,
                    reach: ra + self.sphere[pair.b] + CULL_SLACK,
                    base_lo,
                    base_hi,
                    base_centre,
                }
            })
            .collect();
        // hits[i][s]: whether test i finds a contact at sample s.
        let mut obstacle_hits = vec![vec![false; ORDER_SAMPLES]; obstacle_tests.len()];
        let mut pair_hits = vec![vec![false; ORDER_SAMPLES]; pair_tests.len()];
        let mut sampler = Sampler(0x005E_EDC5);
        for sample in 0..ORDER_SAMPLES {
            let q: [f64; 6] =
                std::array::from_fn(|j| lower[j] + (upper[j] - lower[j]) * sampler.next_f64());
            let ends = self.ends::<1, 4>(&[q]);
            let e = self.lane_ends(&ends, 0);
            for (hits, t) in obstacle_hits.iter_mut().zip(&obstacle_tests) {
                let (a, b) = &e[t.cap];
                hits[sample] = self.capsule_touches(a, b, t.cap, t.obstacle, obstacles);
            }
            for (hits, t) in pair_hits.iter_mut().zip(&pair_tests) {
                hits[sample] = self.pair_distance(&self.pairs[t.pair], |c| e[c], 0.0) <= 0.0;
            }
        }
        let mut caught = vec![false; ORDER_SAMPLES];
        let obstacle_order = greedy_order(&obstacle_hits, &mut caught, |i| {
            self.caps[obstacle_tests[i].cap].joint
        });
        let pair_order = greedy_order(&pair_hits, &mut caught, |i| {
            self.caps[pair_tests[i].b].joint
        });
        self.obstacle_tests = obstacle_order.iter().map(|&i| obstacle_tests[i]).collect();
        self.pair_tests = pair_order.iter().map(|&i| pair_tests[i]).collect();
        self.group_tests = vec![0; 6 * obstacles.len()];
        for (i, t) in self.obstacle_tests.iter().enumerate().take(64) {
            self.group_tests[6 * t.obstacle + t.joint] |= 1 << i;
        }
        for (i, t) in self.pair_tests.iter().enumerate() {
            for j in self.pairs[t.pair].from_joint..6 {
                self.pair_arm[j][i] = self.cap_arm[j][t.b];
            }
            match t.a {
                Side::Cap(a) => self.cap_pair_culls.push(CapPairCull {
                    test: i,
                    a,
                    b: t.b,
                    reach: t.reach,
                }),
                Side::Base(_) => self.base_pair_culls.push(BasePairCull {
                    test: i,
                    b: t.b,
                    reach: t.reach,
                    centre: t.base_centre,
                }),
            }
        }
    }

    /// Whether checked pair `p` is proven apart at every configuration within
    /// the limits, by a certified sweep of the joints its distance depends on.
    ///
    /// Joints before `from_joint` move both shapes rigidly (or turn the first
    /// about its own symmetry axis) and joints after the second shape's
    /// carrier `k` move neither, so the distance is a function of
    /// `q[from_joint..=k]` alone; the others are held at 0. In a box of those
    /// joints with centre `c` and half-widths `w_j`, the second shape's
    /// segment moves at most `Σ R_j w_j` relative to the first (`R_j` its
    /// end points' farthest distance from joint `j`'s axis over every
    /// configuration: [`Self::lever_arm`]), and a capsule's distance is
    /// 1-Lipschitz in its segment's displacement, so `d(c) > Σ R_j w_j`
    /// proves the box apart. The sweep splits the box of limits, halving each
    /// box along its largest `R_j w_j`, until every box is proven with a 10 %
    /// margin (`Σ R_j w_j ≤ 0.9 d(c)`), and gives up (not proven: the pair
    /// stays checked) on a distance at or below 1 µm or after
    /// [`APART_EVALUATIONS`] distances. Distances are exact (closed forms) or
    /// certified from below (the disc), never above.
    fn proven_apart_everywhere(&self, p: usize, lower: &[f64; 6], upper: &[f64; 6]) -> bool {
        let pair = &self.pairs[p];
        let k = self.caps[pair.b].joint;
        let dims: Vec<usize> = (pair.from_joint..=k)
            .filter(|&j| self.lever_arm(pair.b, j) > 0.0)
            .collect();
        if dims.len() > APART_MAX_JOINTS {
            return false;
        }
        let arm: Vec<f64> = dims.iter().map(|&j| self.lever_arm(pair.b, j)).collect();
        let centre: Vec<f64> = dims.iter().map(|&j| 0.5 * (lower[j] + upper[j])).collect();
        let half: Vec<f64> = dims.iter().map(|&j| 0.5 * (upper[j] - lower[j])).collect();
        let mut boxes = vec![(centre, half)];
        let mut evaluations = 0;
        while let Some((c, w)) = boxes.pop() {
            evaluations += 1;
            if evaluations > APART_EVALUATIONS {
                return false;
            }
            let mut q = [0.0; 6];
            for (i, &j) in dims.iter().enumerate() {
                q[j] = c[i];
            }
            let ends = self.ends::<1, 4>(&[q]);
            let e = self.lane_ends(&ends, 0);
            let d = self.pair_distance(pair, |c| e[c], f64::INFINITY);
            if d.is_nan() || d <= 1e-6 {
                return false;
            }
            let reach: Vec<f64> = arm.iter().zip(&w).map(|(r, w)| r * w).collect();
            if reach.iter().sum::<f64>() <= 0.9 * d {
                continue;
            }
            let split = (0..dims.len())
                .max_by(|&x, &y| reach[x].total_cmp(&reach[y]))
                .expect("a box that moves the shape has a joint");
            for side in [-0.5, 0.5] {
                let mut c2 = c.clone();
                let mut w2 = w.clone();
                w2[split] *= 0.5;
                c2[split] += side * w[split];
                boxes.push((c2, w2));
            }
        }
        true
    }

    /// A bound on how far from joint `j`'s axis any end point of capsule
    /// `cap`'s segment is, over every configuration: its distance from the
    /// axis of its own joint, or for an earlier joint the lengths of the
    /// links between plus its distance from its own frame's origin. Zero
    /// for a joint that does not move it.
    fn lever_arm(&self, cap: usize, j: usize) -> f64 {
        let c = &self.caps[cap];
        let ends = [c.p0, c.p1];
        if j > c.joint {
            0.0
        } else if j == c.joint {
            ends.iter()
                .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
                .fold(0.0, f64::max)
        } else {
            let links: f64 = (j + 1..=c.joint)
                .map(|i| (self.a[i] * self.a[i] + self.d[i] * self.d[i]).sqrt())
                .sum();
            links + ends.iter().map(geometry::norm).fold(0.0, f64::max)
        }
    }

    /// Whether pair `p` is proven apart at every configuration (see
    /// [`Self::new`]).
    pub fn apart_everywhere(&self, p: usize) -> bool {
        self.apart_everywhere[p]
    }

    /// Every capsule's world end points for `L` configurations.
    #[inline(always)]
    pub fn ends<const L: usize, const K: usize>(&self, qs: &[[f64; 6]; L]) -> Ends<L, K> {
        let mut ends = Ends::ZERO;
        LaneFrames::new(qs).advance(self, &mut ends, 6);
        ends
    }

    /// Validity of `L` configurations (limits are the caller's), with `K`
    /// coordinates per vector (see [`Lanes3`]: 4 for one lane, 3 for
    /// several): FK and end points in lanes, joint by joint as the tests
    /// need them; then the tests in their order, each a cull in lanes (each
    /// capsule's box widened by its radius against the obstacle's box; for a
    /// pair, the two boxes and the two bounding spheres) and the exact
    /// kernel only for the lanes the cull keeps that are still free; done as
    /// soon as every lane has a contact. On x86-64 CPUs with AVX2 the same
    /// code runs compiled for AVX2 (chosen at run time; the same answers).
    #[inline(always)]
    pub fn valid<const L: usize, const K: usize>(
        &self,
        qs: &[[f64; 6]; L],
        obstacles: &Obstacles,
    ) -> [bool; L] {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: `valid_avx2` is safe code compiled for AVX2; calling
            // it is sound on a CPU with AVX2, which was just detected.
            return unsafe { self.valid_avx2::<L, K>(qs, obstacles) };
        }
        self.valid_lanes::<L, K>(qs, obstacles)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn valid_avx2<const L: usize, const K: usize>(
        &self,
        qs: &[[f64; 6]; L],
        obstacles: &Obstacles,
    ) -> [bool; L] {
        self.valid_lanes::<L, K>(qs, obstacles)
    }

    #[inline(always)]
    fn valid_lanes<const L: usize, const K: usize>(
        &self,
        qs: &[[f64; 6]; L],
        obstacles: &Obstacles,
    ) -> [bool; L] {
        let mut ends = Ends::ZERO;
        let mut frames = LaneFrames::<L, K>::new(qs);
        // Each computed capsule's box, widened by its radius and the slack.
        let mut lo = [[[0.0; L]; K]; MAX_CAPS];
        let mut hi = [[[0.0; L]; K]; MAX_CAPS];
        let mut boxed = 0;
        // A cull's verdict per lane: at most 0 when it keeps the lane (the
        // boxes and spheres overlap). Starting from `-∞` in a free lane and
        // `+∞` in a blocked one keeps the blocked lanes out of every later
        // test, with no separate mask.
        let mut start = [f64::NEG_INFINITY; L];
        for t in &self.obstacle_tests {
            let c = t.cap;
            if c >= boxed {
                frames.advance(self, &mut ends, t.joint + 1);
                self.widened_boxes(&ends, boxed..t.caps_end, &mut lo, &mut hi);
                boxed = t.caps_end;
            }
            let apart = separation(&lo[c], &hi[c], &t.lo, &t.hi);
            let keep: [f64; L] = std::array::from_fn(|l| max(start[l], apart[l]));
            if !any_at_most_zero(&keep) {
                continue;
            }
            for l in 0..L {
                if keep[l] <= 0.0 {
                    let (a, b) = (lane(&ends.a[c], l), lane(&ends.b[c], l));
                    if self.capsule_touches(&a, &b, c, t.obstacle, obstacles) {
                        start[l] = f64::INFINITY;
                    }
                }
            }
            if !any_at_most_zero(&start) {
                return [false; L];
            }
        }
        frames.advance(self, &mut ends, 6);
        self.widened_boxes(&ends, boxed..self.caps.len(), &mut lo, &mut hi);
        let e = &ends;
        let mid = Self::midpoints(e);
        for t in &self.pair_tests {
            let b = t.b;
            let mut d2 = [0.0; L];
            let apart = match t.a {
                Side::Cap(a) => {
                    for k in 0..K {
                        for l in 0..L {
                            let g = mid[b][k][l] - mid[a][k][l];
                            d2[l] += g * g;
                        }
                    }
                    lanes_separation(&lo[b], &hi[b], &lo[a], &hi[a])
                }
                Side::Base(_) => {
                    for k in 0..K {
                        for l in 0..L {
                            let g = mid[b][k][l] - t.base_centre[k];
                            d2[l] += g * g;
                        }
                    }
                    separation(&lo[b], &hi[b], &t.base_lo, &t.base_hi)
                }
            };
            let keep: [f64; L] =
                std::array::from_fn(|l| max(max(start[l], apart[l]), d2[l] - t.reach * t.reach));
            if !any_at_most_zero(&keep) {
                continue;
            }
            let pair = &self.pairs[t.pair];
            for l in 0..L {
                if keep[l] <= 0.0 {
                    let end = |c: usize| (lane(&e.a[c], l), lane(&e.b[c], l));
                    if self.pair_exact(pair, end) <= 0.0 {
                        start[l] = f64::INFINITY;
                    }
                }
            }
            if !any_at_most_zero(&start) {
                return [false; L];
            }
        }
        std::array::from_fn(|l| start[l] < 0.0)
    }

    /// Every capsule segment's midpoint, in lanes.
    #[inline(always)]
    fn midpoints<const L: usize, const K: usize>(e: &Ends<L, K>) -> [Lanes3<L, K>; MAX_CAPS] {
        let mut mid = [[[0.0; L]; K]; MAX_CAPS];
        for c in 0..MAX_CAPS {
            for k in 0..K {
                for l in 0..L {
                    mid[c][k][l] = 0.5 * (e.a[c][k][l] + e.b[c][k][l]);
                }
            }
        }
        mid
    }

    /// The boxes of capsules `caps`, widened by their radius and
    /// [`CULL_SLACK`].
    #[inline(always)]
    fn widened_boxes<const L: usize, const K: usize>(
        &self,
        e: &Ends<L, K>,
        caps: std::ops::Range<usize>,
        lo: &mut [Lanes3<L, K>; MAX_CAPS],
        hi: &mut [Lanes3<L, K>; MAX_CAPS],
    ) {
        for c in caps {
            let r = self.radius[c] + CULL_SLACK;
            for k in 0..K {
                for l in 0..L {
                    let (u, v) = (e.a[c][k][l], e.b[c][k][l]);
                    lo[c][k][l] = min(u, v) - r;
                    hi[c][k][l] = max(u, v) + r;
                }
            }
        }
    }

    /// Whether capsule `c` with segment `[a, b]` touches obstacle `o`.
    #[inline(always)]
    fn capsule_touches(&self, a: &V3, b: &V3, c: usize, o: usize, obstacles: &Obstacles) -> bool {
        let r = self.radius[c];
        match &obstacles.boxes[o] {
            Some(obb) => capsule_touches_box(obb, a, b, r),
            None => Self::capsule_obstacle(a, b, r, o, obstacles) <= 0.0,
        }
    }

    /// The certificate's rates of the motion whose joint steps are `delta`:
    /// `Σ_j R_j |δ_j|` per capsule (against obstacles) and per pair test
    /// (the joints that move its second shape relative to its first).
    pub fn rates(&self, delta: &[f64; 6]) -> Rates {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: `rates_avx2` is safe code compiled for AVX2; calling
            // it is sound on a CPU with AVX2, which was just detected.
            return unsafe { self.rates_avx2(delta) };
        }
        self.rates_lanes(delta)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn rates_avx2(&self, delta: &[f64; 6]) -> Rates {
        self.rates_lanes(delta)
    }

    #[inline(always)]
    fn rates_lanes(&self, delta: &[f64; 6]) -> Rates {
        let step: [f64; 6] = std::array::from_fn(|j| delta[j].abs());
        // Each accumulator stays in a register across the six joints (the
        // capsules' ten, the pair tests four at a time, only the chunks
        // that hold tests: a third of the slots on the C5); the sums are
        // taken in joint order, as a loop over joints outermost would.
        let mut cap = [0.0; MAX_CAPS];
        for j in 0..6 {
            for c in 0..MAX_CAPS {
                cap[c] += self.cap_arm[j][c] * step[j];
            }
        }
        let mut pair = [0.0; MAX_FAST_PAIRS];
        const CHUNK: usize = 4;
        let chunks = self.pair_tests.len().div_ceil(CHUNK);
        for (i, out) in pair.chunks_exact_mut(CHUNK).take(chunks).enumerate() {
            let mut sum = [0.0; CHUNK];
            for j in 0..6 {
                let arm = &self.pair_arm[j][i * CHUNK..(i + 1) * CHUNK];
                for w in 0..CHUNK {
                    sum[w] += arm[w] * step[j];
                }
            }
            out.copy_from_slice(&sum);
        }
        Rates { cap, pair }
    }

    /// The certificate's safe radius of each of the `L` configurations `qs`
    /// (see the checker's `safe_radius`), capped at `enough`: `min(enough, d_s / S_s, d_p / S_p)`
    /// over the moving capsules against the obstacles and over the pairs not
    /// proven apart everywhere (`S` from [`Self::rates`]); `-1` in every lane
    /// as soon as one lane has a contact (the motion is blocked). Each test
    /// first bounds its distance from below in lanes (the gap between the
    /// segment's box and the obstacle's box, minus the radius; the bounding
    /// spheres of a pair) and runs the exact kernel only in the lanes where
    /// that bound could lower the radius found so far (starting from
    /// `enough`) or could be a contact. So the result is the one every
    /// distance exact gives, capped at `enough`: never above the exact radius.
    pub fn safe_radii<const L: usize, const K: usize>(
        &self,
        qs: &[[f64; 6]; L],
        obstacles: &Obstacles,
        rates: &Rates,
        enough: &[f64; L],
    ) -> [f64; L] {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: `safe_radii_avx2` is safe code compiled for AVX2;
            // calling it is sound on a CPU with AVX2, which was just detected.
            return unsafe { self.safe_radii_avx2::<L, K>(qs, obstacles, rates, enough) };
        }
        self.safe_radii_lanes::<L, K>(qs, obstacles, rates, enough)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn safe_radii_avx2<const L: usize, const K: usize>(
        &self,
        qs: &[[f64; 6]; L],
        obstacles: &Obstacles,
        rates: &Rates,
        enough: &[f64; L],
    ) -> [f64; L] {
        self.safe_radii_lanes::<L, K>(qs, obstacles, rates, enough)
    }

    #[inline(always)]
    fn safe_radii_lanes<const L: usize, const K: usize>(
        &self,
        qs: &[[f64; 6]; L],
        obstacles: &Obstacles,
        rates: &Rates,
        enough: &[f64; L],
    ) -> [f64; L] {
        let mut scratch = take_scratch();
        let h = match scratch.get::<L, K>() {
            Some(ends) => {
                LaneFrames::<L, K>::new(qs).advance(self, ends, 6);
                self.safe_radii_of(ends, obstacles, rates, enough)
            }
            None => {
                let mut ends = Ends::ZERO;
                LaneFrames::<L, K>::new(qs).advance(self, &mut ends, 6);
                self.safe_radii_of(&ends, obstacles, rates, enough)
            }
        };
        put_scratch(scratch);
        h
    }

    /// [`Self::safe_radii`] of the lanes whose end points are `e`.
    #[inline(always)]
    fn safe_radii_of<const L: usize, const K: usize>(
        &self,
        e: &Ends<L, K>,
        obstacles: &Obstacles,
        rates: &Rates,
        enough: &[f64; L],
    ) -> [f64; L] {
        let mut h = *enough;
        // A joint's capsules together first: when the box around them all is
        // farther from an obstacle than `enough · S + r` (the largest rate
        // and radius among them) in every lane, so is each capsule's box, and
        // since `h ≤ enough` throughout, none of their tests can lower `h`
        // or be a contact. Only joints with several capsules (one capsule's
        // group is its own test).
        // `alive`: the first 64 tests, less those whose joint's group is
        // culled; the loop visits its set bits only, so a culled test costs
        // nothing. Tests beyond the 64th are all visited. The same tests in
        // the same order as testing every one and skipping the culled.
        let tests = &self.obstacle_tests;
        let mut alive = if tests.len() >= 64 {
            u64::MAX
        } else {
            (1u64 << tests.len()) - 1
        };
        for j in 0..6 {
            let (first, end) = self.joint_caps[j];
            if end - first < 2 {
                continue;
            }
            let (mut glo, mut ghi) = segment_box(e, first);
            let (mut s, mut r) = (rates.cap[first], self.radius[first]);
            for c in first + 1..end {
                let (lo, hi) = segment_box(e, c);
                for k in 0..K {
                    for l in 0..L {
                        glo[k][l] = min(glo[k][l], lo[k][l]);
                        ghi[k][l] = max(ghi[k][l], hi[k][l]);
                    }
                }
                s = max(s, rates.cap[c]);
                r = max(r, self.radius[c]);
            }
            let r = r + CULL_SLACK;
            for (o, (olo, ohi)) in obstacles.aabbs.iter().enumerate() {
                // Padded with a fourth 0 so `K = 4` lanes can read it (a
                // 3-vector box indexed at 3 panicked with one lane).
                let (olo, ohi) = (pad(olo), pad(ohi));
                if !any(&within_reach(&glo, &ghi, &olo, &ohi, enough, s, r)) {
                    alive &= !self.group_tests[6 * o + j];
                }
            }
        }
        let mut next = 64;
        loop {
            let i = if alive != 0 {
                let i = alive.trailing_zeros() as usize;
                alive &= alive - 1;
                i
            } else if next < tests.len() {
                next += 1;
                next - 1
            } else {
                break;
            };
            let t = &tests[i];
            let c = t.cap;
            let s = rates.cap[c];
            let r = self.radius[c] + CULL_SLACK;
            let (olo, ohi) = (&t.lo, &t.hi);
            // Whether the bound could lower the radius found so far. The
            // segment's box is rebuilt from its end points here (a few
            // minima and maxima) rather than kept in an array, which would
            // need zeroing first.
            let (lo, hi) = segment_box(e, c);
            let (gap2, reach2) = gap_and_reach(&lo, &hi, olo, ohi, &h, s, r);
            if !any_within(&gap2, &reach2) {
                continue;
            }
            // The lanes are compared again here rather than their verdicts
            // kept from above: keeping them costs a packing of the mask on
            // every test, most of which stop above.
            for l in 0..L {
                if gap2[l] <= reach2[l] {
                    let (a, b) = (lane(&e.a[c], l), lane(&e.b[c], l));
                    let d = Self::capsule_obstacle(&a, &b, self.radius[c], t.obstacle, obstacles);
                    if !is_positive(d) {
                        return [-1.0; L];
                    }
                    if s > 0.0 {
                        h[l] = h[l].min(d / s);
                    }
                }
            }
        }
        // The pair tests, those of two capsules and those of a base shape
        // apart (no branch on the kind per test). The order of the tests does
        // not change the radii: `h` ends as the least over every test (one
        // skipped could not have lowered it), and a contact is found
        // whatever runs before it.
        let mid = Self::midpoints(e);
        for t in &self.cap_pair_culls {
            let (s, a, b) = (rates.pair[t.test], t.a, t.b);
            let mut d2 = [0.0; L];
            for k in 0..K {
                for l in 0..L {
                    let g = mid[b][k][l] - mid[a][k][l];
                    d2[l] += g * g;
                }
            }
            if !self.pair_radii(t.test, &d2, s, t.reach, e, &mut h) {
                return [-1.0; L];
            }
        }
        for t in &self.base_pair_culls {
            let (s, b) = (rates.pair[t.test], t.b);
            let mut d2 = [0.0; L];
            for k in 0..K {
                for l in 0..L {
                    let g = mid[b][k][l] - t.centre[k];
                    d2[l] += g * g;
                }
            }
            if !self.pair_radii(t.test, &d2, s, t.reach, e, &mut h) {
                return [-1.0; L];
            }
        }
        h
    }

    /// One pair test of the safe radii: `d2`, the squared distance of the
    /// two bounding spheres' centres per lane; the exact distance only in
    /// the lanes where the spheres could lower `h`. False on a contact.
    #[inline(always)]
    fn pair_radii<const L: usize, const K: usize>(
        &self,
        test: usize,
        d2: &[f64; L],
        s: f64,
        reach: f64,
        e: &Ends<L, K>,
        h: &mut [f64; L],
    ) -> bool {
        let reach2: [f64; L] = std::array::from_fn(|l| {
            let reach = h[l] * s + reach;
            reach * reach
        });
        if !any_within(d2, &reach2) {
            return true;
        }
        let pair = &self.pairs[self.pair_tests[test].pair];
        for l in 0..L {
            if d2[l] <= reach2[l] {
                let end = |c: usize| (lane(&e.a[c], l), lane(&e.b[c], l));
                let d = self.pair_exact(pair, end);
                if !is_positive(d) {
                    return false;
                }
                if s > 0.0 {
                    h[l] = h[l].min(d / s);
                }
            }
        }
        true
    }

    #[inline(always)]
    fn lane_ends<const L: usize, const K: usize>(
        &self,
        ends: &Ends<L, K>,
        l: usize,
    ) -> [(V3, V3); MAX_CAPS] {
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

    /// Distance of a checked pair, exact at or below `exact_below` and the
    /// bounding-sphere lower bound above; `end(c)` is capsule `c`'s ends.
    #[inline(always)]
    fn pair_distance(
        &self,
        pair: &FastPair,
        end: impl Fn(usize) -> (V3, V3),
        exact_below: f64,
    ) -> f64 {
        let (b0, b1) = &end(pair.b);
        let mid_b = geometry::lerp(b0, b1, 0.5);
        let rho_b = 0.5 * geometry::norm(&geometry::sub(b1, b0)) + self.radius[pair.b];
        let (mid_a, rho_a) = match pair.a {
            Side::Cap(c) => {
                let (a0, a1) = end(c);
                (
                    geometry::lerp(&a0, &a1, 0.5),
                    0.5 * geometry::norm(&geometry::sub(&a1, &a0)) + self.radius[c],
                )
            }
            Side::Base(i) => self.base_sphere[i],
        };
        let lower = geometry::norm(&geometry::sub(&mid_a, &mid_b)) - rho_a - rho_b;
        if lower > exact_below {
            return lower;
        }
        self.pair_exact(pair, end)
    }

    /// The exact distance of a checked pair (the disc's certified from below
    /// within 1e-12 m); `end(c)` is capsule `c`'s ends.
    #[inline(always)]
    fn pair_exact(&self, pair: &FastPair, end: impl Fn(usize) -> (V3, V3)) -> f64 {
        let (b0, b1) = end(pair.b);
        let rb = self.radius[pair.b];
        match pair.a {
            Side::Cap(c) => {
                let (a0, a1) = end(c);
                geometry::segment_segment(&a0, &a1, &b0, &b1).0.sqrt() - self.radius[c] - rb
            }
            Side::Base(i) => match &self.base[i].1 {
                Base::Capsule { a, b, radius } => {
                    geometry::segment_segment(a, b, &b0, &b1).0.sqrt() - radius - rb
                }
                Base::Cylinder {
                    frame,
                    radius,
                    half_length,
                } => {
                    let la = frame.local_of(&b0);
                    let lb = frame.local_of(&b1);
                    geometry::segment_cylinder_distance(&la, &lb, *radius, *half_length) - rb
                }
            },
        }
    }

    /// Distances of lane `l`, as [`crate::JointSpaceChecker::distances`] defines them.
    pub fn lane_distances<const L: usize, const K: usize>(
        &self,
        ends: &Ends<L, K>,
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
            out.pair[p] = self.pair_distance(pair, |c| e[c], PAIR_EXACT_BELOW);
        }
    }

    /// The DH lengths `a` and `d` (for the f32 screen, which rounds its own
    /// copy of this data once).
    pub(crate) fn dh_lengths(&self) -> ([f64; 6], [f64; 6]) {
        (self.a, self.d)
    }

    /// `joint_caps()[j].0..joint_caps()[j].1`: the capsules joint `j` carries.
    pub(crate) fn joint_caps(&self) -> [(usize, usize); 6] {
        self.joint_caps
    }

    /// How many moving capsules there are.
    pub(crate) fn capsule_count(&self) -> usize {
        self.caps.len()
    }

    /// Capsule `c`'s carrier joint, segment ends in that joint's frame, radius.
    pub(crate) fn capsule(&self, c: usize) -> (usize, V3, V3, f64) {
        let cap = &self.caps[c];
        (cap.joint, cap.p0, cap.p1, cap.radius)
    }

    /// The capsule–obstacle tests `(capsule, obstacle)` in validity's order.
    pub(crate) fn obstacle_test_order(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.obstacle_tests.iter().map(|t| (t.cap, t.obstacle))
    }

    /// The pair tests (pairs not proven apart everywhere) in validity's
    /// order: the first shape, the second (nearer-the-tip) capsule, the two
    /// bounding spheres' radii summed (plus [`CULL_SLACK`]) and the first
    /// shape's bounding-sphere centre (a base shape's; 0 for a capsule).
    pub(crate) fn pair_test_order(
        &self,
    ) -> impl Iterator<Item = (crate::screen::PairSide, usize, f64, V3)> + '_ {
        use crate::screen::PairSide;
        self.pair_tests.iter().map(|t| {
            let side = match t.a {
                Side::Cap(c) => PairSide::Cap(c),
                Side::Base(i) => match self.base[i].1 {
                    Base::Capsule { a, b, radius } => PairSide::BaseCapsule { a, b, radius },
                    Base::Cylinder {
                        frame,
                        radius,
                        half_length,
                    } => PairSide::BaseCylinder {
                        frame,
                        radius,
                        half_length,
                    },
                },
            };
            let c = t.base_centre;
            (side, t.b, t.reach, [c[0], c[1], c[2]])
        })
    }
}

/// `x > 0`, false for NaN.
#[inline(always)]
fn is_positive(x: f64) -> bool {
    x > 0.0
}

#[inline(always)]
fn neg<const L: usize, const K: usize>(v: &Lanes3<L, K>) -> Lanes3<L, K> {
    let mut out = *v;
    for row in out.iter_mut() {
        for x in row.iter_mut() {
            *x = -*x;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::Sampler;
    use crate::JointSpaceChecker;
    use crate::checker::CheckPath;

    /// The dispatched kernels (AVX2 where the CPU has it) give the portable
    /// kernels' answers bit for bit: the same operations in the same order,
    /// only in wider registers (no fused multiply-add).
    #[test]
    fn dispatched_kernels_equal_the_portable_ones() {
        let world: fieldtree_collision::WorldSpec3 = toml::from_str(
            r#"
            bounds = { min = [-1.5, -1.5, -0.1], max = [1.5, 1.5, 1.5] }
            [[obstacles]]
            shape = "box"
            min = [-0.8, -0.8, -0.05]
            max = [1.0, 0.8, -0.002]
            [[obstacles]]
            shape = "box"
            min = [0.30, 0.12, -0.002]
            max = [0.75, 0.18, 0.35]
            [[obstacles]]
            shape = "oriented_box"
            center = [0.45, -0.25, 0.25]
            size = [0.3, 0.05, 0.5]
            rpy_deg = [10.0, 0.0, 35.0]
            "#,
        )
        .unwrap();
        let c5 = JointSpaceChecker::jaka_c5(&world).unwrap();
        let (fast, obstacles) = c5.fast_parts().unwrap();
        let bounds = fieldtree_core::StateSpace::bounds(&c5);
        let mut rng = Sampler(17);
        let mut q = || -> [f64; 6] {
            std::array::from_fn(|j| {
                bounds.lower[j] + (bounds.upper[j] - bounds.lower[j]) * rng.next_f64()
            })
        };
        let (mut free, mut blocked) = (0, 0);
        for _ in 0..500 {
            let qs: [[f64; 6]; 4] = std::array::from_fn(|_| q());
            for q in &qs {
                let one = fast.valid::<1, 4>(&[*q], obstacles);
                assert_eq!(one, fast.valid_lanes::<1, 4>(&[*q], obstacles), "{q:?}");
                free += usize::from(one[0]);
            }
            let batch = fast.valid::<4, 3>(&qs, obstacles);
            assert_eq!(batch, fast.valid_lanes::<4, 3>(&qs, obstacles));
            // A motion from the first configuration: its four points' radii.
            let delta: [f64; 6] = std::array::from_fn(|j| 0.3 * (qs[1][j] - qs[0][j]));
            let along: [[f64; 6]; 4] = std::array::from_fn(|l| {
                std::array::from_fn(|j| qs[0][j] + delta[j] * l as f64 / 3.0)
            });
            let rates = fast.rates(&delta);
            let portable = fast.rates_lanes(&delta);
            assert_eq!(rates.cap.map(f64::to_bits), portable.cap.map(f64::to_bits));
            assert_eq!(
                rates.pair.map(f64::to_bits),
                portable.pair.map(f64::to_bits)
            );
            // The definition, term by term in joint order: Σ_j R_j |δ_j| of
            // each capsule, and of a pair test's second capsule from the
            // pair's first moving joint on; the unused slots 0.
            for c in 0..super::MAX_CAPS {
                let rate = (0..6).fold(0.0, |r, j| r + fast.cap_arm[j][c] * delta[j].abs());
                assert_eq!(rates.cap[c].to_bits(), rate.to_bits());
            }
            for (i, t) in fast.pair_tests.iter().enumerate() {
                let from = fast.pairs[t.pair].from_joint;
                let rate = (from..6).fold(0.0, |r, j| r + fast.cap_arm[j][t.b] * delta[j].abs());
                assert_eq!(rates.pair[i].to_bits(), rate.to_bits());
            }
            assert!(
                rates.pair[fast.pair_tests.len()..]
                    .iter()
                    .all(|&r| r == 0.0)
            );
            let enough = [1.0 / 3.0; 4];
            let h = fast.safe_radii::<4, 3>(&along, obstacles, &rates, &enough);
            let portable = fast.safe_radii_lanes::<4, 3>(&along, obstacles, &rates, &enough);
            assert_eq!(h.map(f64::to_bits), portable.map(f64::to_bits));
            blocked += usize::from(h[0] < 0.0);
            // The other lane shapes the cover may use (one lane, two) give
            // each point the radius it has among four: a lane's radius
            // depends on the others only when one of them is blocked. This
            // also runs their per-thread end-point arrays.
            if h[0] >= 0.0 {
                for l in 0..4 {
                    let one = fast.safe_radii::<1, 4>(&[along[l]], obstacles, &rates, &[enough[l]]);
                    assert_eq!(one[0].to_bits(), h[l].to_bits(), "lane {l}");
                }
                for pair in [[0, 1], [2, 3]] {
                    let qs = pair.map(|l| along[l]);
                    let two = fast.safe_radii::<2, 3>(&qs, obstacles, &rates, &[enough[0]; 2]);
                    assert_eq!(two.map(f64::to_bits), pair.map(|l| h[l].to_bits()));
                }
            }
        }
        assert!(
            free > 100 && free < 1900,
            "a mix of free and blocked: {free}"
        );
        assert!(blocked > 10 && blocked < 490, "a mix of motions: {blocked}");
    }

    #[test]
    fn which_pairs_are_apart_everywhere() {
        let world: fieldtree_collision::WorldSpec3 = toml::from_str(
            r#"
            bounds = { min = [-1.5, -1.5, -0.1], max = [1.5, 1.5, 1.5] }
            "#,
        )
        .unwrap();
        let c5 = JointSpaceChecker::jaka_c5(&world).unwrap();
        assert_eq!(c5.path(), CheckPath::Fast);
        let shapes = c5.model().shapes();
        // "link (n-th shape of the link)".
        let name = |s: usize| {
            let link = shapes[s].link;
            let nth = shapes[..s].iter().filter(|x| x.link == link).count();
            format!("{} ({nth})", c5.model().link_name(link))
        };
        let apart: Vec<(String, String)> = c5
            .pairs_apart_everywhere()
            .map(|(a, b)| (name(a), name(b)))
            .collect();
        // Base shape 0 is the cable boss, 1 the disc; link 2's shapes are
        // the shoulder hub, the tube and the elbow hub, link 3's the elbow
        // hub, the tube and the wrist hub. Each pair's distance depends on
        // one or two joints; tests/oracle.rs checks these against the oracle.
        let expected = [
            ("base_link (0)", "link2 (2)"),
            ("base_link (1)", "link2 (0)"),
            ("base_link (1)", "link2 (2)"),
            ("base_link (1)", "link3 (0)"),
            ("link1 (0)", "link3 (0)"),
            ("link2 (2)", "link4 (0)"),
            ("link3 (0)", "link5 (0)"),
            ("link3 (2)", "link5 (0)"),
            ("link3 (0)", "link6 (0)"),
            ("link3 (2)", "link6 (0)"),
        ];
        let expected: Vec<(String, String)> = expected
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        assert_eq!(apart, expected);
        // Proven once per process: a second checker reads the same answer.
        let again = JointSpaceChecker::jaka_c5(&world).unwrap();
        assert!(
            again
                .pairs_apart_everywhere()
                .eq(c5.pairs_apart_everywhere())
        );
    }
}
