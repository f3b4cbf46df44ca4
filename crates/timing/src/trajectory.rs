//! A time-parameterised joint trajectory: a geometric path plus a piecewise-constant path
//! acceleration s̈(t), sampled analytically at any time.

use nalgebra::DVector;

use crate::error::{TimingError, fmt_value};
use crate::geometry::Segment;

/// The JAKA C5's servo period (8 ms), the default control period for fixed-rate sampling.
pub const DEFAULT_CONTROL_PERIOD: f64 = 0.008;

/// Position (rad), velocity (rad/s) and acceleration (rad/s²) of every joint at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// Joint positions.
    pub position: DVector<f64>,
    /// Joint velocities.
    pub velocity: DVector<f64>,
    /// Joint accelerations.
    pub acceleration: DVector<f64>,
}

impl JointState {
    /// A state of `joint_count` zeros, to be filled by [`Trajectory::sample_into`].
    ///
    /// ```
    /// let state = fieldtree_timing::JointState::zeros(6);
    /// assert_eq!(state.position.len(), 6);
    /// ```
    pub fn zeros(joint_count: usize) -> Self {
        Self {
            position: DVector::zeros(joint_count),
            velocity: DVector::zeros(joint_count),
            acceleration: DVector::zeros(joint_count),
        }
    }
}

/// One stretch of constant path acceleration on one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    /// Index into the trajectory's segments.
    pub segment: usize,
    /// Local arc length where the piece starts.
    pub s_start: f64,
    /// Local arc length where the piece ends.
    pub s_end: f64,
    /// Path speed ṡ at the start.
    pub speed_start: f64,
    /// Path speed ṡ at the end.
    pub speed_end: f64,
    /// Constant path acceleration s̈.
    pub path_acceleration: f64,
    /// Duration of the piece.
    pub duration: f64,
}

/// A joint trajectory that starts and ends at rest, sampled exactly at any time.
///
/// Internally a geometric path (lines and circular arcs) and, on each piece, a constant path
/// acceleration: s(t) = s₀ + ṡ₀τ + ½s̈τ², q̇ = q'(s)ṡ, q̈ = q'(s)s̈ + q''(s)ṡ². Built by
/// [`crate::time_optimal`] or [`crate::trapezoidal`].
///
/// Before time 0 the robot holds the start; from [`Trajectory::duration`] on it holds the
/// end (velocity and acceleration zero).
///
/// ```
/// use fieldtree_timing::{JointLimits, JointPath, trapezoidal};
/// use nalgebra::DVector;
///
/// let path = JointPath::from_rows(&[vec![0.0, 0.0], vec![1.0, 0.5]])?;
/// let limits = JointLimits::new(DVector::from_element(2, 1.0), DVector::from_element(2, 2.0))?;
/// let trajectory = trapezoidal(&path, &limits)?;
/// let end = trajectory.sample(trajectory.duration())?;
/// assert_eq!(end.position, *path.end());
/// assert_eq!(end.velocity, DVector::zeros(2));
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    start: DVector<f64>,
    end: DVector<f64>,
    segments: Vec<Segment>,
    pieces: Vec<Piece>,
    /// Start time of each piece, for binary search.
    piece_times: Vec<f64>,
    duration: f64,
}

impl Trajectory {
    pub(crate) fn from_pieces(
        start: DVector<f64>,
        end: DVector<f64>,
        segments: Vec<Segment>,
        pieces: Vec<Piece>,
    ) -> Self {
        let mut piece_times = Vec::with_capacity(pieces.len());
        let mut t = 0.0;
        for piece in &pieces {
            piece_times.push(t);
            t += piece.duration;
        }
        Self {
            start,
            end,
            segments,
            pieces,
            piece_times,
            duration: t,
        }
    }

    /// Slows the whole trajectory down uniformly by `factor` ≥ 1: velocities scale by
    /// 1/factor, accelerations by 1/factor², the path is unchanged.
    pub(crate) fn slowed_by(mut self, factor: f64) -> Self {
        for piece in &mut self.pieces {
            piece.duration *= factor;
            piece.speed_start /= factor;
            piece.speed_end /= factor;
            piece.path_acceleration /= factor * factor;
        }
        Self::from_pieces(self.start, self.end, self.segments, self.pieces)
    }

    pub(crate) fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    pub(crate) fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// States at both ends of every piece, each evaluated with that piece's own path
    /// acceleration: the one-sided limits where the acceleration steps.
    pub(crate) fn piece_boundary_states(&self) -> Vec<JointState> {
        let n = self.joint_count();
        let mut states = Vec::with_capacity(2 * self.pieces.len());
        for piece in &self.pieces {
            for (s, speed) in [
                (piece.s_start, piece.speed_start),
                (piece.s_end, piece.speed_end),
            ] {
                let mut state = JointState::zeros(n);
                let q = state.position.as_mut_slice();
                let dq = state.velocity.as_mut_slice();
                let ddq = state.acceleration.as_mut_slice();
                self.segments[piece.segment].evaluate(s, q, dq, ddq);
                for j in 0..n {
                    ddq[j] = dq[j] * piece.path_acceleration + ddq[j] * speed * speed;
                    dq[j] *= speed;
                }
                states.push(state);
            }
        }
        states
    }

    /// Total time from the start at rest to the end at rest, seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.start.len()
    }

    /// Configuration at time 0.
    pub fn start(&self) -> &DVector<f64> {
        &self.start
    }

    /// Configuration from [`Trajectory::duration`] on.
    pub fn end(&self) -> &DVector<f64> {
        &self.end
    }

    /// Writes the state at time `t` (seconds) into `state`, without allocating.
    ///
    /// # Performance
    /// A binary search over the pieces and one segment evaluation (a `sin_cos` on arcs).
    ///
    /// # Errors
    /// [`TimingError::InvalidParameter`] for a non-finite `t`, or a `state` whose vectors
    /// do not have [`Trajectory::joint_count`] entries.
    ///
    /// ```
    /// # use fieldtree_timing::{JointLimits, JointPath, JointState, trapezoidal};
    /// # use nalgebra::DVector;
    /// # let path = JointPath::from_rows(&[vec![0.0], vec![1.0]])?;
    /// # let limits = JointLimits::new(DVector::from_element(1, 1.0), DVector::from_element(1, 1.0))?;
    /// let trajectory = trapezoidal(&path, &limits)?;
    /// let mut state = JointState::zeros(1);
    /// trajectory.sample_into(trajectory.duration() / 2.0, &mut state)?;
    /// assert!((state.position[0] - 0.5).abs() < 1e-12);
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    pub fn sample_into(&self, t: f64, state: &mut JointState) -> Result<(), TimingError> {
        if !t.is_finite() {
            return Err(TimingError::InvalidParameter {
                field: "t",
                value: fmt_value(t),
                expected: "finite",
            });
        }
        let n = self.joint_count();
        if state.position.len() != n || state.velocity.len() != n || state.acceleration.len() != n {
            return Err(TimingError::InvalidParameter {
                field: "state",
                value: state.position.len().to_string(),
                expected: "vectors with one entry per joint",
            });
        }
        if t < 0.0 || self.pieces.is_empty() {
            hold(state, &self.start);
            return Ok(());
        }
        if t >= self.duration {
            hold(state, &self.end);
            return Ok(());
        }
        let index = self.piece_times.partition_point(|start| *start <= t) - 1;
        let piece = &self.pieces[index];
        let tau = t - self.piece_times[index];
        let s =
            (piece.s_start + piece.speed_start * tau + 0.5 * piece.path_acceleration * tau * tau)
                .clamp(
                    piece.s_start.min(piece.s_end),
                    piece.s_end.max(piece.s_start),
                );
        let speed = (piece.speed_start + piece.path_acceleration * tau).max(0.0);
        let q = state.position.as_mut_slice();
        let dq = state.velocity.as_mut_slice();
        let ddq = state.acceleration.as_mut_slice();
        self.segments[piece.segment].evaluate(s, q, dq, ddq);
        let speed_sq = speed * speed;
        for j in 0..n {
            let tangent = dq[j];
            ddq[j] = tangent * piece.path_acceleration + ddq[j] * speed_sq;
            dq[j] = tangent * speed;
        }
        Ok(())
    }

    /// The state at time `t`, allocating a new [`JointState`].
    ///
    /// # Errors
    /// [`TimingError::InvalidParameter`] for a non-finite `t`.
    ///
    /// ```
    /// # use fieldtree_timing::{JointLimits, JointPath, trapezoidal};
    /// # use nalgebra::DVector;
    /// # let path = JointPath::from_rows(&[vec![0.0], vec![1.0]])?;
    /// # let limits = JointLimits::new(DVector::from_element(1, 1.0), DVector::from_element(1, 1.0))?;
    /// let trajectory = trapezoidal(&path, &limits)?;
    /// assert_eq!(trajectory.sample(0.0)?.position, *path.start());
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    pub fn sample(&self, t: f64) -> Result<JointState, TimingError> {
        let mut state = JointState::zeros(self.joint_count());
        self.sample_into(t, &mut state)?;
        Ok(state)
    }

    /// Sample times 0, `period`, 2·`period`, … up to the duration, with the duration itself
    /// appended when it is not a multiple of `period`, so the final rest state is included.
    ///
    /// # Errors
    /// [`TimingError::InvalidParameter`] unless `period` is finite and > 0.
    ///
    /// ```
    /// # use fieldtree_timing::{JointLimits, JointPath, trapezoidal, DEFAULT_CONTROL_PERIOD};
    /// # use nalgebra::DVector;
    /// # let path = JointPath::from_rows(&[vec![0.0], vec![1.0]])?;
    /// # let limits = JointLimits::new(DVector::from_element(1, 1.0), DVector::from_element(1, 1.0))?;
    /// let trajectory = trapezoidal(&path, &limits)?;
    /// let times = trajectory.sample_times(DEFAULT_CONTROL_PERIOD)?;
    /// assert_eq!(times[0], 0.0);
    /// assert_eq!(*times.last().unwrap(), trajectory.duration());
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    pub fn sample_times(&self, period: f64) -> Result<Vec<f64>, TimingError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(TimingError::InvalidParameter {
                field: "period",
                value: fmt_value(period),
                expected: "finite and > 0",
            });
        }
        let ticks = (self.duration / period).floor();
        if ticks > 1e8 {
            return Err(TimingError::InvalidParameter {
                field: "period",
                value: fmt_value(period),
                expected: "at most 1e8 samples over the duration",
            });
        }
        let ticks = ticks as usize;
        let mut times: Vec<f64> = (0..=ticks).map(|k| k as f64 * period).collect();
        let last = times[times.len() - 1];
        if self.duration - last > 1e-12 * self.duration.max(1.0) {
            times.push(self.duration);
        } else {
            let index = times.len() - 1;
            times[index] = self.duration;
        }
        Ok(times)
    }

    /// States at [`Trajectory::sample_times`]`(period)`, paired with their times; use
    /// [`DEFAULT_CONTROL_PERIOD`] for the C5's 8 ms servo rate.
    ///
    /// # Errors
    /// As [`Trajectory::sample_times`].
    ///
    /// ```
    /// # use fieldtree_timing::{JointLimits, JointPath, trapezoidal, DEFAULT_CONTROL_PERIOD};
    /// # use nalgebra::DVector;
    /// # let path = JointPath::from_rows(&[vec![0.0], vec![1.0]])?;
    /// # let limits = JointLimits::new(DVector::from_element(1, 1.0), DVector::from_element(1, 1.0))?;
    /// let ticks = trapezoidal(&path, &limits)?.sample_at_period(DEFAULT_CONTROL_PERIOD)?;
    /// assert_eq!(ticks.last().unwrap().1.position, *path.end());
    /// # Ok::<(), fieldtree_timing::TimingError>(())
    /// ```
    pub fn sample_at_period(&self, period: f64) -> Result<Vec<(f64, JointState)>, TimingError> {
        self.sample_times(period)?
            .into_iter()
            .map(|t| self.sample(t).map(|state| (t, state)))
            .collect()
    }
}

fn hold(state: &mut JointState, at: &DVector<f64>) {
    state.position.copy_from(at);
    state.velocity.fill(0.0);
    state.acceleration.fill(0.0);
}
