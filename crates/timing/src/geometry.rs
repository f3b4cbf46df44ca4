//! The geometric path a trajectory follows: straight segments and circular blends in joint
//! space, parameterised by arc length.

use nalgebra::DVector;

use crate::path::JointPath;

/// Segments shorter than this (in joint-space arc length, rad) are dropped: they carry no
/// motion and a zero length would make the direction undefined.
pub(crate) const MIN_SEGMENT_LENGTH: f64 = 1e-12;

/// sin δ and cos δ by their Taylor series, to within rounding for |δ| ≤ 1 (the first omitted
/// terms are below 1/19! ≈ 8e-18).
#[inline]
pub(crate) fn sin_cos_small(delta: f64) -> (f64, f64) {
    // 1/k! for k = 2..=18.
    const INV: [f64; 17] = {
        let mut table = [0.0; 17];
        let mut factorial = 1.0;
        let mut k = 2;
        while k <= 18 {
            factorial *= k as f64;
            table[k - 2] = 1.0 / factorial;
            k += 1;
        }
        table
    };
    let d2 = delta * delta;
    // Horner in δ²: sin δ / δ = 1 − δ²/3! + δ⁴/5! − …, cos δ = 1 − δ²/2! + δ⁴/4! − ….
    let mut sin = INV[15]; // 1/17!
    let mut cos = INV[16]; // 1/18!
    let mut k = 15;
    while k >= 3 {
        sin = INV[k - 2] - d2 * sin; // 1/(k)! with k = 15, 13, …, 3
        cos = INV[k - 1] - d2 * cos; // 1/(k+1)!
        k -= 2;
    }
    let cos = INV[0] - d2 * cos; // 1/2!
    (delta * (1.0 - d2 * sin), 1.0 - d2 * cos)
}

/// One smooth piece of a [`GeometricPath`].
#[derive(Debug, Clone, PartialEq)]
pub enum Segment {
    /// Straight motion from `start` to `end`.
    Line {
        /// First configuration.
        start: DVector<f64>,
        /// Last configuration.
        end: DVector<f64>,
        /// Unit direction `(end - start) / length`.
        direction: DVector<f64>,
        /// Euclidean joint-space length, > 0.
        length: f64,
    },
    /// Circular arc `center + radius (cos θ · x_axis + sin θ · y_axis)`, θ ∈ [0, angle].
    Arc {
        /// Circle centre.
        center: DVector<f64>,
        /// Unit vector from the centre to the arc's start.
        x_axis: DVector<f64>,
        /// Unit tangent at the arc's start, orthogonal to `x_axis`.
        y_axis: DVector<f64>,
        /// Radius, > 0.
        radius: f64,
        /// Swept angle, in (0, π).
        angle: f64,
    },
}

impl Segment {
    /// Arc length of the segment.
    pub fn length(&self) -> f64 {
        match self {
            Segment::Line { length, .. } => *length,
            Segment::Arc { radius, angle, .. } => radius * angle,
        }
    }

    /// Radius of curvature (infinite for a line).
    pub fn radius(&self) -> f64 {
        match self {
            Segment::Line { .. } => f64::INFINITY,
            Segment::Arc { radius, .. } => *radius,
        }
    }

    /// Writes position, first and second arc-length derivatives at local arc length `s`
    /// (clamped to `[0, length]`) into the three slices.
    #[inline]
    pub(crate) fn evaluate(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        match self {
            Segment::Line {
                start,
                end,
                direction,
                length,
            } => {
                // (1 - f) a + f b is exact at both ends, so the path's ends come out bit-exact.
                let f = (s / length).clamp(0.0, 1.0);
                let g = 1.0 - f;
                for j in 0..q.len() {
                    q[j] = g * start[j] + f * end[j];
                    dq[j] = direction[j];
                    ddq[j] = 0.0;
                }
            }
            Segment::Arc {
                center,
                x_axis,
                y_axis,
                radius,
                angle,
            } => {
                let theta = (s / radius).clamp(0.0, *angle);
                let (sin, cos) = theta.sin_cos();
                let inv_r = 1.0 / radius;
                for j in 0..q.len() {
                    let radial = cos * x_axis[j] + sin * y_axis[j];
                    q[j] = center[j] + radius * radial;
                    dq[j] = -sin * x_axis[j] + cos * y_axis[j];
                    ddq[j] = -inv_r * radial;
                }
            }
        }
    }

    /// First and second arc-length derivatives at `count` + 1 equally spaced points from
    /// local arc length `s_start` to `s_end`, into `tangents[k]` and `curvatures[k]`. On arcs
    /// one `sin_cos` and small-angle rotations for the rest, on lines no trigonometry.
    pub(crate) fn derivatives_along(
        &self,
        s_start: f64,
        s_end: f64,
        tangents: &mut [Vec<f64>],
        curvatures: &mut [Vec<f64>],
    ) {
        let count = tangents.len() - 1;
        match self {
            Segment::Line { direction, .. } => {
                for (tangent, curvature) in tangents.iter_mut().zip(curvatures.iter_mut()) {
                    tangent.copy_from_slice(direction.as_slice());
                    curvature.fill(0.0);
                }
            }
            Segment::Arc {
                x_axis,
                y_axis,
                radius,
                angle,
                ..
            } => {
                let theta_start = (s_start / radius).clamp(0.0, *angle);
                let theta_end = (s_end / radius).clamp(0.0, *angle);
                let (sin_start, cos_start) = theta_start.sin_cos();
                let inv_r = 1.0 / radius;
                for k in 0..=count {
                    let delta = (theta_end - theta_start) * k as f64 / count.max(1) as f64;
                    let (sin_delta, cos_delta) = if delta.abs() <= 1.0 {
                        sin_cos_small(delta)
                    } else {
                        delta.sin_cos()
                    };
                    let cos = cos_start * cos_delta - sin_start * sin_delta;
                    let sin = sin_start * cos_delta + cos_start * sin_delta;
                    let rows = tangents[k]
                        .iter_mut()
                        .zip(curvatures[k].iter_mut())
                        .zip(x_axis.as_slice().iter().zip(y_axis.as_slice()));
                    for ((tangent, curvature), (x, y)) in rows {
                        *tangent = cos * y - sin * x;
                        *curvature = -inv_r * (cos * x + sin * y);
                    }
                }
            }
        }
    }

    /// Position at local arc length `s`.
    pub fn position(&self, s: f64) -> DVector<f64> {
        let n = self.joint_count();
        let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.evaluate(s, &mut q, &mut dq, &mut ddq);
        DVector::from_vec(q)
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        match self {
            Segment::Line { start, .. } => start.len(),
            Segment::Arc { center, .. } => center.len(),
        }
    }

    pub(crate) fn line(start: DVector<f64>, end: DVector<f64>) -> Option<Segment> {
        let delta = &end - &start;
        let length = delta.norm();
        (length > MIN_SEGMENT_LENGTH).then(|| Segment::Line {
            direction: delta / length,
            start,
            end,
            length,
        })
    }
}

/// A continuous joint-space path made of [`Segment`]s, each tagged with whether the robot
/// must be at rest where it starts.
///
/// A path is tangent-continuous except at *stops*: sharp corners that were not blended
/// (a 180° reversal, a zero deviation bound, or a blend the validity check rejected). The
/// time parameterisers bring the robot to rest at every stop, which is what keeps the joint
/// velocities continuous there.
///
/// ```
/// use fieldtree_timing::{GeometricPath, JointPath};
/// let path = JointPath::from_rows(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]])?;
/// let polyline = GeometricPath::polyline(&path);
/// assert_eq!(polyline.segments().len(), 2);
/// assert_eq!(polyline.stop_count(), 1);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricPath {
    pub(crate) start: DVector<f64>,
    pub(crate) end: DVector<f64>,
    pub(crate) segments: Vec<Segment>,
    /// `stops[k]` is true when the robot must be at rest at the start of `segments[k]`.
    pub(crate) stops: Vec<bool>,
}

impl GeometricPath {
    /// The polyline through the waypoints, stopping at every corner. Zero-length segments
    /// (repeated waypoints) are dropped. Collinear waypoints also stop here: remove them first
    /// with [`crate::remove_collinear`] to pass through them.
    pub fn polyline(path: &JointPath) -> Self {
        let mut segments = Vec::new();
        for w in path.waypoints().windows(2) {
            if let Some(segment) = Segment::line(w[0].clone(), w[1].clone()) {
                segments.push(segment);
            }
        }
        let stops = vec![true; segments.len()];
        Self {
            start: path.start().clone(),
            end: path.end().clone(),
            segments,
            stops,
        }
    }

    /// The segments, in order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Whether the robot must be at rest at the start of segment `index`.
    pub fn stops_before(&self, index: usize) -> bool {
        self.stops[index]
    }

    /// Number of interior stops (sharp corners); the two path ends are not counted.
    pub fn stop_count(&self) -> usize {
        self.stops.iter().skip(1).filter(|s| **s).count()
    }

    /// Total arc length.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(Segment::length).sum()
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.start.len()
    }

    /// First configuration.
    pub fn start(&self) -> &DVector<f64> {
        &self.start
    }

    /// Last configuration.
    pub fn end(&self) -> &DVector<f64> {
        &self.end
    }

    /// Exact smallest Euclidean distance from `point` to the path.
    ///
    /// ```
    /// use fieldtree_timing::{GeometricPath, JointPath};
    /// use nalgebra::DVector;
    /// let path = GeometricPath::polyline(&JointPath::from_rows(&[vec![0.0, 0.0], vec![2.0, 0.0]])?);
    /// let d = path.distance_to(&DVector::from_vec(vec![1.0, 0.5]));
    /// assert!((d - 0.5).abs() < 1e-12);
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    pub fn distance_to(&self, point: &DVector<f64>) -> f64 {
        let mut best = (point - &self.start).norm().min((point - &self.end).norm());
        for segment in &self.segments {
            let s = match segment {
                Segment::Line {
                    start,
                    direction,
                    length,
                    ..
                } => (point - start).dot(direction).clamp(0.0, *length),
                Segment::Arc {
                    center,
                    x_axis,
                    y_axis,
                    radius,
                    angle,
                } => {
                    // The nearest circle point lies at the angle of the point's projection on
                    // the arc's plane; outside the swept range the nearer end is closest.
                    let v = point - center;
                    let theta = v.dot(y_axis).atan2(v.dot(x_axis));
                    let theta = if (0.0..=*angle).contains(&theta) {
                        theta
                    } else {
                        let to_start = angle_gap(theta, 0.0);
                        let to_end = angle_gap(theta, *angle);
                        if to_start <= to_end { 0.0 } else { *angle }
                    };
                    theta * radius
                }
            };
            best = best.min((point - segment.position(s)).norm());
        }
        best
    }
}

fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}
