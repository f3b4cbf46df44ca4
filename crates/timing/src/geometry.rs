//! The geometric path a trajectory follows: straight segments and circular blends in joint
//! space, parameterised by arc length.

use nalgebra::DVector;

use crate::path::JointPath;

/// Segments shorter than this (in joint-space arc length, rad) are dropped: they carry no
/// motion and a zero length would make the direction undefined.
pub(crate) const MIN_SEGMENT_LENGTH: f64 = 1e-12;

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
