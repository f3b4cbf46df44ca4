//! The C5 f32 screen: eight configurations at once in `[f32; 8]` lanes
//! (one AVX2 register per coordinate), every test of the exact check
//! answered per lane as FREE (proven apart by more than [`MARGIN`]), HIT
//! (proven touching by more than [`MARGIN`]) or UNSURE. A lane with a HIT
//! is invalid, a lane whose every test is FREE is valid, and only the other
//! lanes go to the exact f64 check ([`C5Fast::valid`] with one lane), so the
//! answers are the exact check's on every configuration. The margin bounds
//! the f32 rounding of every compared quantity ten times over; the bound is
//! derived in docs/arm.md ("The f32 screen") and measured in the tests below.
//!
//! The data (DH lengths, capsules, base shapes, the test lists and their
//! order) is [`C5Fast`]'s, read through its accessors and rounded to f32
//! once, when the checker is built.

// Numeric kernels index fixed-size coordinate and lane arrays by number.
#![allow(clippy::needless_range_loop)]

use crate::c5::{C5Fast, MAX_CAPS, TWIST, Twist};
use crate::geometry::{self, Obb, V3};
use crate::obstacles::Obstacles;

/// Configurations the f32 screen of
/// [`JointSpaceChecker::point_valid_each`](crate::JointSpaceChecker::point_valid_each)
/// takes at once (one AVX2 register of f32 per coordinate).
pub const SCREEN_LANES: usize = 8;

/// The screen's margin, metres: a test answers FREE or HIT only when its
/// f32 quantity is this far on that side of contact. Ten times the bound on
/// the f32 error of every compared quantity (docs/arm.md, "The f32 screen":
/// 3.0e-5 m, the capsule pair's distance).
pub(crate) const MARGIN: f32 = 3e-4;

/// A direction component below this is replaced by it in the slab clip, so
/// the clip divides by no zero (a shift of the segment's end by at most
/// 1e-30 m, which no margin sees) and every parameter stays finite.
const TINY: f32 = 1e-30;

/// A squared length or denominator below this is treated as this in the
/// segment–segment parameters: any parameter pair in `[0, 1]²` gives valid
/// bounds (below), so only finiteness matters there.
const TINY_SQUARED: f32 = 1e-30;

/// Halvings of the bracket of the segment–box distance's least when a
/// Newton step from the middle leaves a lane undecided.
const BOX_HALVINGS: usize = 10;

const L: usize = SCREEN_LANES;
type F = [f32; L];
/// A lane mask: all ones (`-1`) or 0 per lane.
type M = [i32; L];
/// Lanes of a 3-vector, `[coordinate][lane]`.
type P = [F; 3];

/// What one lane's tests came to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Every test proved apart: valid.
    Free,
    /// Some test proved a contact: invalid.
    Hit,
    /// No contact proven, some test undecided: the exact check decides.
    Unsure,
}

/// An oriented box in f32: centre, axes (rows: the box's x, y, z in the
/// world), half extents.
#[derive(Debug, Clone, Copy)]
struct Box32 {
    centre: [f32; 3],
    axes: [[f32; 3]; 3],
    half: [f32; 3],
    aligned: bool,
}

impl Box32 {
    fn of(obb: &Obb) -> Self {
        Self {
            centre: obb.centre.map(|x| x as f32),
            axes: obb.axes.map(|a| a.map(|x| x as f32)),
            half: obb.half.map(|x| x as f32),
            aligned: obb.axes == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }

    /// Lanes of points in the box's frame.
    #[inline(always)]
    fn local(&self, p: &P) -> P {
        let mut d = [[0.0; L]; 3];
        for k in 0..3 {
            for l in 0..L {
                d[k][l] = p[k][l] - self.centre[k];
            }
        }
        if self.aligned {
            return d;
        }
        let mut out = [[0.0; L]; 3];
        for i in 0..3 {
            let a = &self.axes[i];
            for l in 0..L {
                out[i][l] = a[0] * d[0][l] + a[1] * d[1][l] + a[2] * d[2][l];
            }
        }
        out
    }
}

/// The shape the second capsule of a pair test is tested against.
#[derive(Debug, Clone, Copy)]
enum Other {
    /// Another moving capsule.
    Cap(usize),
    /// A base capsule: its segment and radius.
    BaseCapsule {
        a: [f32; 3],
        b: [f32; 3],
        radius: f32,
    },
    /// A base cylinder: its frame (half extents unused), radius, half length.
    BaseCylinder {
        frame: Box32,
        radius: f32,
        half_length: f32,
    },
}

/// The first shape of a checked pair, as [`C5Fast`] hands it over.
#[derive(Debug, Clone, Copy)]
pub(crate) enum PairSide {
    Cap(usize),
    BaseCapsule {
        a: V3,
        b: V3,
        radius: f64,
    },
    BaseCylinder {
        frame: Obb,
        radius: f64,
        half_length: f64,
    },
}

#[derive(Debug, Clone, Copy)]
struct ObstacleTest {
    cap: usize,
    obstacle: usize,
    joint: usize,
}

#[derive(Debug, Clone, Copy)]
struct PairTest {
    b: usize,
    other: Other,
    /// The two bounding spheres' radii summed (`C5Fast`'s, with its slack).
    reach: f32,
    /// The first shape's bounding-sphere centre (a base shape's; unused for
    /// a capsule, whose centre moves).
    centre: [f32; 3],
}

/// The f32 screen of one C5 fast path among one set of obstacles.
#[derive(Debug, Clone)]
pub(crate) struct C5Screen {
    a: [f32; 6],
    d: [f32; 6],
    joint_caps: [(usize, usize); 6],
    p0: [[f32; 3]; MAX_CAPS],
    p1: [[f32; 3]; MAX_CAPS],
    radius: [f32; MAX_CAPS],
    /// Per obstacle: its box, or `None` for a hull (culled only).
    boxes: Vec<Option<Box32>>,
    /// Per obstacle: its world bounding box.
    aabbs: Vec<([f32; 3], [f32; 3])>,
    obstacle_tests: Vec<ObstacleTest>,
    /// The pair tests of two moving capsules, then those of a base shape
    /// (each in validity's order): two loops with no branch on the kind in
    /// the cull, which every test runs.
    pair_tests: Vec<PairTest>,
    /// Where the base shapes' pair tests start in `pair_tests`.
    base_pairs: usize,
    caps: usize,
}

impl C5Screen {
    /// The screen of `fast` among `obstacles` (the fast path's own).
    pub fn new(fast: &C5Fast, obstacles: &Obstacles) -> Self {
        let (a, d) = fast.dh_lengths();
        let mut p0 = [[0.0; 3]; MAX_CAPS];
        let mut p1 = [[0.0; 3]; MAX_CAPS];
        let mut radius = [0.0; MAX_CAPS];
        let mut joint_of = [0; MAX_CAPS];
        for c in 0..fast.capsule_count() {
            let (joint, e0, e1, r) = fast.capsule(c);
            p0[c] = e0.map(|x| x as f32);
            p1[c] = e1.map(|x| x as f32);
            radius[c] = r as f32;
            joint_of[c] = joint;
        }
        let obstacle_tests = fast
            .obstacle_test_order()
            .map(|(cap, obstacle)| ObstacleTest {
                cap,
                obstacle,
                joint: joint_of[cap],
            })
            .collect();
        let mut pair_tests: Vec<PairTest> = fast
            .pair_test_order()
            .map(|(side, b, reach, centre)| PairTest {
                b,
                other: match side {
                    PairSide::Cap(c) => Other::Cap(c),
                    PairSide::BaseCapsule { a, b, radius } => Other::BaseCapsule {
                        a: a.map(|x| x as f32),
                        b: b.map(|x| x as f32),
                        radius: radius as f32,
                    },
                    PairSide::BaseCylinder {
                        frame,
                        radius,
                        half_length,
                    } => Other::BaseCylinder {
                        frame: Box32::of(&frame),
                        radius: radius as f32,
                        half_length: half_length as f32,
                    },
                },
                reach: reach as f32,
                centre: centre.map(|x| x as f32),
            })
            .collect();
        // Stable: each kind keeps validity's order.
        pair_tests.sort_by_key(|t| !matches!(t.other, Other::Cap(_)));
        let base_pairs = pair_tests
            .iter()
            .filter(|t| matches!(t.other, Other::Cap(_)))
            .count();
        Self {
            a: a.map(|x| x as f32),
            d: d.map(|x| x as f32),
            joint_caps: fast.joint_caps(),
            p0,
            p1,
            radius,
            boxes: obstacles
                .boxes
                .iter()
                .map(|b| b.as_ref().map(Box32::of))
                .collect(),
            aabbs: obstacles
                .aabbs
                .iter()
                .map(|(lo, hi)| (lo.map(|x| x as f32), hi.map(|x| x as f32)))
                .collect(),
            obstacle_tests,
            pair_tests,
            base_pairs,
            caps: fast.capsule_count(),
        }
    }

    /// The verdicts of eight configurations; lanes marked `decided` (out of
    /// the limits, non-finite, padding) are skipped by every test and come
    /// back [`Verdict::Hit`]. On x86-64 CPUs with AVX2 and FMA the same
    /// code runs compiled for them (chosen at run time; the same answers:
    /// no operation is fused, as Rust contracts none).
    #[inline]
    pub fn verdicts(&self, qs: &[[f64; 6]; L], decided: &[bool; L]) -> [Verdict; L] {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            // SAFETY: `verdicts_avx2` is safe code compiled for AVX2 and FMA;
            // calling it is sound on a CPU with both, which was just detected.
            return unsafe { self.verdicts_avx2(qs, decided) };
        }
        self.verdicts_lanes(qs, decided)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn verdicts_avx2(&self, qs: &[[f64; 6]; L], decided: &[bool; L]) -> [Verdict; L] {
        self.verdicts_lanes(qs, decided)
    }

    #[inline(always)]
    fn verdicts_lanes(&self, qs: &[[f64; 6]; L], decided: &[bool; L]) -> [Verdict; L] {
        let mut frames = Frames::new(qs);
        let mut ends = Ends {
            a: [[[0.0; L]; 3]; MAX_CAPS],
            b: [[[0.0; L]; 3]; MAX_CAPS],
        };
        // Each computed capsule's box, widened by its radius and the margin.
        let mut lo = [[[0.0; L]; 3]; MAX_CAPS];
        let mut hi = [[[0.0; L]; 3]; MAX_CAPS];
        let mut boxed = 0;
        // Per lane `-∞` while the lane is open, `+∞` once a contact is
        // proven (or the lane is not the screen's to answer): a cull's
        // separation maxed with it keeps closed lanes out of every later
        // test with no mask (as in `C5Fast::valid`). `unsure`: some test
        // undecided.
        let mut state = [f32::NEG_INFINITY; L];
        for l in 0..L {
            if decided[l] {
                state[l] = f32::INFINITY;
            }
        }
        let mut unsure = [false; L];
        for t in &self.obstacle_tests {
            let c = t.cap;
            if c >= boxed {
                let end = self.joint_caps[t.joint].1;
                frames.advance(self, &mut ends, t.joint + 1);
                for c in boxed..end {
                    let r = self.radius[c] + MARGIN;
                    for k in 0..3 {
                        for l in 0..L {
                            let (u, v) = (ends.a[c][k][l], ends.b[c][k][l]);
                            lo[c][k][l] = min(u, v) - r;
                            hi[c][k][l] = max(u, v) + r;
                        }
                    }
                }
                boxed = end;
            }
            let (olo, ohi) = &self.aabbs[t.obstacle];
            let mut keep = state;
            for k in 0..3 {
                for l in 0..L {
                    keep[l] = max(keep[l], max(lo[c][k][l] - ohi[k], olo[k] - hi[c][k][l]));
                }
            }
            if !any_at_most_zero(&keep) {
                continue;
            }
            let Some(obb) = &self.boxes[t.obstacle] else {
                for l in 0..L {
                    unsure[l] |= keep[l] <= 0.0;
                }
                continue;
            };
            let (free, touch) = capsule_box(
                obb,
                &obb.half,
                &ends.a[c],
                &ends.b[c],
                self.radius[c],
                &keep,
            );
            settle(&keep, &free, &touch, &mut state, &mut unsure);
            if !any_at_most_zero(&state) {
                return [Verdict::Hit; L];
            }
        }
        frames.advance(self, &mut ends, 6);
        // Each capsule's end points summed (twice its midpoint) once, not
        // once per pair test that reads it.
        let mut mid = [[[0.0; L]; 3]; MAX_CAPS];
        for c in 0..self.caps {
            for k in 0..3 {
                for l in 0..L {
                    mid[c][k][l] = ends.a[c][k][l] + ends.b[c][k][l];
                }
            }
        }
        // `d2` is four times the squared distance of the centres.
        for t in &self.pair_tests[..self.base_pairs] {
            let Other::Cap(c) = t.other else { continue };
            let mut d2 = [0.0; L];
            for k in 0..3 {
                for l in 0..L {
                    let g = mid[t.b][k][l] - mid[c][k][l];
                    d2[l] += g * g;
                }
            }
            if self.pair_test(t, &d2, &ends, &mut state, &mut unsure) {
                return [Verdict::Hit; L];
            }
        }
        for t in &self.pair_tests[self.base_pairs..] {
            let mut d2 = [0.0; L];
            for k in 0..3 {
                for l in 0..L {
                    let g = mid[t.b][k][l] - 2.0 * t.centre[k];
                    d2[l] += g * g;
                }
            }
            if self.pair_test(t, &d2, &ends, &mut state, &mut unsure) {
                return [Verdict::Hit; L];
            }
        }
        let mut out = [Verdict::Free; L];
        for l in 0..L {
            if state[l] > 0.0 {
                out[l] = Verdict::Hit;
            } else if unsure[l] {
                out[l] = Verdict::Unsure;
            }
        }
        out
    }

    /// One pair test after the bounding spheres' cull (`d2`, four times the
    /// squared distance of their centres): whether every lane is closed.
    #[inline(always)]
    fn pair_test(
        &self,
        t: &PairTest,
        d2: &F,
        ends: &Ends,
        state: &mut F,
        unsure: &mut [bool; L],
    ) -> bool {
        let reach = 2.0 * (t.reach + MARGIN);
        let mut keep = *state;
        for l in 0..L {
            keep[l] = max(keep[l], d2[l] - reach * reach);
        }
        if !any_at_most_zero(&keep) {
            return false;
        }
        let bi = t.b;
        let (b0, b1) = (&ends.a[bi], &ends.b[bi]);
        let rb = self.radius[bi];
        let (free, touch) = match t.other {
            Other::Cap(c) => capsule_capsule(&ends.a[c], &ends.b[c], b0, b1, self.radius[c] + rb),
            Other::BaseCapsule { a, b, radius } => {
                capsule_capsule(&splat3(&a), &splat3(&b), b0, b1, radius + rb)
            }
            Other::BaseCylinder {
                frame,
                radius,
                half_length,
            } => capsule_cylinder(&frame, radius, half_length, b0, b1, rb, &keep),
        };
        settle(&keep, &free, &touch, state, unsure);
        !any_at_most_zero(state)
    }

    /// Validity of eight configurations: the screen's verdicts, and the
    /// exact check of `fast` for the lanes it leaves unsure. `decided`
    /// lanes come back invalid. Also returns how many lanes the exact check
    /// decided.
    #[inline]
    pub fn valid(
        &self,
        fast: &C5Fast,
        obstacles: &Obstacles,
        qs: &[[f64; 6]; L],
        decided: &[bool; L],
    ) -> ([bool; L], usize) {
        let verdicts = self.verdicts(qs, decided);
        let mut exact = 0;
        let mut out = [false; L];
        for l in 0..L {
            out[l] = match verdicts[l] {
                Verdict::Free => true,
                Verdict::Hit => false,
                Verdict::Unsure => {
                    exact += 1;
                    fast.valid::<1, 4>(&[qs[l]], obstacles)[0]
                }
            };
        }
        (out, exact)
    }
}

/// Capsule end points of the eight lanes.
struct Ends {
    a: [P; MAX_CAPS],
    b: [P; MAX_CAPS],
}

/// The forward kinematics of eight configurations in f32, joint by joint
/// on demand (as [`C5Fast`]'s: a lane set all in contact early needs no
/// later frames). Sines and cosines are computed in f64 and rounded: a
/// relative error of one unit roundoff each, and the f64 polynomial is the
/// fast path's own.
struct Frames {
    sines: [F; 6],
    cosines: [F; 6],
    x: P,
    y: P,
    z: P,
    t: P,
    joints: usize,
}

impl Frames {
    #[inline(always)]
    fn new(qs: &[[f64; 6]; L]) -> Self {
        let mut sines = [[0.0; L]; 6];
        let mut cosines = [[0.0; L]; 6];
        for j in 0..6 {
            for l in 0..L {
                let (s, c) = geometry::sin_cos(qs[l][j]);
                sines[j][l] = s as f32;
                cosines[j][l] = c as f32;
            }
        }
        let mut out = Self {
            sines,
            cosines,
            x: [[0.0; L]; 3],
            y: [[0.0; L]; 3],
            z: [[0.0; L]; 3],
            t: [[0.0; L]; 3],
            joints: 0,
        };
        out.x[0] = [1.0; L];
        out.y[1] = [1.0; L];
        out.z[2] = [1.0; L];
        out
    }

    #[inline(always)]
    fn advance(&mut self, screen: &C5Screen, ends: &mut Ends, joints: usize) {
        while self.joints < joints {
            let j = self.joints;
            let (x, y, z, t) = (&mut self.x, &mut self.y, &mut self.z, &mut self.t);
            let (y1, z1) = match TWIST[j] {
                Twist::Zero => (*y, *z),
                Twist::Plus => (*z, neg(y)),
                Twist::Minus => (neg(z), *y),
            };
            let (aj, dj) = (screen.a[j], screen.d[j]);
            let (s, c) = (&self.sines[j], &self.cosines[j]);
            for k in 0..3 {
                for l in 0..L {
                    t[k][l] += aj * x[k][l] + dj * z1[k][l];
                    let xn = c[l] * x[k][l] + s[l] * y1[k][l];
                    let yn = c[l] * y1[k][l] - s[l] * x[k][l];
                    x[k][l] = xn;
                    y[k][l] = yn;
                    z[k][l] = z1[k][l];
                }
            }
            let (first, end) = screen.joint_caps[j];
            for cap in first..end {
                let (p0, p1) = (&screen.p0[cap], &screen.p1[cap]);
                for k in 0..3 {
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

/// The parameter interval `[lo, hi]` over which the segment `c + t d` is
/// within `±h` along one axis (`inv = 1 / d`). Each bound is, to the
/// rounding of one subtraction and one product, exact for a face moved by
/// at most a few units roundoff of `h + |c|` (docs/arm.md).
#[inline(always)]
fn slab(c: &F, inv: &F, h: f32) -> (F, F) {
    let mut lo = [0.0; L];
    let mut hi = [0.0; L];
    for l in 0..L {
        let u = (-h - c[l]) * inv[l];
        let v = (h - c[l]) * inv[l];
        lo[l] = min(u, v);
        hi[l] = max(u, v);
    }
    (lo, hi)
}

/// Per lane, the clipped interval `[max(0, lo…), min(1, hi…)]` of three
/// slabs (empty when the first exceeds the second).
#[inline(always)]
fn clip(s: [&(F, F); 3]) -> (F, F) {
    let mut t0 = [0.0; L];
    let mut t1 = [0.0; L];
    for l in 0..L {
        t0[l] = max(max(0.0, s[0].0[l]), max(s[1].0[l], s[2].0[l]));
        t1[l] = min(min(1.0, s[0].1[l]), min(s[1].1[l], s[2].1[l]));
    }
    (t0, t1)
}

/// Capsule `[a, b] ⊕ r` against the box `obb` with half extents `half`.
/// The segment is clipped to the box widened by `r + m` on every axis
/// (which holds every point within `r + m` of the box): an empty piece is
/// FREE. On the piece `[t0, t1]`, the squared distance to the box
/// `φ(t) = Σ_k max(|c_k + t d_k| − h_k, 0)²` is convex and once
/// differentiable, so `φ'` is increasing; a bisection on its sign finds a
/// bracket `[u, v]` that holds the least and a Newton step a `t'` in it.
/// `φ(t')` is an upper bound on the least (HIT below `(r − m)²`) and the
/// tangent at `t'`, `φ(t') + min over t in [u, v] of φ'(t')(t − t')`, a
/// lower bound (FREE above `(r + m)²`).
/// Returns (FREE, HIT) masks.
#[inline(always)]
fn capsule_box(obb: &Box32, half: &[f32; 3], a: &P, b: &P, r: f32, keep: &F) -> (M, M) {
    // A Newton step from the middle of the piece decides most lanes; the
    // bracket is narrowed to 1/1024 of the piece only when some kept lane
    // (`keep ≤ 0`; the others' answers are not read) is left undecided
    // (both are bounds, so the better of each is kept).
    let (mut lower, mut upper) = box_distance_bounds(obb, half, a, b, r + MARGIN, 0);
    let undecided = (0..L).fold(false, |u, l| {
        u | ((keep[l] <= 0.0) & (lower[l] <= r + MARGIN) & (upper[l] >= r - MARGIN))
    });
    if undecided {
        let (lo, up) = box_distance_bounds(obb, half, a, b, r + MARGIN, BOX_HALVINGS);
        for l in 0..L {
            lower[l] = max(lower[l], lo[l]);
            upper[l] = min(upper[l], up[l]);
        }
    }
    verdict_masks(&lower, &upper, r)
}

/// A lower and an upper bound on the distance of the segment `[a, b]` to
/// the box, per lane, where the segment crosses the box widened by `w`;
/// both `+∞` where it does not (the distance is then above `w`).
/// [`capsule_box`] says why they are bounds.
#[inline(always)]
fn box_distance_bounds(
    obb: &Box32,
    half: &[f32; 3],
    a: &P,
    b: &P,
    w: f32,
    halvings: usize,
) -> (F, F) {
    let c = obb.local(a);
    let e = obb.local(b);
    let mut d = [[0.0; L]; 3];
    let mut inv = [[0.0; L]; 3];
    for k in 0..3 {
        for l in 0..L {
            let dk = e[k][l] - c[k][l];
            d[k][l] = dk;
            let dk = if dk.abs() < TINY { TINY } else { dk };
            inv[k][l] = 1.0 / dk;
        }
    }
    let (x, y, z) = (
        slab(&c[0], &inv[0], half[0] + w),
        slab(&c[1], &inv[1], half[1] + w),
        slab(&c[2], &inv[2], half[2] + w),
    );
    let (t0, t1) = clip([&x, &y, &z]);
    // Lane-wise throughout (φ as a function of lanes, the bisection's and
    // the clamp's branches as selects): a per-lane loop around a closure
    // compiled to scalar code, eight calls of φ per evaluation.
    let mut u = t0;
    let mut v = [0.0; L];
    for l in 0..L {
        v[l] = max(t0[l], t1[l]);
    }
    // φ' is increasing (φ is convex): bisect on its sign `halvings` times,
    // then one Newton step within the bracket (exact when the bracket
    // holds one quadratic piece).
    for _ in 0..halvings {
        let mut m = [0.0; L];
        for l in 0..L {
            m[l] = 0.5 * (u[l] + v[l]);
        }
        let (_, f1, _) = box_phi(&c, &d, half, &m);
        for l in 0..L {
            if f1[l] > 0.0 {
                v[l] = m[l];
            } else {
                u[l] = m[l];
            }
        }
    }
    let mut t = [0.0; L];
    for l in 0..L {
        t[l] = 0.5 * (u[l] + v[l]);
    }
    let (_, f1, f2) = box_phi(&c, &d, half, &t);
    for l in 0..L {
        let step = if f2[l] > 0.0 { f1[l] / f2[l] } else { 0.0 };
        t[l] = min(max(t[l] - step, u[l]), v[l]);
    }
    // The least lies in `[u, v]` (φ' ≤ 0 at `u` or `u` is the piece's
    // start; φ' > 0 at `v` or `v` its end), so the tangent is bounded
    // below over the bracket only.
    let (f, f1, _) = box_phi(&c, &d, half, &t);
    let mut lower = [f32::INFINITY; L];
    let mut upper = [f32::INFINITY; L];
    for l in 0..L {
        let drop = if f1[l] > 0.0 {
            f1[l] * (t[l] - u[l])
        } else {
            -f1[l] * (v[l] - t[l])
        };
        if t0[l] <= t1[l] {
            lower[l] = max(f[l] - drop, 0.0).sqrt();
            upper[l] = f[l].sqrt();
        }
    }
    (lower, upper)
}

/// Per lane, `φ(t) = Σ_k max(|c_k + t d_k| − h_k, 0)²` (the squared
/// distance of the point at `t` to the box of half extents `half`) and its
/// first and second derivatives.
#[inline(always)]
fn box_phi(c: &P, d: &P, half: &[f32; 3], t: &F) -> (F, F, F) {
    let mut f = [0.0; L];
    let mut f1 = [0.0; L];
    let mut f2 = [0.0; L];
    for k in 0..3 {
        for l in 0..L {
            let x = c[k][l] + t[l] * d[k][l];
            let over = x.abs() - half[k];
            let g = max(over, 0.0);
            let sign = if x < 0.0 { -1.0 } else { 1.0 };
            f[l] += g * g;
            f1[l] += 2.0 * g * sign * d[k][l];
            f2[l] += if over > 0.0 {
                2.0 * d[k][l] * d[k][l]
            } else {
                0.0
            };
        }
    }
    (f, f1, f2)
}

/// Capsule `[b0, b1] ⊕ rb` against a base cylinder (axis z of `frame`):
/// FREE where [`capsule_box`] proves it apart from the square prism around
/// the cylinder, HIT where it proves it touching the square prism inside it.
#[inline(always)]
fn capsule_cylinder(
    frame: &Box32,
    radius: f32,
    half_length: f32,
    b0: &P,
    b1: &P,
    rb: f32,
    keep: &F,
) -> (M, M) {
    let outer = [radius, radius, half_length];
    let (free, _) = capsule_box(frame, &outer, b0, b1, rb, keep);
    // The inscribed square's half side, rounded down so the prism stays
    // inside the cylinder.
    let side = radius * std::f32::consts::FRAC_1_SQRT_2 * (1.0 - 4.0 * f32::EPSILON);
    let inner = [side, side, half_length];
    let (_, touch) = capsule_box(frame, &inner, b0, b1, rb, keep);
    (free, touch)
}

/// The segments `[a0, a1]` and `[b0, b1]` with radii summing to `r`: FREE
/// where a lower bound on their distance exceeds `r + m`, HIT where an
/// upper bound is below `r − m`.
///
/// Closest-point parameters `(s, t)` come from Ericson's clamped solution
/// (5.1.9) in f32, without branches; whatever their accuracy, they lie in
/// `[0, 1]²`, so `|P(s) − Q(t)|` is an upper bound on the distance, and
/// since `f(s, t) = |P(s) − Q(t)|²` is convex, `f(s, t) + min over the
/// square's corners of ∇f · (corner − (s, t))` is a lower bound on its
/// minimum (the tangent plane lies below a convex function). Both are tight
/// when the parameters are near the optimum.
#[inline(always)]
fn capsule_capsule(a0: &P, a1: &P, b0: &P, b1: &P, r: f32) -> (M, M) {
    let (lower, upper) = segment_distance_bounds(a0, a1, b0, b1);
    verdict_masks(&lower, &upper, r)
}

/// A lower and an upper bound on the distance of the segments `[a0, a1]`
/// and `[b0, b1]`, per lane ([`capsule_capsule`] says why they are bounds).
#[inline(always)]
fn segment_distance_bounds(a0: &P, a1: &P, b0: &P, b1: &P) -> (F, F) {
    let mut d1 = [[0.0; L]; 3];
    let mut d2 = [[0.0; L]; 3];
    let mut w = [[0.0; L]; 3];
    for k in 0..3 {
        for l in 0..L {
            d1[k][l] = a1[k][l] - a0[k][l];
            d2[k][l] = b1[k][l] - b0[k][l];
            w[k][l] = a0[k][l] - b0[k][l];
        }
    }
    let aa = dot(&d1, &d1);
    let ee = dot(&d2, &d2);
    let bb = dot(&d1, &d2);
    let cc = dot(&d1, &w);
    let ff = dot(&d2, &w);
    let mut lower = [0.0; L];
    let mut upper = [0.0; L];
    for l in 0..L {
        let (a, e, b, c, f) = (aa[l], ee[l], bb[l], cc[l], ff[l]);
        let a_safe = max(a, TINY_SQUARED);
        let e_safe = max(e, TINY_SQUARED);
        let denom = max(a * e - b * b, TINY_SQUARED);
        let s = clamp01((b * f - c * e) / denom);
        let t = (b * s + f) / e_safe;
        let s_low = clamp01(-c / a_safe);
        let s_high = clamp01((b - c) / a_safe);
        // A point for a second segment: the first's nearest point to it.
        let (s, t) = if t < 0.0 || e <= TINY_SQUARED {
            (s_low, 0.0)
        } else if t > 1.0 {
            (s_high, 1.0)
        } else {
            (s, t)
        };
        // g = P(s) − Q(t); f = |g|²; ∂f/∂s = 2 d1·g, ∂f/∂t = −2 d2·g.
        let mut g2 = 0.0;
        let mut gs = 0.0;
        let mut gt = 0.0;
        for k in 0..3 {
            // From `w = a0 − b0`, not from the end points themselves: the
            // terms are then a few decimetres, not metres, and so are their
            // rounding errors (docs/arm.md).
            let g = (w[k][l] + s * d1[k][l]) - t * d2[k][l];
            g2 += g * g;
            gs += d1[k][l] * g;
            gt -= d2[k][l] * g;
        }
        let (gs, gt) = (2.0 * gs, 2.0 * gt);
        // The least of the linear term over the square: per parameter, the
        // corner the gradient points away from.
        let drop_s = if gs > 0.0 { gs * s } else { -gs * (1.0 - s) };
        let drop_t = if gt > 0.0 { gt * t } else { -gt * (1.0 - t) };
        let lower2 = g2 - drop_s - drop_t;
        lower[l] = max(lower2, 0.0).sqrt();
        upper[l] = g2.sqrt();
    }
    (lower, upper)
}

/// A lane's verdict after a test whose cull kept the lanes `keep ≤ 0`:
/// closed on a HIT, unsure when neither FREE nor HIT.
#[inline(always)]
fn settle(keep: &F, free: &M, touch: &M, state: &mut F, unsure: &mut [bool; L]) {
    for l in 0..L {
        let kept = keep[l] <= 0.0;
        if kept & (touch[l] != 0) {
            state[l] = f32::INFINITY;
        }
        unsure[l] |= kept & (free[l] == 0) & (touch[l] == 0);
    }
}

/// Whether some lane is at most 0.
#[inline(always)]
fn any_at_most_zero(v: &F) -> bool {
    // Per-lane compares folded by OR (one packed compare and a sign-mask
    // test), not a chain of seven minima.
    let mut m = 0;
    for l in 0..L {
        m |= mask(v[l] <= 0.0);
    }
    m != 0
}

#[inline(always)]
fn splat3(v: &[f32; 3]) -> P {
    [[v[0]; L], [v[1]; L], [v[2]; L]]
}

#[inline(always)]
fn dot(a: &P, b: &P) -> F {
    let mut out = [0.0; L];
    for l in 0..L {
        out[l] = a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l];
    }
    out
}

#[inline(always)]
fn neg(v: &P) -> P {
    let mut out = *v;
    for row in out.iter_mut() {
        for x in row.iter_mut() {
            *x = -*x;
        }
    }
    out
}

#[inline(always)]
fn clamp01(x: f32) -> f32 {
    min(max(x, 0.0), 1.0)
}

/// The smaller of two numbers (one `minps`; a NaN gives `b`).
#[inline(always)]
fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// FREE and HIT masks of a test whose distance lies in `[lower, upper]`
/// per lane, against a contact distance `r`: FREE above `r + m`, HIT
/// below `r − m`.
#[inline(always)]
fn verdict_masks(lower: &F, upper: &F, r: f32) -> (M, M) {
    let mut free = [0; L];
    let mut touch = [0; L];
    for l in 0..L {
        free[l] = mask(lower[l] > r + MARGIN);
        touch[l] = mask(upper[l] < r - MARGIN);
    }
    (free, touch)
}

#[inline(always)]
fn mask(x: bool) -> i32 {
    -i32::from(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JointSpaceChecker;
    use fieldtree_core::{PointValidity, StateSpace};

    /// A small deterministic generator (splitmix64).
    struct Rng(u64);

    impl Rng {
        fn next_f64(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn scale() -> usize {
        std::env::var("ARM_ORACLE_SCALE")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1)
    }

    /// The two-barrier scene of configs/ (axis-aligned boxes), and a scene
    /// with an oriented box and a hull (the screen's other cases).
    fn worlds() -> [fieldtree_collision::WorldSpec3; 2] {
        let file: toml::Table =
            toml::from_str(include_str!("../../../configs/c5_two_barriers.toml")).unwrap();
        let world = file["world"].as_table().unwrap();
        let mut spec = toml::Table::new();
        for key in ["bounds", "obstacles"] {
            spec.insert(key.into(), world[key].clone());
        }
        let barriers = spec.try_into().unwrap();
        let mixed = toml::from_str(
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
            [[obstacles]]
            shape = "convex_hull"
            points = [[-0.4, 0.3, 0.2], [-0.3, 0.45, 0.2], [-0.35, 0.35, 0.5], [-0.25, 0.3, 0.35]]
            "#,
        )
        .unwrap();
        [barriers, mixed]
    }

    fn in_limits(c5: &JointSpaceChecker<6>, rng: &mut Rng) -> [f64; 6] {
        let b = c5.bounds();
        std::array::from_fn(|j| b.lower[j] + (b.upper[j] - b.lower[j]) * rng.next_f64())
    }

    fn lerp(a: &[f64; 6], b: &[f64; 6], t: f64) -> [f64; 6] {
        std::array::from_fn(|j| a[j] + t * (b[j] - a[j]))
    }

    /// `point_valid_each` against `point_valid` one by one; the number the
    /// exact check decided.
    fn assert_each_equals_single(c5: &JointSpaceChecker<6>, qs: &[[f64; 6]]) -> usize {
        let mut out = vec![false; qs.len()];
        let exact = c5.point_valid_each(qs, &mut out);
        for (q, &v) in qs.iter().zip(&out) {
            assert_eq!(v, c5.point_valid(q), "{q:?}");
        }
        exact
    }

    #[test]
    fn screened_answers_equal_the_exact_check_at_random_configurations() {
        for (w, world) in worlds().iter().enumerate() {
            let c5 = JointSpaceChecker::jaka_c5(world).unwrap();
            let mut rng = Rng(11 + w as u64);
            let qs: Vec<[f64; 6]> = (0..20_000 * scale())
                .map(|_| in_limits(&c5, &mut rng))
                .collect();
            let valid = qs.iter().filter(|q| c5.point_valid(q)).count();
            assert!(
                valid > qs.len() / 10 && valid < qs.len() * 9 / 10,
                "{valid}"
            );
            let exact = assert_each_equals_single(&c5, &qs);
            // The screen decides nearly all of them alone.
            assert!(exact * 10 < qs.len(), "world {w}: {exact} of {}", qs.len());
        }
    }

    #[test]
    fn screened_answers_equal_the_exact_check_along_motions() {
        for (w, world) in worlds().iter().enumerate() {
            let c5 = JointSpaceChecker::jaka_c5(world).unwrap();
            let mut rng = Rng(21 + w as u64);
            let mut qs = Vec::new();
            for _ in 0..500 * scale() {
                let a = in_limits(&c5, &mut rng);
                let b = in_limits(&c5, &mut rng);
                // A planner-sized step of 0.2 rad towards `b`, 13 points.
                let len = (0..6).map(|j| (b[j] - a[j]).powi(2)).sum::<f64>().sqrt();
                let b = lerp(&a, &b, 0.2 / len);
                qs.extend((0..13).map(|i| lerp(&a, &b, i as f64 / 12.0)));
            }
            assert_each_equals_single(&c5, &qs);
        }
    }

    /// Configurations within 1e-6 rad of a contact along random motions
    /// (bisected between a valid and an invalid end), and the same motions
    /// at 1e-1 to 1e-6 rad before and after it.
    #[test]
    fn screened_answers_equal_the_exact_check_next_to_contacts() {
        const STEPS: [f64; 6] = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6];
        for (w, world) in worlds().iter().enumerate() {
            let c5 = JointSpaceChecker::jaka_c5(world).unwrap();
            let mut rng = Rng(31 + w as u64);
            let mut near = Vec::new();
            let mut around: [Vec<[f64; 6]>; 6] = Default::default();
            while near.len() < 2 * 300 * scale() {
                let a = in_limits(&c5, &mut rng);
                let b = in_limits(&c5, &mut rng);
                if !c5.point_valid(&a) || c5.point_valid(&b) {
                    continue;
                }
                let len = (0..6).map(|j| (b[j] - a[j]).powi(2)).sum::<f64>().sqrt();
                let (mut lo, mut hi) = (0.0, 1.0);
                while (hi - lo) * len > 1e-6 {
                    let m = 0.5 * (lo + hi);
                    if c5.point_valid(&lerp(&a, &b, m)) {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                near.push(lerp(&a, &b, lo));
                near.push(lerp(&a, &b, hi));
                for (i, step) in STEPS.iter().enumerate() {
                    for side in [-1.0, 1.0] {
                        around[i].push(lerp(&a, &b, lo + side * step / len));
                    }
                }
            }
            let exact_near = assert_each_equals_single(&c5, &near);
            let exact: Vec<usize> = around
                .iter()
                .map(|qs| assert_each_equals_single(&c5, qs))
                .collect();
            eprintln!(
                "world {w}: exact check on {exact_near} of {} within 1e-6 rad of a contact; \
                 at 1e-1 .. 1e-6 rad: {exact:?} of {} each",
                near.len(),
                around[0].len()
            );
            // Within 1e-6 rad of a contact the screen cannot decide (the
            // exact check does); 1e-2 rad or more away it decides most.
            assert!(
                exact_near * 2 > near.len(),
                "{exact_near} of {}",
                near.len()
            );
            assert!(exact[5] * 2 > around[5].len(), "{exact:?}");
            assert!(exact[0] * 4 < around[0].len(), "{exact:?}");
            assert!(exact[1] * 2 < around[1].len(), "{exact:?}");
        }
    }

    #[test]
    fn lanes_out_of_limits_or_not_finite_are_invalid_among_valid_ones() {
        let world = &worlds()[0];
        let c5 = JointSpaceChecker::jaka_c5(world).unwrap();
        let mut rng = Rng(41);
        let free: Vec<[f64; 6]> = std::iter::repeat_with(|| in_limits(&c5, &mut rng))
            .filter(|q| c5.point_valid(q))
            .take(32)
            .collect();
        let upper = c5.bounds().upper;
        let bad: [[f64; 6]; 5] = [
            [f64::NAN; 6],
            std::array::from_fn(|j| if j == 2 { f64::NAN } else { free[0][j] }),
            std::array::from_fn(|j| if j == 0 { f64::INFINITY } else { free[1][j] }),
            std::array::from_fn(|j| if j == 4 { upper[j] + 1e-9 } else { free[2][j] }),
            [1e300; 6],
        ];
        for shift in 0..8 {
            let mut qs: Vec<[f64; 6]> = free[..19].to_vec();
            for (i, q) in bad.iter().enumerate() {
                qs.insert((shift + 4 * i) % qs.len(), *q);
            }
            let mut out = vec![true; qs.len()];
            c5.point_valid_each(&qs, &mut out);
            for (q, &v) in qs.iter().zip(&out) {
                assert_eq!(v, c5.point_valid(q), "{q:?}");
            }
            assert_eq!(out.iter().filter(|&&v| v).count(), 19);
        }
        // Lengths that differ: the common prefix only, the rest untouched.
        let mut out = [true; 4];
        assert_eq!(c5.point_valid_each(&bad[..2], &mut out), 0);
        assert_eq!(out, [false, false, true, true]);
        let mut out = [true; 1];
        c5.point_valid_each(&free[..3], &mut out);
        assert_eq!(out, [true]);
    }

    #[test]
    fn dispatched_screen_equals_the_portable_one() {
        for world in &worlds() {
            let c5 = JointSpaceChecker::jaka_c5(world).unwrap();
            let (fast, obstacles) = c5.fast_parts().unwrap();
            let screen = &C5Screen::new(fast, obstacles);
            let mut rng = Rng(51);
            let mut kinds = [0; 3];
            for i in 0..2000 {
                let qs: [[f64; 6]; L] = std::array::from_fn(|_| in_limits(&c5, &mut rng));
                let decided: [bool; L] = std::array::from_fn(|l| (i + l) % 11 == 0);
                let v = screen.verdicts(&qs, &decided);
                assert_eq!(v, screen.verdicts_lanes(&qs, &decided));
                for x in v {
                    kinds[x as usize] += 1;
                }
            }
            assert!(kinds.iter().all(|&k| k > 0), "{kinds:?}");
        }
    }

    /// The f32 end points of all eight lanes (every joint's frames).
    fn ends32(screen: &C5Screen, qs: &[[f64; 6]; L]) -> Ends {
        let mut frames = Frames::new(qs);
        let mut ends = Ends {
            a: [[[0.0; L]; 3]; MAX_CAPS],
            b: [[[0.0; L]; 3]; MAX_CAPS],
        };
        frames.advance(screen, &mut ends, 6);
        ends
    }

    /// The largest f32-against-f64 discrepancy of every quantity the screen
    /// compares, over 100 000 configurations, below a tenth of the margin:
    /// the end points (and so the midpoints of the spheres' cull), their
    /// coordinates in each obstacle box's and the base cylinder's frame
    /// (the slab clips' inputs), the two bounds of a checked capsule pair's
    /// distance within 5 cm of its radius sum and of a capsule's segment to
    /// a box within 5 cm of its radius, where the screen compares them
    /// (the share of sub-optimal parameters included).
    #[test]
    fn f32_errors_are_below_a_tenth_of_the_margin() {
        let world = &worlds()[1];
        let c5 = JointSpaceChecker::jaka_c5(world).unwrap();
        let (fast, obstacles) = c5.fast_parts().unwrap();
        let screen = &C5Screen::new(fast, obstacles);
        let mut rng = Rng(61);
        let (mut end_err, mut local_err, mut upper_err, mut lower_err) = (0f64, 0f64, 0f64, 0f64);
        let mut near_pairs = 0;
        let n = fast.capsule_count();
        let cylinders: Vec<Obb> = fast
            .pair_test_order()
            .filter_map(|(side, ..)| match side {
                PairSide::BaseCylinder { frame, .. } => Some(frame),
                _ => None,
            })
            .collect();
        let boxes: Vec<Obb> = obstacles.boxes.iter().flatten().copied().collect();
        let frames: Vec<Obb> = boxes.iter().chain(&cylinders).copied().collect();
        // The box bounds' bracket is 1/1024 of the piece, not a point: its
        // share is one-sided (the upper bound only above, the lower only
        // below the least), so the rounding shows on the other side; the
        // two-sided gap is printed.
        let (mut box_upper_below, mut box_lower_above, mut near_boxes) = (0f64, 0f64, 0);
        let (mut box_upper_gap, mut box_lower_gap) = (0f64, 0f64);
        // The checked pairs of two moving capsules and their radius sums:
        // the screen compares their distance with that sum.
        let cap_pairs: Vec<(usize, usize, f64)> = fast
            .pair_test_order()
            .filter_map(|(side, b, ..)| match side {
                PairSide::Cap(a) => Some((a, b, fast.capsule(a).3 + fast.capsule(b).3)),
                _ => None,
            })
            .collect();
        for _ in 0..100_000 / L {
            let qs: [[f64; 6]; L] = std::array::from_fn(|_| in_limits(&c5, &mut rng));
            let e32 = ends32(screen, &qs);
            let e64 = fast.ends::<L, 3>(&qs);
            let at = |p: &P, l: usize| -> V3 { std::array::from_fn(|k| p[k][l] as f64) };
            let at64 = |p: &[[f64; L]; 3], l: usize| -> V3 { std::array::from_fn(|k| p[k][l]) };
            for c in 0..n {
                for l in 0..L {
                    for (p32, p64) in [(&e32.a[c], &e64.a[c]), (&e32.b[c], &e64.b[c])] {
                        let (x, y) = (at(p32, l), at64(p64, l));
                        end_err = end_err.max(geometry::norm(&geometry::sub(&x, &y)));
                    }
                }
                for obb in &boxes {
                    let b32 = Box32::of(obb);
                    let r = fast.capsule(c).3;
                    let w = r as f32 + MARGIN;
                    let (lo, up) =
                        box_distance_bounds(&b32, &b32.half, &e32.a[c], &e32.b[c], w, BOX_HALVINGS);
                    for l in 0..L {
                        let d = obb
                            .segment_distance(&at64(&e64.a[c], l), &at64(&e64.b[c], l))
                            .0;
                        // The bounds are of the least distance over the
                        // piece of the segment within `w` of the box: the
                        // segment's distance when that is at most `w`, and
                        // above `w` otherwise (then only the lower bound
                        // counts, and only from below).
                        if (d - r).abs() < 0.05 && up[l].is_finite() {
                            near_boxes += 1;
                            let (up, lo) = (up[l] as f64, lo[l] as f64);
                            box_lower_gap = box_lower_gap.max(d - lo);
                            if d <= w as f64 {
                                box_lower_above = box_lower_above.max(lo - d);
                                box_upper_below = box_upper_below.max(d - up);
                                box_upper_gap = box_upper_gap.max(up - d);
                            }
                        }
                    }
                }
                for obb in &frames {
                    let b32 = Box32::of(obb);
                    let local = b32.local(&e32.a[c]);
                    for l in 0..L {
                        let exact = obb.local_of(&at64(&e64.a[c], l));
                        let got = at(&local, l);
                        local_err = local_err.max(geometry::norm(&geometry::sub(&got, &exact)));
                    }
                }
            }
            for &(a, b, r) in &cap_pairs {
                let (w, u) = segment_distance_bounds(&e32.a[a], &e32.b[a], &e32.a[b], &e32.b[b]);
                for l in 0..L {
                    let (a0, a1) = (at64(&e64.a[a], l), at64(&e64.b[a], l));
                    let (b0, b1) = (at64(&e64.a[b], l), at64(&e64.b[b], l));
                    let d = geometry::segment_segment(&a0, &a1, &b0, &b1).0.sqrt();
                    if (d - r).abs() < 0.05 {
                        near_pairs += 1;
                        upper_err = upper_err.max((u[l] as f64 - d).abs());
                        lower_err = lower_err.max((w[l] as f64 - d).abs());
                    }
                }
            }
        }
        let tenth = MARGIN as f64 / 10.0;
        eprintln!(
            "largest f32 errors, m: end points {end_err:.2e}, local coordinates {local_err:.2e}, \
             pair distance upper {upper_err:.2e} lower {lower_err:.2e} ({near_pairs} checked \
             pairs within 5 cm of their radius sum), capsule-box distance: upper below \
             {box_upper_below:.2e}, lower above {box_lower_above:.2e} (the bracket's \
             one-sided share: {box_upper_gap:.2e} above, {box_lower_gap:.2e} below; \
             {near_boxes} within 5 cm of the radius); m/10 = {tenth:.1e}"
        );
        assert!(near_boxes > 10_000, "{near_boxes}");
        assert!(near_pairs > 10_000, "{near_pairs}");
        for err in [
            end_err,
            local_err,
            upper_err,
            lower_err,
            box_upper_below,
            box_lower_above,
        ] {
            assert!(err < tenth, "{err:e}");
        }
    }
}
