//! Trajectory metrics, including the two the paper reports for the C5 arm (section 4.3):
//! abrupt joint transitions and peak joint acceleration.

use crate::error::{TimingError, fmt_value};
use crate::trajectory::{JointState, Trajectory};

/// The paper's abrupt-transition threshold: a joint moving more than 5° …
pub const ABRUPT_ANGLE: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// … within one 0.1 s window.
pub const ABRUPT_WINDOW: f64 = 0.1;

/// Measurements of one trajectory; see [`trajectory_metrics`] for the exact definitions.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryMetrics {
    /// Total duration, s.
    pub duration: f64,
    /// Per joint, the largest |q̇ᵢ| (rad/s).
    pub peak_velocity: Vec<f64>,
    /// Per joint, the largest |q̈ᵢ| (rad/s²).
    pub peak_acceleration: Vec<f64>,
    /// Per joint, the number of 0.1 s windows in which the joint moved more than 5°.
    pub abrupt_transitions: Vec<usize>,
    /// Sum over joints of ∫ q⃛ᵢ² dt, from finite differences at `sample_period` (rad²/s⁵).
    pub integrated_squared_jerk: f64,
    /// Sum over joints of ∫ |q̇ᵢ q̈ᵢ| dt (rad²/s²): a proxy for mechanical effort, not a
    /// measured energy.
    pub energy_proxy: f64,
    /// Sampling period the sampled metrics were computed at, s.
    pub sample_period: f64,
}

impl TrajectoryMetrics {
    /// Abrupt transitions summed over joints.
    pub fn abrupt_transition_total(&self) -> usize {
        self.abrupt_transitions.iter().sum()
    }

    /// Largest peak acceleration over all joints, rad/s².
    pub fn max_peak_acceleration(&self) -> f64 {
        self.peak_acceleration.iter().copied().fold(0.0, f64::max)
    }
}

/// Measures `trajectory`, sampling it at `sample_period` (1 ms is a good default; the jerk
/// figure depends on it, see below).
///
/// Definitions:
/// * **duration**: from the start at rest to the end at rest.
/// * **peak |q̇ᵢ|, |q̈ᵢ|**: maximum over the samples and over both one-sided limits at every
///   piece boundary of the trajectory (where the acceleration steps), so the true peaks on
///   straight segments are found exactly whatever the period.
/// * **abrupt transitions** (paper, section 4.3: "a change in joint angle exceeding 5
///   degrees every 0.1 seconds"): the trajectory is cut into consecutive 0.1 s windows
///   starting at t = 0, the last one ending at the duration; a window counts once for each
///   joint with |qᵢ(window end) − qᵢ(window start)| > 5°.
/// * **integrated squared jerk**: Σᵢ Σₖ ((q̈ᵢ(tₖ₊₁) − q̈ᵢ(tₖ)) / hₖ)² hₖ over consecutive samples.
///   Trajectories limited in acceleration only have acceleration steps, whose jerk is a
///   Dirac impulse; each step contributes (Δq̈)²/h, so compare this figure only between
///   trajectories measured at the same period.
/// * **energy proxy**: Σᵢ ∫ |q̇ᵢ q̈ᵢ| dt by the trapezoidal rule on the samples. It grows
///   with the kinetic-energy changes of unit-inertia joints; it is a proxy, not a
///   measurement of the robot's electrical energy.
///
/// ```
/// use fieldtree_timing::{JointPath, rate_limits, trajectory_metrics, trapezoidal};
///
/// let path = JointPath::from_states(&[[0.0], [1.0]])?;
/// let limits = rate_limits(&[1.0], &[1.0])?;
/// let metrics = trajectory_metrics(&trapezoidal(&path, &limits)?, 1e-3)?;
/// assert!((metrics.peak_velocity[0] - 1.0).abs() < 1e-9);
/// assert!((metrics.peak_acceleration[0] - 1.0).abs() < 1e-9);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::InvalidParameter`] unless `sample_period` is finite and > 0.
pub fn trajectory_metrics(
    trajectory: &Trajectory,
    sample_period: f64,
) -> Result<TrajectoryMetrics, TimingError> {
    let times = trajectory.sample_times(sample_period)?;
    let n = trajectory.joint_count();
    let mut peak_velocity = vec![0.0; n];
    let mut peak_acceleration = vec![0.0; n];
    let mut update_peaks = |velocity: &[f64], acceleration: &[f64]| {
        for (peak, v) in peak_velocity.iter_mut().zip(velocity) {
            *peak = f64::max(*peak, v.abs());
        }
        for (peak, a) in peak_acceleration.iter_mut().zip(acceleration) {
            *peak = f64::max(*peak, a.abs());
        }
    };
    let mut state = JointState::zeros(n);
    let mut previous = JointState::zeros(n);
    let mut jerk = 0.0;
    let mut energy = 0.0;
    for (k, t) in times.iter().enumerate() {
        trajectory.sample_into(*t, &mut state)?;
        update_peaks(state.velocity(), state.acceleration());
        if k > 0 {
            let h = t - times[k - 1];
            if h > 0.0 {
                let effort = |s: &JointState| {
                    s.velocity()
                        .iter()
                        .zip(s.acceleration())
                        .map(|(v, a)| (v * a).abs())
                        .sum::<f64>()
                };
                energy += 0.5 * h * (effort(&previous) + effort(&state));
                let step: f64 = state
                    .acceleration()
                    .iter()
                    .zip(previous.acceleration())
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                jerk += step / h;
            }
        }
        std::mem::swap(&mut state, &mut previous);
    }
    trajectory.for_each_piece_boundary(&mut update_peaks);

    let mut abrupt_transitions = vec![0; n];
    let windows = (trajectory.duration() / ABRUPT_WINDOW).ceil() as usize;
    let mut window_start = trajectory.sample(0.0)?;
    let mut window_end = JointState::zeros(n);
    for w in 1..=windows {
        let t_end = (w as f64 * ABRUPT_WINDOW).min(trajectory.duration());
        trajectory.sample_into(t_end, &mut window_end)?;
        let moves = window_end.position().iter().zip(window_start.position());
        for (count, (end, start)) in abrupt_transitions.iter_mut().zip(moves) {
            if (end - start).abs() > ABRUPT_ANGLE {
                *count += 1;
            }
        }
        std::mem::swap(&mut window_start, &mut window_end);
    }
    if !(jerk.is_finite() && energy.is_finite()) {
        return Err(TimingError::InvalidParameter {
            field: "sample_period",
            value: fmt_value(sample_period),
            expected: "large enough for finite finite-difference jerk",
        });
    }
    Ok(TrajectoryMetrics {
        duration: trajectory.duration(),
        peak_velocity,
        peak_acceleration,
        abrupt_transitions,
        integrated_squared_jerk: jerk,
        energy_proxy: energy,
        sample_period,
    })
}
